"""The elastic (phase-1) problem (workbench/ps/elastic.py) on problems with known answers."""

import math

import pytest

from workbench.errors import InputError
from workbench.ocp.expr import final
from workbench.ocp.model import Problem
from workbench.ps.elastic import SoftBound, SoftFinal, elastic_problem, elastic_solve
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh


def double_integrator(x_final: float) -> Problem:
    """|u| ≤ 1, t_f = 1, x(0) = v(0) = v(1) = 0, x(1) = x_final: reachable up to 0.25."""
    problem = Problem("double_integrator")
    phase = problem.add_phase("main", initial_time=0.0, final_time=1.0, segments=4, nodes=6)
    x = phase.add_state("x", initial=0.0, final=x_final)
    v = phase.add_state("v", initial=0.0, final=0.0)
    u = phase.add_control("u", -1.0, 1.0)
    phase.set_dynamics({x: v, v: u})
    return problem


def descent(side: str) -> Problem:
    """ẋ = u, |u| ≤ 1, x(0) = ±0.5, x ≥ 0.5 (x ≤ −0.5), x(1) = 0: the bound must give 0.5."""
    sign = 1.0 if side == "lower" else -1.0
    problem = Problem("descent")
    phase = problem.add_phase("main", initial_time=0.0, final_time=1.0, segments=2, nodes=6)
    bound = (0.5, math.inf) if side == "lower" else (-math.inf, -0.5)
    x = phase.add_state("x", *bound, initial=sign * 0.5)
    phase.set_dynamics({x: phase.add_control("u", -1.0, 1.0)})
    problem.add_boundary(final("x"), label="x(1) = 0")
    return problem


def test_unreachable_final_condition_misses_by_the_reachable_gap():
    """x(1) = 0.3 asked, 0.25 reachable (bang-bang, switch at t = 1/2): slack 0.05."""
    soft = SoftFinal("x", "main", 0.3)
    report = elastic_solve(double_integrator(0.3), finals=[soft])
    assert report.status == "optimal"
    assert report.violated == ["final x"]
    assert report.violations["final x"] == pytest.approx(0.05, abs=1e-6)
    assert report.message() == "elastic solve: final x misses by 0.05"


def test_reachable_final_condition_needs_no_slack():
    report = elastic_solve(double_integrator(0.2), finals=[SoftFinal("x", "main", 0.2)])
    assert report.status == "optimal" and report.violated == []
    assert "every stated constraint can be met" in report.message()


@pytest.mark.parametrize("side", ["lower", "upper"])
def test_soft_state_bound_reports_its_largest_shortfall(side):
    """Keep |x| at 0.5 until t = 1/2, then go to 0 at full rate: ∫ s dt = 1/8, max s = 1/2."""
    soft = SoftBound("x", ("main",), side=side, weight=2.0, label="x bound")
    elastic = elastic_problem(descent(side), bounds=[soft])
    solution = solve_on_mesh(elastic, SolveOptions(refine=False))
    assert solution.objective == pytest.approx(2.0 / 8, rel=1e-6)  # IPOPT relaxes bounds by 1e-8
    report = elastic_solve(descent(side), bounds=[soft])
    assert report.violated == ["x bound"]
    assert report.violations["x bound"] == pytest.approx(0.5, abs=1e-6)


def test_the_original_problem_is_left_as_it_was():
    problem = double_integrator(0.3)
    elastic_problem(problem, finals=[SoftFinal("x", "main", 0.3)])
    assert problem.phases[0].states["x"].final.lower == 0.3
    assert list(problem.parameters) == [] and problem.boundary == []


def test_bad_soft_constraints_are_one_line_input_errors():
    problem = double_integrator(0.3)
    with pytest.raises(InputError, match="has no state 'w'"):
        elastic_problem(problem, finals=[SoftFinal("w", "main", 0.0)])
    with pytest.raises(InputError, match="no finite lower bound"):
        elastic_problem(problem, bounds=[SoftBound("x", ("main",))])
    with pytest.raises(InputError, match="weight"):
        elastic_problem(problem, finals=[SoftFinal("x", "main", 0.3, weight=0.0)])
    with pytest.raises(InputError, match="soft twice"):
        elastic_problem(problem, finals=[SoftFinal("x", "main", 0.3)] * 2)
    with pytest.raises(InputError, match="no constraint made soft"):
        elastic_problem(problem)
    with pytest.raises(InputError, match="side"):
        elastic_problem(problem, bounds=[SoftBound("x", ("main",), side="both")])
