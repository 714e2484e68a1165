"""Continuation (homotopy) in a problem datum: reach a hard problem through easier neighbours.

Each step problem is solved on its own (first) mesh without refinement, warm-started from the
previous step's solution; the target is then solved with hp refinement (``solve``) from the
last step.  A step that fails ends the continuation and its solution is returned.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import replace

from workbench.ocp.model import Problem
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.solution import MeshIteration, Solution
from workbench.ps.solve import solve


def solve_by_continuation(
    target: Problem,
    problem_at: Callable[[float], Problem],
    steps: Iterable[float],
    options: SolveOptions,
    progress: Callable[[MeshIteration], None] | None = None,
) -> Solution:
    """Solve ``problem_at(value)`` for each of ``steps`` in turn, then ``target`` (module
    docstring); ``progress`` sees the target's mesh passes."""
    fixed_mesh = replace(options, refine=False)
    previous = None
    for value in steps:
        step = solve_on_mesh(problem_at(value).validate(), fixed_mesh, previous=previous)
        if not step.success:
            return step
        previous = step
    return solve(target, options, previous=previous, progress=progress)
