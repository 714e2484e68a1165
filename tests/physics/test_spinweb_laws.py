"""Feedback laws (Eqs. 4.1–4.3 and the others), the registry, and the wrappers in simulation."""

import math

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.laws import LAWS, Delay, RateLimit, Saturation, law_from_table, make_law
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb import WebParameters
from workbench.spinweb.laws import MKLaw
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state


def test_registry_names():
    assert set(LAWS) == {
        "none",
        "constant",
        "mk",
        "mk-power",
        "mk-modified",
        "spool-hedgepeth",
        "tabulated",
    }


@pytest.mark.parametrize(
    ("name", "params", "omega", "t", "expected"),
    [
        ("none", {}, 0.3, 1.0, 0.0),
        ("constant", {"value": 120.0}, 0.3, 1.0, 120.0),
        ("mk", {"torque_max": 2000.0, "omega_0": 1.25}, 0.5, 3.0, 2000.0 * (1 - 0.5 / 1.25)),
        (
            "mk-power",
            {"torque_max": 2000.0, "omega_0": 1.25, "exponent": 2.5},
            0.5,
            0.0,
            2000.0 * 0.6**2.5,
        ),
        (
            "mk-power",
            {"torque_max": 2000.0, "omega_0": 1.0, "exponent": 3.0},
            1.5,
            0.0,
            2000.0 * (-0.5) ** 3,
        ),
        ("mk-modified", {"torque_max": 900.0, "omega_f": 0.9}, 0.3, 0.0, 900.0 * (1 - 1 / 3)),
        ("mk-modified", {"torque_max": 900.0, "omega_f": 0.9}, 1.3, 0.0, 0.0),
        ("tabulated", {"times": [0.0, 10.0], "torques": [0.0, 50.0]}, 9.0, 4.0, 20.0),
        ("tabulated", {"times": [0.0, 10.0], "torques": [0.0, 50.0]}, 9.0, 40.0, 50.0),
        (
            "spool-hedgepeth",
            {
                "torque_max": 300.0,
                "release_time": 100.0,
                "ramp_time": 10.0,
                "slow_rate": 0.1,
                "fast_rate": 1.0,
            },
            1.0,
            104.0,
            180.0,
        ),
    ],
)
def test_law_formulas(name, params, omega, t, expected):
    law = make_law(name, **params)
    assert float(law.torque(omega, t)) == pytest.approx(expected, rel=1e-14, abs=1e-12)
    assert np.shape(law.torque(np.full(4, omega), t)) == (4,)


def test_mk_power_law_with_unit_exponent_is_the_mk_law():
    omegas = np.linspace(-1, 3, 41)
    power = make_law("mk-power", torque_max=700.0, omega_0=1.3, exponent=1.0)
    plain = make_law("mk", torque_max=700.0, omega_0=1.3)
    assert np.allclose(power.torque(omegas, 0.0), plain.torque(omegas, 0.0), rtol=1e-14)


@pytest.mark.parametrize(
    ("name", "params", "field"),
    [
        ("mkk", {}, "law.name"),
        ("mk", {"torque_max": 1.0, "omega_0": 1.0, "gain": 2.0}, "law.gain"),
        ("mk", {"torque_max": 1.0}, "law.omega_0"),
        ("mk", {"torque_max": "big", "omega_0": 1.0}, "law.torque_max"),
        ("mk", {"torque_max": 1.0, "omega_0": -1.0}, "law.omega_0"),
        ("tabulated", {"times": [0.0, 0.0], "torques": [1.0, 2.0]}, "law.times"),
    ],
)
def test_bad_law_input_is_one_line_naming_the_field(name, params, field):
    with pytest.raises(InputError) as caught:
        make_law(name, **params)
    assert str(caught.value).startswith(field)
    assert "\n" not in str(caught.value)


def test_law_table_fills_omega_0_and_builds_wrappers_inner_to_outer():
    law = law_from_table(
        {
            "name": "mk",
            "torque_max": 3000.0,
            "delay": {"delay": 0.5},
            "saturation": {"upper": 2000.0},
            "rate_limit": {"max_rate": 100.0},
        },
        defaults={"omega_0": 1.2, "omega_f": 0.9},
    )
    assert isinstance(law, RateLimit) and isinstance(law.law, Saturation)
    assert isinstance(law.law.law, Delay) and law.law.law.law == MKLaw(3000.0, 1.2)
    with pytest.raises(InputError, match="law.clutch"):
        law_from_table({"name": "mk", "torque_max": 1.0, "clutch": {}}, {"omega_0": 1.0})


def _mk_run(law, t_end=40.0, **options):
    params = WebParameters()
    x0, regime = hub_coiled_initial_state(params)
    options = SimulationOptions(t_end=t_end, rtol=1e-10, atol=1e-10, **options)
    return simulate(HUB_COILED, params.constants(), law, x0, regime, options)


def test_saturation_clips_the_applied_torque():
    inner = make_law("mk", torque_max=6000.0, omega_0=2 * math.pi / 5)
    result = _mk_run(Saturation(inner, lower=0.0, upper=1500.0))
    free = _mk_run(inner)
    assert np.max(free.torque) > 2000.0
    assert np.max(result.torque) == pytest.approx(1500.0, rel=1e-12)
    assert np.min(result.torque) >= 0.0


def test_rate_limit_bounds_the_slew_and_tracks_the_command():
    inner = make_law("tabulated", times=[0.0, 5.0, 5.001, 40.0], torques=[0.0, 0.0, 2000.0, 2000.0])
    result = _mk_run(RateLimit(inner, max_rate=200.0, time_constant=0.05))
    slope = np.diff(result.torque) / np.maximum(np.diff(result.t), 1e-300)
    moving = np.diff(result.t) > 1e-9
    assert np.max(np.abs(slope[moving])) <= 200.0 * (1 + 1e-6)
    # from t = 5 s the actuator ramps at exactly the limit: 2000 N m reached near t = 15 s
    at_10 = np.interp(10.0, result.t, result.torque)
    assert at_10 == pytest.approx(200.0 * (10.0 - 5.0005), rel=2e-3)
    assert result.torque[-1] == pytest.approx(2000.0, rel=1e-6)


def test_delay_shifts_an_open_loop_torque_exactly():
    times, torques = [0.0, 5.0, 15.0, 40.0], [0.0, 1500.0, 500.0, 800.0]
    inner = make_law("tabulated", times=times, torques=torques)
    result = _mk_run(Delay(inner, delay=2.5))
    expected = np.interp(np.maximum(result.t - 2.5, 0.0), times, torques)
    assert np.max(np.abs(result.torque - expected)) < 1e-9


def test_delayed_feedback_uses_the_omega_measured_one_delay_earlier():
    inner = make_law("mk", torque_max=3000.0, omega_0=2 * math.pi / 5)
    result = _mk_run(Delay(inner, delay=0.8), t_end=30.0, max_step=0.01)
    later = result.t > 2.0
    omega_then = np.interp(result.t[later] - 0.8, result.t, result.omega)
    expected = inner.torque(omega_then, 0.0)
    assert np.max(np.abs(result.torque[later] - expected)) < 1e-4 * 3000.0
    # the lag changes the deployment (the thesis warns it is a failure risk)
    assert result.straight_time != pytest.approx(_mk_run(inner, 30.0).straight_time, rel=1e-3)
