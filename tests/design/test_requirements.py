"""Requirement verdicts on trajectories built to sit just inside and just outside each limit."""

import math

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.spinweb.requirements import (
    REQUIREMENT_NAMES,
    RESOLUTION,
    Requirements,
    Trajectory,
    case_requirements,
    evaluate,
    resolve,
)

#: A step beyond every limit that is well outside the verdict's resolution.
STEP = 1e-3

REQ = Requirements(
    omega_min=math.pi / 20,
    omega_f=3 * math.pi / 10,
    final_omega_tolerance=0.01,
    final_angle_tolerance=0.01,
    final_angle_rate_tolerance=0.001,
    residual_window=0.2,
    residual_amplitude=0.01,
    torque_max=50e3,
    final_time=200.0,
    torque_rate_max=500.0,
    power_max=2000.0,
)


def trajectory(**changes) -> Trajectory:
    """A deployment that meets every limit of REQ with a known margin, then ``changes``.

    ω starts at 1.2566 rad/s, dips to 0.2 rad/s at t = 20 s and ends at ω_f; α decays to
    0.005 rad at t_f with α̇(t_f) = 5e-4 rad/s and max|α| = 0.005 rad over the final 20 %;
    M ramps 0 -> 1000 N m at 100 N m/s and holds (power at most 1000 × 1.2566 W)."""
    t = np.linspace(0.0, 200.0, 20001)
    values = {
        "omega": REQ.omega_f + (0.2 - REQ.omega_f) * np.exp(-(((t - 20.0) / 8.0) ** 2)),
        "angle": 0.005 * np.ones_like(t) + 0.2 * np.exp(-t / 5.0) * (t < 100),
        "angle_rate": 5e-4 * np.ones_like(t),
        "torque": np.minimum(100.0 * t, 1000.0),
    }
    values["omega"][0] = 1.2566
    deployed_at = changes.pop("deployed_at", None)
    values.update(changes)
    return Trajectory(
        t,
        values["omega"],
        values["torque"],
        values["angle"],
        values["angle_rate"],
        deployed_at=deployed_at,
    )


def shifted(name: str, values: np.ndarray, where: np.ndarray, target: float) -> np.ndarray:
    """``values`` with the samples ``where`` set to ``target``."""
    out = values.copy()
    out[where] = target
    return out


@pytest.fixture(scope="module")
def base():
    return trajectory()


def test_the_base_trajectory_meets_every_requirement_with_its_known_margins(base):
    verdicts = evaluate(base, REQ)
    assert verdicts.status == "pass"
    assert [item.name for item in verdicts.items] == list(REQUIREMENT_NAMES[:-1])
    assert verdicts["omega_min"].value == pytest.approx(0.2, abs=1e-9)
    assert verdicts["omega_min"].margin == pytest.approx(0.2 - math.pi / 20, abs=1e-9)
    assert verdicts["final_angle"].margin == pytest.approx(0.005, abs=1e-12)
    assert verdicts["final_angle_rate"].margin == pytest.approx(5e-4, abs=1e-12)
    assert verdicts["residual_oscillation"].value == pytest.approx(0.005, abs=1e-12)
    assert verdicts["torque_rate"].value == pytest.approx(100.0, rel=1e-9)
    assert verdicts["power"].value == pytest.approx(1000 * REQ.omega_f, rel=1e-6)


@pytest.mark.parametrize("side", [-1, 1])
def test_omega_min_just_inside_and_outside(base, side):
    t = base.t
    dip = np.abs(t - 20.0) < 1.0
    omega = np.maximum(base.omega, 0.0)
    omega[dip] = REQ.omega_min * (1 + side * STEP)
    verdicts = evaluate(trajectory(omega=omega), REQ)
    item = verdicts["omega_min"]
    assert item.margin == pytest.approx(side * STEP * REQ.omega_min, rel=1e-9)
    assert item.passed is (side > 0)
    assert verdicts.passed is (side > 0)
    assert [i.name for i in verdicts.failing] == ([] if side > 0 else ["omega_min"])


@pytest.mark.parametrize("side", [-1, 1])
def test_final_rate_tolerance_just_inside_and_outside(base, side):
    end = base.t > 150.0
    target = REQ.omega_f * (1 + REQ.final_omega_tolerance * (1 - side * STEP))
    verdicts = evaluate(trajectory(omega=shifted("omega", base.omega, end, target)), REQ)
    item = verdicts["final_omega"]
    assert item.value == pytest.approx(REQ.final_omega_tolerance * (1 - side * STEP), rel=1e-9)
    assert item.passed is (side > 0)


@pytest.mark.parametrize(
    ("name", "field", "limit"),
    [
        ("final_angle", "angle", REQ.final_angle_tolerance),
        ("final_angle_rate", "angle_rate", REQ.final_angle_rate_tolerance),
    ],
)
@pytest.mark.parametrize("side", [-1, 1])
def test_arms_straight_at_tf_just_inside_and_outside(base, name, field, limit, side):
    values = getattr(base, field)
    end = base.t >= 199.0
    changed = shifted(field, values, end, -limit * (1 - side * STEP))
    item = evaluate(trajectory(**{field: changed}), REQ)[name]
    assert item.value == pytest.approx(limit * (1 - side * STEP), rel=1e-9)
    assert item.passed is (side > 0)


@pytest.mark.parametrize("side", [-1, 1])
def test_spool_arms_fully_out_just_before_and_after_t_f(side):
    verdicts = evaluate(trajectory(deployed_at=REQ.final_time * (1 - side * STEP)), REQ)
    item = verdicts["deployed"]
    assert [i.name for i in verdicts.items] == list(REQUIREMENT_NAMES)
    assert item.margin == pytest.approx(side * STEP * REQ.final_time, rel=1e-6)
    assert item.passed is (side > 0) and verdicts.passed is (side > 0)


def test_spool_arms_that_never_come_out_fail_deployed():
    item = evaluate(trajectory(deployed_at=math.inf), REQ)["deployed"]
    assert not item.passed and item.value == math.inf


@pytest.mark.parametrize("side", [-1, 1])
def test_residual_oscillation_counts_only_the_final_window(base, side):
    angle = base.angle.copy()
    angle[(base.t > 150) & (base.t < 159)] = 0.5  # before the window (160-200 s): ignored
    angle[np.abs(base.t - 180.0) < 0.5] = REQ.residual_amplitude * (1 - side * STEP)
    item = evaluate(trajectory(angle=angle), REQ)["residual_oscillation"]
    assert item.value == pytest.approx(REQ.residual_amplitude * (1 - side * STEP), rel=1e-9)
    assert item.passed is (side > 0)


@pytest.mark.parametrize("side", [-1, 1])
def test_torque_bounds_rate_and_power_just_inside_and_outside(base, side):
    t = base.t
    bump = np.abs(t - 50.0) < 0.5
    high = shifted("torque", base.torque, bump, REQ.torque_max * (1 - side * STEP))
    assert evaluate(trajectory(torque=high), REQ)["torque_max"].passed is (side > 0)
    low = shifted("torque", base.torque, bump, side * 10.0)
    assert evaluate(trajectory(torque=low), REQ)["torque_min"].passed is (side > 0)
    rate = REQ.torque_rate_max * (1 - side * STEP)
    ramp = np.minimum(rate * t, 1000.0)
    item = evaluate(trajectory(torque=ramp), REQ)["torque_rate"]
    assert item.value == pytest.approx(rate, rel=1e-9)
    assert item.passed is (side > 0)
    power_torque = REQ.power_max * (1 - side * STEP) / base.omega.max()
    flat = np.full_like(t, power_torque)
    item = evaluate(trajectory(torque=flat), REQ)["power"]
    assert item.value == pytest.approx(REQ.power_max * (1 - side * STEP), rel=1e-6)
    assert item.passed is (side > 0)


def test_a_hub_that_stops_fails_reversal_and_a_short_run_fails_the_final_ones(base):
    omega = base.omega.copy()
    omega[np.abs(base.t - 20.0) < 1.0] = 0.0
    verdicts = evaluate(trajectory(omega=omega), REQ)
    assert not verdicts["hub_reversal"].passed  # min ω = 0: the hub stopped
    short = base.t <= 120.0
    cut = Trajectory(
        base.t[short],
        base.omega[short],
        base.torque[short],
        base.angle[short],
        base.angle_rate[short],
    )
    verdicts = evaluate(cut, REQ)
    assert verdicts["reaches_final_time"].margin == pytest.approx(-80.0)
    assert {"reaches_final_time", "final_omega", "final_angle"} <= {
        i.name for i in verdicts.failing
    }


def test_a_margin_within_the_resolution_counts_as_met(base):
    omega = base.omega.copy()
    omega[np.abs(base.t - 20.0) < 1.0] = REQ.omega_min * (1 - 0.5 * RESOLUTION)
    assert evaluate(trajectory(omega=omega), REQ)["omega_min"].passed


def test_without_arm_angles_those_requirements_are_not_measured(base):
    fe_like = Trajectory(base.t, base.omega, base.torque, source="fe")
    verdicts = evaluate(fe_like, REQ)
    assert verdicts.unmeasured == ["final_angle", "final_angle_rate", "residual_oscillation"]
    assert verdicts.passed and math.isnan(verdicts["final_angle"].margin)
    assert "not measured on the fe" in verdicts.message


def test_defaults_come_from_the_case(web_parameters):
    """REFERENCES §7 defaults: ω_min and ω_f of the case, 1 %, 0.01 rad, 0.001 rad/s, 20 %."""
    req = resolve(None, web_parameters)
    assert req.omega_min == pytest.approx(math.pi / 20)
    assert req.omega_f == pytest.approx(3 * math.pi / 10)
    assert (req.final_omega_tolerance, req.final_angle_tolerance) == (0.01, 0.01)
    assert (req.final_angle_rate_tolerance, req.residual_window) == (0.001, 0.2)
    assert (req.torque_max, req.final_time) == (50e3, 200.0)
    assert req.torque_rate_max is None and req.power_max is None


def test_a_requirements_table_overrides_and_bad_values_are_one_line_errors():
    case = {"parameters": {"omega_min": 0.2}, "requirements": {"final_omega_tolerance": 0.02}}
    req = case_requirements(case)
    assert (req.omega_min, req.final_omega_tolerance) == (0.2, 0.02)
    for table, field in (
        ({"omega_min": math.nan}, "omega_min"),
        ({"torque_max": -1}, "torque_max"),
        ({"omega_f_tol": 0.1}, "omega_f_tol"),
    ):
        with pytest.raises(InputError, match=rf"\[requirements\]\.{field}"):
            case_requirements({"requirements": table})
