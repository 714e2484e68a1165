"""The solve entry point: a pure function of (problem, options, optional warm start)."""

from __future__ import annotations

from collections.abc import Callable

from workbench.ocp.model import Problem
from workbench.ps.mesh_solve import SolveOptions, check_nlp_size, solve_on_mesh
from workbench.ps.refine import refine
from workbench.ps.solution import MeshIteration, Solution


def solve(
    problem: Problem,
    options: SolveOptions | None = None,
    previous: Solution | None = None,
    progress: Callable[[MeshIteration], None] | None = None,
) -> Solution:
    """Solve ``problem``, with hp mesh refinement to ``options.mesh_tol`` unless disabled.

    ``previous`` warm-starts from a neighbouring solution; ``progress`` sees each mesh pass.
    An initial mesh too large to build is an InputError (:func:`check_nlp_size`); refinement
    stops before a mesh that would be.
    """
    options = options or SolveOptions()
    problem.validate()
    check_nlp_size(problem)
    if not options.refine:
        return solve_on_mesh(problem, options, previous=previous)
    return refine(problem, options, previous, progress)
