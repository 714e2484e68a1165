"""Continuation in a problem datum (workbench/ps/continuation.py) on Bryson–Denham."""

import pytest

from workbench.ocp.expr import final
from workbench.ocp.model import Problem
from workbench.ps.continuation import solve_by_continuation
from workbench.ps.mesh_solve import SolveOptions


def bryson_denham(limit: float) -> Problem:
    """x'' = u, x(0) = x(1) = 0, v(0) = 1, v(1) = −1, x ≤ l, min ∫ u²/2: J = 4/(9 l), l ≤ 1/6."""
    problem = Problem("bryson_denham")
    phase = problem.add_phase("main", initial_time=0.0, final_time=1.0, segments=6, nodes=6)
    x = phase.add_state("x", upper=limit, initial=0.0, final=0.0)
    v = phase.add_state("v", initial=1.0, final=-1.0)
    u = phase.add_control("u", guess=0.0)
    phase.set_dynamics({x: v, v: u})
    phase.set_lagrange(0.5 * u**2)
    return problem


def test_continuation_from_the_touch_point_to_l_one_ninth_reaches_j_4():
    """From l = 1/6 (the arc shrinks to a touch point) down to 1/9 (arc on [1/3, 2/3])."""
    steps = (1 / 6, 0.15, 0.13, 0.12)
    solution = solve_by_continuation(
        bryson_denham(1 / 9), bryson_denham, steps, SolveOptions(mesh_tol=1e-5)
    )
    assert solution.status == "optimal"
    assert solution.objective == pytest.approx(4.0, rel=1e-6)


def test_a_failing_step_ends_the_continuation_with_its_solution():
    """A step asking x(1) = 0.5 besides x(1) = 0 is infeasible: no later step, no target."""
    tried = []

    def problem_at(limit: float) -> Problem:
        tried.append(limit)
        problem = bryson_denham(limit)
        problem.add_boundary(final("x") - 0.5, label="x(1) = 0.5")
        return problem

    steps = (0.15, 0.12)
    solution = solve_by_continuation(bryson_denham(1 / 9), problem_at, steps, SolveOptions())
    assert tried == [0.15]
    assert not solution.success and solution.status == "infeasible"
