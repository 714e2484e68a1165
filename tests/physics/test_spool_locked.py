"""A spool deployment continued with the spools locked: continuous at the lock, conservative
after it, judged at t_f."""

import numpy as np
import pytest
from spool_runs import spool_hedgepeth_case

from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.case import load_case
from workbench.spinweb.models import SPOOL_COILED
from workbench.spinweb.requirements import case_requirements, evaluate, trajectory_of_simulation
from workbench.spinweb.spool_locked import LOCKED, continue_locked, deployment_time

#: Fully out at t = 78.70 s with the torque off from 65 s: H and E are constant after the lock.
CASE = spool_hedgepeth_case()


@pytest.fixture(scope="module")
def runs():
    case = load_case(CASE)
    options = SimulationOptions(t_end=200.0, rtol=1e-10, atol=1e-10, max_step=0.05)
    x0, regime = case.initial_state()
    constants = case.parameters.constants()
    spool = simulate(SPOOL_COILED, constants, case.law, x0, regime, options)
    return case, spool, continue_locked(spool, case.law, constants, options)


def test_the_locked_run_goes_on_to_t_end_from_the_deployment(runs):
    _, spool, joined = runs
    assert spool.status == "ok" and spool.t_reached == pytest.approx(78.7013, abs=1e-4)
    assert joined.t_reached == pytest.approx(200.0, rel=1e-12)
    assert deployment_time(joined) == pytest.approx(spool.t_reached, rel=1e-12)
    assert set(joined.regime[joined.t > spool.t_reached]) == {LOCKED}
    assert np.all(joined.states["L"][joined.t >= spool.t_reached] == spool.states["L"][-1])


def test_momentum_rate_and_tension_are_continuous_at_the_lock(runs):
    """The lock's impulse acts along the arms, inside the system: H and ω do not jump."""
    _, spool, joined = runs
    lock = spool.t.size  # first sample of the locked part
    for name in ("angular_momentum", "tension"):
        before, after = getattr(joined, name)[lock - 1], getattr(joined, name)[lock]
        assert after == pytest.approx(before, rel=1e-6), name
    assert joined.omega[lock] == joined.omega[lock - 1]


def test_momentum_and_energy_are_conserved_after_the_lock_without_torque(runs):
    _, spool, joined = runs
    after = joined.t >= spool.t_reached
    assert np.all(joined.torque[after] == 0.0)
    for values in (joined.angular_momentum[after], joined.energy[after]):
        assert np.ptp(values) <= 1e-9 * np.max(np.abs(values))


def test_a_spool_run_is_judged_fully_deployed_by_t_f(runs):
    case, spool, joined = runs
    req = case_requirements(CASE)
    locked = evaluate(trajectory_of_simulation(joined), req)
    assert locked["reaches_final_time"].passed and locked["deployed"].passed
    assert locked["deployed"].value == pytest.approx(spool.t_reached, rel=1e-12)
    short = evaluate(trajectory_of_simulation(spool), req)
    assert not short["reaches_final_time"].passed
