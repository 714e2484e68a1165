"""Why a web case fails (momentum budget, elastic solve) and ω_min continuation."""

from dataclasses import replace
from pathlib import Path

import pytest

from workbench.mathns import NUMPY
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.spinweb.case import load_case
from workbench.spinweb.diagnosis import elastic_solve, momentum_budget
from workbench.spinweb.pipeline import continuation_solve, solve_web_case
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"


def web_case(name: str = "web-case1", **parameters):
    data = read_toml(CASES / f"{name}.toml")
    for key, value in parameters.items():
        data["parameters"][key] = {"value": value}
    data["ocp"]["guess_torque_max"] = min(20e3, parameters.get("torque_bound", 20e3))
    return load_case(data, name)


def test_final_angular_momentum_of_the_straight_web_at_rest():
    """H_f = (J + a r² + 2 b r + b²/a) ω_f for straight arms along the radius (α = α̇ = 0)."""
    case = web_case()
    p = case.parameters.constants()
    a, b = p.a(p.max_length, NUMPY), p.b(p.max_length, NUMPY)
    r = p.hub_radius
    expected = (p.hub_inertia + a * r**2 + 2 * b * r + b**2 / a) * case.parameters.omega_f
    budget = momentum_budget(case.parameters)
    assert budget.final == pytest.approx(expected, rel=1e-12)
    assert budget.available == pytest.approx(50e3 * 200.0)
    assert budget.feasible


def test_case_outside_the_momentum_budget_is_infeasible_without_a_solve():
    case = web_case(omega_f=2.5, torque_bound=100.0)
    solution = solve_web_case(case, SolveOptions(**case.solver.options()))
    assert solution.status == "infeasible" and solution.iterations == 0
    assert "raise torque_bound or final_time" in solution.diagnosis[0]


def test_elastic_solve_of_a_feasible_case_needs_no_slack():
    case = web_case()
    report = elastic_solve(case.parameters, case.ocp)
    assert report.status == "optimal"
    assert report.violated == []
    assert max(report.violations.values()) < 1e-6


def test_elastic_solve_names_the_omega_floor_and_its_shortfall_is_tight():
    """ω_min = 0.5 with M ≤ 3 kN m cannot hold; just below the floor it reports, it can."""
    case = web_case(omega_min=0.5, torque_bound=3000.0)
    report = elastic_solve(case.parameters, case.ocp)
    assert report.violated == ["omega >= omega_min"]  # final conditions still reachable
    floor = 0.5 - report.violations["omega >= omega_min"]
    relaxed = web_case(omega_min=floor - 0.005, torque_bound=3000.0)
    solution = solve_on_mesh(relaxed.problem, SolveOptions(refine=False))
    assert solution.status == "optimal"


def test_elastic_solve_infeasible_when_the_hub_must_reverse():
    case = web_case(omega_min=0.4, torque_bound=1000.0)
    report = elastic_solve(case.parameters, case.ocp)
    assert report.status == "infeasible"
    assert "raise torque_bound" in report.message()


def test_continuation_in_omega_min_reaches_the_direct_optimum():
    """Case 2 (ω_min = π/10) on its first mesh: continuation from π/20 and a direct solve."""
    case = web_case("web-case2")
    options = replace(SolveOptions(**case.solver.options()), refine=False)
    direct = solve_on_mesh(case.problem, options)
    continued = continuation_solve(case, options)
    assert direct.status == continued.status == "optimal"
    assert continued.objective == pytest.approx(direct.objective, rel=1e-8)
