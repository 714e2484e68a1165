"""Robustness Monte-Carlo: reproducible bit for bit, the batch checked against the simulator."""

import dataclasses

import numpy as np
import pandas as pd
import pytest
from scipy.stats import binomtest

from workbench.errors import InputError
from workbench.laws import Delay, make_law
from workbench.sim.batch import stack_constants
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.design.robustness import (
    RobustnessOptions,
    early_failures,
    run_robustness,
)
from workbench.spinweb.design.sampled_batch import Controller, run_sampled
from workbench.spinweb.design.statistics import wilson_interval
from workbench.spinweb.design.uncertainty import UncertaintySet, draw_samples
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state
from workbench.spinweb.requirements import resolve

SHORT = 30.0  # s: coil-off and the first swings, enough to exercise every part


def _options(**extra):
    values = dict(
        samples=12,
        seed=7,
        margin_samples=3,
        delay_grid=(0.0, 0.8),
        scale_grid=(0.5, 1.5),
        chunk=5,
        workers=1,
        omega_floor=0.1,
    )
    return RobustnessOptions(**{**values, **extra})


@pytest.fixture(scope="module")
def mk_law(web_parameters):
    return make_law("mk", torque_max=3000.0, omega_0=web_parameters.omega_0)


def test_monte_carlo_with_a_fixed_seed_is_reproducible_bit_for_bit(mk_law, web_parameters):
    first = run_robustness(mk_law, web_parameters, SHORT, _options())
    again = run_robustness(mk_law, web_parameters, SHORT, _options())
    parallel = run_robustness(mk_law, web_parameters, SHORT, _options(workers=2, chunk=4))
    pd.testing.assert_frame_equal(first.table, again.table, check_exact=True)
    pd.testing.assert_frame_equal(first.table, parallel.table, check_exact=True)
    assert first.margins == parallel.margins
    other = run_robustness(mk_law, web_parameters, SHORT, _options(seed=8))
    assert not np.array_equal(first.table["omega_min"], other.table["omega_min"])
    # counts and intervals are consistent with the table
    assert first.success_rate == first.table["success"].mean()
    wilson = binomtest(int(first.table["success"].sum()), 12).proportion_ci(0.95, method="wilson")
    assert first.ci95 == pytest.approx((wilson.low, wilson.high), abs=1e-9)
    assert [p["runs"] for p in first.margins["delay"]] == [3, 3]


def test_sampled_batch_agrees_with_the_event_simulator(mk_law, web_parameters):
    """No delay, and a 0.3 s delay (method of steps in the simulator vs the ring buffer)."""
    x0, regime = hub_coiled_initial_state(web_parameters)
    constants = stack_constants([web_parameters.constants()] * 2)
    delays = np.array([0.0, 0.3])
    controller = Controller(mk_law, np.ones(2), delays, np.zeros(2), np.zeros((2, 4)), 10.0)
    lanes = run_sampled(HUB_COILED, constants, controller, np.array([x0, x0]), [regime] * 2, SHORT)
    options = SimulationOptions(t_end=SHORT, rtol=1e-10, atol=1e-10)
    for lane, delay in enumerate(delays):
        law = mk_law if delay == 0 else Delay(mk_law, delay)
        run = simulate(HUB_COILED, web_parameters.constants(), law, x0, regime, options)
        assert lanes.status[lane] == run.status == "ok"
        assert lanes.omega_min[lane] == pytest.approx(run.omega.min(), rel=1e-2)
        assert lanes.straight_time[lane] == pytest.approx(run.straight_time, abs=0.05)
        for index, name in enumerate(("omega", "alpha", "alpha_dot")):
            assert lanes.final_state[lane, index] == pytest.approx(
                run.states[name][-1], rel=1e-3, abs=1e-4
            )


def test_wilson_interval_reference_values():
    # no success in n runs: upper bound z²/(n + z²) exactly
    low, high = wilson_interval(0, 10)
    assert low == 0.0 and high == pytest.approx(1.959963984540054**2 / (10 + 1.959963984540054**2))
    for successes, runs in ((50, 100), (3, 17), (1000, 1000)):
        expected = binomtest(successes, runs).proportion_ci(0.95, method="wilson")
        low, high = wilson_interval(successes, runs)
        assert low == pytest.approx(expected.low, abs=1e-9)
        assert high == pytest.approx(expected.high, abs=1e-9)


def test_uncertainty_draws_follow_the_declared_set(web_parameters):
    uncertainty = UncertaintySet(hub_inertia=0.1, delay_max=2.0, gain_error=0.0)
    samples = draw_samples(web_parameters, uncertainty, 400, seed=1)
    factors = samples.table()["hub_inertia"] / web_parameters.hub_inertia_value
    assert np.std(np.log(factors)) == pytest.approx(0.1, rel=0.15)
    assert np.all((samples.delay >= 0) & (samples.delay <= 2.0))
    assert np.all(samples.gain == 1.0)


def test_bad_sample_counts_are_input_errors(web_parameters):
    with pytest.raises(InputError, match="--samples"):
        draw_samples(web_parameters, UncertaintySet(), -3, seed=0)
    with pytest.raises(InputError, match="scale_grid"):
        run_robustness(
            make_law("mk", torque_max=1.0, omega_0=1.0),
            web_parameters,
            1.0,
            _options(scale_grid=(0.0,)),
        )


def test_the_first_samples_do_not_depend_on_the_sample_count(web_parameters):
    few = draw_samples(web_parameters, UncertaintySet(), 5, seed=4)
    many = draw_samples(web_parameters, UncertaintySet(), 50, seed=4)
    pd.testing.assert_frame_equal(few.table(), many.table().iloc[:5], check_exact=True)


def test_samples_the_early_screen_fails_fail_the_full_run(mk_law, web_parameters):
    """The screen to 12 s (the coil-off dip) against the full runs to 30 s: every sample it
    fails also fails in full (it runs the same steps), and it finds some but not every one."""
    options = _options(samples=24, omega_floor=0.155, uncertainty=UncertaintySet(delay_max=1.0))
    requirements = dataclasses.replace(resolve(None, web_parameters), final_time=SHORT)
    full = run_robustness(mk_law, web_parameters, SHORT, options, requirements=requirements)
    early = early_failures(mk_law, web_parameters, requirements, options, until=12.0)
    failed = ~full.table["success"].to_numpy()
    assert early.shape == failed.shape
    assert np.all(failed[early])
    assert 0 < np.count_nonzero(early) < np.count_nonzero(failed)
