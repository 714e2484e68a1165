"""The robust solve of a web OCP case: budget check, direct solve, continuation, diagnosis.

1. The angular-momentum budget (:mod:`.diagnosis`) is checked first; a case outside it is
   reported infeasible without an NLP solve.
2. The direct solve: the simulated first guess, then hp refinement (``solve``).
3. If that fails, continuation in ω_min: the problem is re-solved on the case's first mesh for
   ω_min rising from half the target to the target, each step warm-started from the previous
   one, and the last step is refined from there.
4. If the case is still unsolved, the diagnosis lines (budget, elastic solve) are attached to the
   solution (``Solution.diagnosis``) and printed by ``workbench solve``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from workbench.ocp.model import Problem
from workbench.ps.continuation import solve_by_continuation
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solution import MeshIteration, Solution
from workbench.ps.solve import solve

from .diagnosis import diagnose, momentum_budget
from .ocp import OCPSection, apply_simulation_guess, guess_simulation, web_ocp
from .parameters import WebParameters

#: ω_min values of the continuation, as fractions of the target (the last step is the target).
CONTINUATION_FRACTIONS = (0.5, 0.75, 0.9, 1.0)


class WebProblem(Protocol):
    """What the pipeline reads of a web OCP case (:class:`.ocp_case.WebOCPCase`)."""

    problem: Problem
    parameters: WebParameters
    ocp: OCPSection


def solve_web_case(
    case: WebProblem,
    options: SolveOptions,
    progress: Callable[[MeshIteration], None] | None = None,
    continuation: bool = True,
    previous: Solution | None = None,
) -> Solution:
    """Solve ``case`` by the steps of the module docstring (``previous``: a warm start)."""
    budget = momentum_budget(case.parameters)
    if not budget.feasible:
        return Solution(
            problem=case.problem.name,
            status="infeasible",
            message=budget.message(),
            objective=float("nan"),
            iterations=0,
            setup_seconds=0.0,
            solve_seconds=0.0,
            backend=options.solver,
            phases=[],
            diagnosis=[budget.message()],
        )
    solution = solve(case.problem, options, previous=previous, progress=progress)
    if solution.success or not continuation:
        return _diagnosed(case, solution)
    continued = continuation_solve(case, options, progress)
    if continued.success:
        continued.message += f" (by continuation in omega_min after: {solution.message})"
        return continued
    return _diagnosed(case, solution)


def _diagnosed(case: WebProblem, solution: Solution) -> Solution:
    if not solution.success:
        solution.diagnosis = diagnose(case.parameters, case.ocp)
    return solution


def continuation_solve(
    case: WebProblem,
    options: SolveOptions,
    progress: Callable[[MeshIteration], None] | None = None,
) -> Solution:
    """ω_min continuation (step 3) by :func:`workbench.ps.continuation.solve_by_continuation`."""
    target = case.parameters.omega_min
    simulation = guess_simulation(case.parameters, case.ocp)  # the guess law ignores ω_min

    def problem_at(fraction: float) -> Problem:
        """The case's problem for ω_min = fraction·target, guessed from the case's simulation."""
        parameters = case.parameters.model_copy(update={"omega_min": float(fraction * target)})
        problem = web_ocp(parameters, case.ocp, case.problem.name)
        apply_simulation_guess(problem, simulation)
        return problem

    steps = CONTINUATION_FRACTIONS[:-1]
    return solve_by_continuation(case.problem, problem_at, steps, options, progress)
