"""The shipped web examples of issue 19, each on its first mesh (the meshes of web-case1.toml):
limits never lower the optimum and hold between the nodes, the minimum time is bracketed by
fixed-t_f solves, the motor's work balances the energy, and the arm tension is reported."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench.mathns import NUMPY
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.transcription import MeshGeometry
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.case import load_case
from workbench.spinweb.diagnosis import diagnose, limit_blame
from workbench.spinweb.ocp import COIL_OFF, STRAIGHT, web_ocp
from workbench.spinweb.optimal_requirements import optimal_requirements
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
FIRST_MESH = SolveOptions(refine=False)


def _solved(data):
    case = load_case(data)
    return case, solve_on_mesh(case.problem, FIRST_MESH)


@pytest.fixture(scope="module")
def case1():
    return _solved(CASES / "web-case1.toml")


def _dense(phase, per_node=40):
    t = np.linspace(phase.t0, phase.tf, per_node * phase.mesh.total_nodes)
    return {**phase.interpolate(t), "t": t}


def test_the_power_limit_raises_the_optimum_and_holds_at_and_between_the_nodes(case1):
    _, base = case1
    case, solution = _solved(CASES / "web-power-limited.toml")
    assert solution.status == "optimal"
    assert solution.objective >= base.objective
    # case 1 peaks at 434 W, so the 400 W limit binds and costs something
    assert solution.objective > (1 + 1e-4) * base.objective
    for phase in solution.phases:
        torque, omega = phase.controls[0], phase.states[0]
        assert (torque * omega).max() <= 400.0 * (1 + 1e-6)
        dense = _dense(phase)
        # between the nodes the polynomials overshoot at the junctions (1% on this first mesh;
        # refinement removes it, see the refined test below)
        assert (dense["torque"] * dense["omega"]).max() <= 400.0 * (1 + 2e-2)


def test_the_refined_power_limited_optimum_holds_its_limit_between_the_nodes():
    """With refinement (which splits a segment where a path constraint's interpolant passes its
    bound by more than mesh_tol relative), P = M ω ≤ 400 W holds on the dense interpolation to
    1e-6 relative, and the optimum stays above case 1's exactly feasible one (57554782.15)."""
    case = load_case(CASES / "web-power-limited.toml")
    solution = case.solve(SolveOptions(**case.solver.options()))
    assert solution.status == "optimal"
    assert solution.objective > (1 + 1e-4) * 57554782.15
    for phase in solution.phases:
        dense = _dense(phase, per_node=200)
        assert (dense["torque"] * dense["omega"]).max() <= 400.0 * (1 + 1e-6)


def test_the_rate_limit_raises_the_optimum_and_bounds_the_torque_rate(case1):
    _, base = case1
    case, solution = _solved(CASES / "web-rate-limited.toml")
    assert solution.status == "optimal"
    assert solution.objective > (1 + 1e-3) * base.objective
    coil, straight = solution.phase(COIL_OFF), solution.phase(STRAIGHT)
    assert coil.states[3, 0] == pytest.approx(0.0, abs=1e-6)  # M(0) = 0: from rest
    for phase in (coil, straight):
        dense = _dense(phase)
        assert np.abs(dense["torque_rate"]).max() <= 1500.0 * (1 + 1e-6)


def test_minimum_time_is_bracketed_by_fixed_final_time_solves():
    """t_f* from the min-time solve; with t_f fixed 2% below it the same problem (cost ∫M²) is
    infeasible, 2% above it feasible: the second method confirms t_f*."""
    case, solution = _solved(CASES / "web-min-time.toml")
    assert solution.status == "optimal"
    t_star = solution.phases[-1].tf
    assert solution.objective == pytest.approx(t_star, rel=1e-12)  # mayer = final_time()
    assert solution.max_defect <= 1e-3  # re-integration of the first mesh's torque (CVODES)
    assert max(p.controls[0].max() for p in solution.phases) >= 0.999 * 50e3  # bang at M_max
    verdicts = {}
    for factor in (0.98, 1.02):
        params = case.parameters.model_copy(update={"final_time": factor * t_star})
        ocp = case.ocp.model_copy(
            update={"mayer": None, "lagrange": "torque^2", "free_final_time": False}
        )
        fixed = solve_on_mesh(web_ocp(params, ocp), FIRST_MESH, previous=solution)
        verdicts[factor] = fixed.status
    assert verdicts == {0.98: "infeasible", 1.02: "optimal"}


def test_the_work_of_the_least_energy_optimum_balances_the_straight_arm_energy():
    """On straight arms dE/dt = M ω (docs/references.md §2): ∫ P dt over the straight phase
    equals E(t_f) − E(t_s) of the solution (a conservation law, not the solver's objective)."""
    case, solution = _solved(CASES / "web-energy.toml")
    assert solution.status == "optimal"
    straight = solution.phase(STRAIGHT)
    dense = _dense(straight, per_node=80)
    work = np.trapezoid(dense["torque"] * dense["omega"], dense["t"])
    p = case.parameters.constants()
    energies = [hc.straight_invariants(straight.states[:, i], p, NUMPY)[1] for i in (0, -1)]
    assert work == pytest.approx(energies[1] - energies[0], rel=1e-4)


def test_tension_min_is_the_least_arm_tension_and_can_be_imposed(case1):
    """tension_min equals nN computed from the regime formulas directly (Eqs. 3.19, 3.30); nN ≥ 0
    as a path constraint is inactive on case 1 and leaves its optimum unchanged."""
    case, solution = case1
    p = case.parameters.constants()
    lowest = []
    for phase, tension in (
        (solution.phase(COIL_OFF), hc.coiled_clockwise_tension),
        (solution.phase(STRAIGHT), hc.straight_tension),
    ):
        dense = _dense(phase, per_node=20)
        x = [dense[name] for name in ("omega", "alpha", "alpha_dot")]
        lowest.append(tension(x, [dense["torque"]], p, NUMPY).min())
    summary = case.summary(solution)
    assert summary["tension_min"] == pytest.approx(min(lowest), rel=1e-9)
    assert summary["tension_min"] > 0
    data = copy.deepcopy(read_toml(CASES / "web-case1.toml"))
    data["ocp"]["path"] = [{"expr": "nN", "lower": 0.0, "name": "taut arms", "scale": 1e3}]
    _, taut = _solved(data)
    assert taut.objective == pytest.approx(solution.objective, rel=1e-9)


@pytest.mark.parametrize(
    ("mayer", "peak", "figure"),
    [
        ("peak_torque + 1e-6*peak_power", "peak_torque", "torque_peak"),
        ("peak_power + 1e-6*peak_torque", "peak_power", "power_peak"),
    ],
)
def test_the_least_peak_is_no_higher_than_case_1s_and_bounds_every_node(case1, mayer, peak, figure):
    """web-peak.toml (the requirements sweep's case) at t_f = 200 s: case 1's optimum is a
    feasible point of the min-max problem, so the least peak is at most case 1's peak; the peak
    parameter bounds the torque (or M ω) at every node and equals the summary's peak."""
    base_case, base = case1
    data = copy.deepcopy(read_toml(CASES / "web-peak.toml"))
    data["ocp"]["mayer"] = mayer
    case, solution = _solved(data)
    assert solution.status == "optimal"
    least = solution.parameters[peak]
    summary = case.summary(solution)
    assert least <= base_case.summary(base)[figure]
    assert least < 0.95 * base_case.summary(base)[figure]  # and noticeably lower
    for phase in solution.phases:
        torque, omega = phase.controls[0], phase.states[0]
        values = torque if peak == "peak_torque" else torque * omega
        assert values.max() <= least * (1 + 1e-6)
    assert summary[f"parameter_{peak}"] == least
    if peak == "peak_torque":
        assert summary["torque_peak"] == pytest.approx(least, rel=1e-6)


def test_optimal_requirements_rows_pair_the_two_objectives_by_final_time():
    points = pd.DataFrame(
        [
            {"ocp.mayer": "peak_torque + x", "parameters.final_time": 100.0, "status": "optimal"}
            | {"parameter_peak_torque": 2252.4, "parameter_peak_power": 700.0},
            {"ocp.mayer": "peak_power + x", "parameters.final_time": 100.0, "status": "optimal"}
            | {"parameter_peak_torque": 3000.0, "parameter_peak_power": 450.5},
            {"ocp.mayer": "peak_torque + x", "parameters.final_time": 50.0, "status": "infeasible"}
            | {"parameter_peak_torque": 1.0, "parameter_peak_power": 1.0},
        ]
    )
    rows = optimal_requirements(points)
    assert rows["final_time"].tolist() == [50.0, 100.0]
    assert rows.loc[1, "torque_peak"] == 2252.4 and rows.loc[1, "power_peak"] == 450.5
    assert (
        np.isnan(rows.loc[0, "torque_peak"]) and rows.loc[0, "peak_torque_status"] == "infeasible"
    )


def test_a_free_final_time_weighed_against_the_torque_lies_between_the_bounds():
    """min ∫M² dt + w t_f with t_f free in [1, 200] s: the optimum's t_f is inside its bounds and
    above the minimum time, and J − w t_f is the Gauss-Lobatto quadrature of M² (Eq. 3.59)."""
    data = copy.deepcopy(read_toml(CASES / "web-case1.toml"))
    data["ocp"].update(
        mayer="2e5*final_time()", free_final_time=True, final_time_lower=1.0, final_time_upper=200.0
    )
    case, solution = _solved(data)
    assert solution.status == "optimal"
    t_f = solution.phases[-1].tf
    assert 4.2 < t_f < 199.0  # web-min-time: t_f* = 4.12 s
    quadrature = 0.0
    for phase in solution.phases:
        weights = MeshGeometry.of(phase.mesh).node_weight * (phase.tf - phase.t0)
        quadrature += float(weights @ phase.controls[0] ** 2)
    assert solution.objective - 2e5 * t_f == pytest.approx(quadrature, rel=1e-9)


def test_the_diagnosis_blames_an_infeasible_power_limit_and_not_a_feasible_one():
    """300 W cannot hold ω ≥ π/20 (the elastic solve needs an ω slack with the limit and none
    without it); at the shipped 400 W nothing stated is violated, so nothing is blamed."""
    case = load_case(CASES / "web-power-limited.toml")
    assert limit_blame(case.parameters, case.ocp) is None
    (power,) = case.ocp.path
    strict = case.ocp.model_copy(update={"path": [power.model_copy(update={"upper": 300.0})]})
    budget, elastic, blame = diagnose(case.parameters, strict)
    assert budget.endswith("(within budget)")
    assert "omega >= omega_min misses by" in elastic
    assert blame == "without power every stated constraint can be met: power makes it infeasible"
