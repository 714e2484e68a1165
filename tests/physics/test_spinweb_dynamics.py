"""Hub-coiled model: yo-yo exact solution, invariants H and E, yo-yo cycles, mirror symmetry,
continuity at the switch, and the same functions building CasADi expressions."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench.laws import make_law
from workbench.mathns import NUMPY, casadi_namespace
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb import WebParameters
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state

TIGHT = {"rtol": 1e-12, "atol": 1e-12}


def test_yoyo_matches_the_exact_solution_and_stops_at_r_sqrt_c():
    params = WebParameters(web_mass=0.0)
    p = params.constants()
    omega_0, r = params.omega_0, p.hub_radius
    c = 1 + p.hub_inertia / (p.corner_mass * r**2)

    def exact(t):
        return omega_0 * (c - omega_0**2 * t**2) / (c + omega_0**2 * t**2)

    t0 = params.initial_length / (r * omega_0)
    alpha0 = hc.initial_alpha(p, hc.CLOCKWISE, params.initial_length, NUMPY)
    options = SimulationOptions(t_start=t0, t_end=60.0, stop_on_hub_reversal=True, **TIGHT)
    result = simulate(
        HUB_COILED, p, make_law("none"), [exact(t0), alpha0, omega_0], "coiled_clockwise", options
    )
    assert result.status == "hub_reversed"
    assert np.max(np.abs(result.omega - exact(result.t))) / omega_0 < 1e-6
    assert np.allclose(result.states["alpha_dot"], omega_0, rtol=1e-9)
    assert result.t_reached == pytest.approx(math.sqrt(c) / omega_0, rel=1e-9)
    assert result.length[-1] == pytest.approx(r * math.sqrt(c), rel=1e-8)
    # in the yo-yo limit the model's H and E are the true, conserved ones
    assert np.ptp(result.angular_momentum) / result.angular_momentum[0] < 1e-9
    assert np.ptp(result.energy) / result.energy[0] < 1e-9


def _straight_run(law, t_end=200.0):
    params = WebParameters()
    options = SimulationOptions(t_end=t_end, **TIGHT)
    x0 = [0.6, -0.4, 0.3]
    return simulate(HUB_COILED, params.constants(), law, x0, "straight", options)


def test_straight_regime_conserves_h_and_e_without_torque():
    result = _straight_run(make_law("none"))
    assert set(result.regime) == {"straight"}
    h, e = result.angular_momentum, result.energy
    assert np.max(np.abs(h - h[0])) / abs(h[0]) < 1e-8
    assert np.max(np.abs(e - e[0])) / abs(e[0]) < 1e-8


def test_straight_regime_h_and_e_change_by_torque_impulse_and_work():
    law = make_law("mk", torque_max=800.0, omega_0=0.9)
    result = _straight_run(law, t_end=100.0)
    assert set(result.regime) == {"straight"}
    h, e = result.angular_momentum, result.energy
    assert np.max(np.abs(result.torque)) > 100.0
    assert np.max(np.abs(h - h[0] - result.torque_impulse)) / np.max(np.abs(h)) < 1e-6
    assert np.max(np.abs(e - e[0] - result.torque_work)) / np.max(np.abs(e)) < 1e-6
    # the impulse state against an independent quadrature of the sampled torque
    assert np.trapezoid(result.torque, result.t) == pytest.approx(
        result.torque_impulse[-1], rel=1e-3
    )


def test_uncontrolled_web_coils_off_and_on_at_least_twice_in_300_s():
    params = WebParameters()
    x0, regime = hub_coiled_initial_state(params)
    result = simulate(
        HUB_COILED, params.constants(), make_law("none"), x0, regime, SimulationOptions(t_end=300)
    )
    switches = [e for e in result.events if e.kind == "regime"]
    regimes = [e.regime for e in switches]
    assert regimes.count("straight") >= 4  # coil-off ends twice per cycle
    assert sum(r != "straight" for r in regimes) >= 2  # coil-on at least twice
    pairs = zip(regimes[:-1], regimes[1:], strict=True)
    assert all((a == "straight") != (b == "straight") for a, b in pairs)
    assert result.status == "hub_reversed"


@pytest.mark.parametrize("torques", [(0.0, 0.0), (0.0, 4000.0, 2500.0, 0.0)])
def test_mirrored_coiling_mirrors_the_trajectory(torques):
    """Mirror: (ω, α, α̇, M) -> (−ω, −α, −α̇, −M); clockwise coiling becomes counter-clockwise."""
    params = WebParameters()
    times = np.linspace(0.0, 40.0, len(torques))
    options = SimulationOptions(t_end=80.0, rtol=1e-11, atol=1e-11)
    runs = []
    for coiling, sign in (("clockwise", 1.0), ("counterclockwise", -1.0)):
        law = make_law("tabulated", times=list(times), torques=[sign * m for m in torques])
        x0, regime = hub_coiled_initial_state(params, coiling)
        runs.append(simulate(HUB_COILED, params.constants(), law, x0, regime, options))
    cw, ccw = runs
    assert len(cw.events) >= 3
    assert [e.t for e in cw.events] == pytest.approx([e.t for e in ccw.events], rel=1e-8)
    mirror = {
        "coiled_clockwise": "coiled_counterclockwise",
        "coiled_counterclockwise": "coiled_clockwise",
        "straight": "straight",
    }
    assert [mirror[e.regime] for e in cw.events] == [e.regime for e in ccw.events]
    grid = np.linspace(0, 80, 401)
    for name in ("omega", "alpha", "alpha_dot"):
        a = np.interp(grid, cw.t, cw.states[name])
        b = np.interp(grid, ccw.t, ccw.states[name])
        assert np.max(np.abs(a + b)) < 1e-6 * np.max(np.abs(a))
    assert np.allclose(cw.length, np.interp(cw.t, ccw.t, ccw.length), rtol=1e-6)


def test_omega_dot_is_continuous_at_the_coil_off_switch():
    p = WebParameters().constants()
    x = [0.7, -math.pi / 2, 0.4]
    coiled = hc.coiled_clockwise_rhs(x, [300.0], p, NUMPY)
    straight = hc.straight_rhs(x, [300.0], p, NUMPY)
    assert coiled[0] == pytest.approx(straight[0], rel=1e-14)
    # α̈ differs by the coiling term −(a/b) r α̇² that vanishes with the hub contact
    a, b = p.a(p.max_length, NUMPY), p.b(p.max_length, NUMPY)
    assert coiled[2] - straight[2] == pytest.approx(-(a / b) * p.hub_radius * 0.4**2, rel=1e-12)
    t_coiled = hc.coiled_clockwise_tension(x, [300.0], p, NUMPY)
    assert t_coiled == pytest.approx(hc.straight_tension(x, [300.0], p, NUMPY), rel=1e-13)


@pytest.mark.parametrize(
    "rhs", [hc.coiled_clockwise_rhs, hc.straight_rhs, hc.coiled_counterclockwise_rhs]
)
def test_regime_functions_build_casadi_expressions(rhs):
    import casadi as ca

    cas = casadi_namespace()
    p = WebParameters().constants()
    x, u = ca.SX.sym("x", 3), ca.SX.sym("u", 1)
    function = ca.Function("f", [x, u], [ca.vertcat(*rhs(x, u, p, cas))])
    point = [0.8, 2.1 if rhs is hc.coiled_counterclockwise_rhs else -2.1, 0.5]
    if rhs is hc.straight_rhs:
        point[1] = 0.3
    numeric = rhs(point, [250.0], p, NUMPY)
    assert np.allclose(np.array(function(point, [250.0])).ravel(), numeric, rtol=1e-14)


def test_simulated_coil_off_agrees_with_plain_solve_ivp():
    params = WebParameters()
    p = params.constants()
    x0, regime = hub_coiled_initial_state(params)
    law = make_law("mk", torque_max=3000.0, omega_0=params.omega_0)

    def fun(t, x):
        return hc.coiled_clockwise_rhs(x, [law.torque(x[0], t)], p, NUMPY)

    def coil_off(t, x):
        return x[1] + math.pi / 2

    coil_off.terminal = True
    reference = solve_ivp(fun, (0, 50), x0, method="Radau", rtol=1e-11, atol=1e-11, events=coil_off)
    options = SimulationOptions(t_end=50.0, stop_when_straight=True, **TIGHT)
    result = simulate(HUB_COILED, p, law, x0, regime, options)
    assert result.straight_time == pytest.approx(reference.t_events[0][0], rel=1e-8)
    assert result.omega[-1] == pytest.approx(reference.y_events[0][0][0], rel=1e-7)
