"""One solve on a fixed mesh: transcribe, run a backend, decode, verify."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from solvers import DEFAULT_BACKEND, NLPOptions, get_backend
from workbench.errors import InputError
from workbench.limits import DEFAULT_SOLVE_SECONDS, MAX_NLP_BYTES, MAX_TOTAL_NODES
from workbench.ocp.model import Mesh, Problem
from workbench.ps.decode import decode_phase
from workbench.ps.guess import initial_values, phase_guesses
from workbench.ps.solution import Solution
from workbench.ps.transcription import Transcription
from workbench.ps.verify import verify


@dataclass
class SolveOptions:
    """How to solve: backend and its :class:`~solvers.base.NLPOptions` (``nlp_tol``,
    ``max_iterations``, ``verbose``, ``backend_options``), guess, refinement and its limits.

    ``mesh_tol`` is the refinement's tolerance on the scaled re-integration error; ``nlp_tol``
    the backend's convergence tolerance; ``max_seconds`` the wall-clock budget of the whole
    solve (every mesh pass), after which it ends ``not_converged``.  Out-of-range values raise a
    one-line InputError.
    """

    solver: str = DEFAULT_BACKEND
    nlp_tol: float = 1e-10
    max_iterations: int = 3000
    verbose: bool = False
    guess: str = "auto"
    refine: bool = True
    mesh_tol: float = 1e-6
    #: Also require the objective to change by at most this much (relative) between the last two
    #: passes; None accepts the first mesh within ``mesh_tol``.
    objective_tol: float | None = None
    max_mesh_iterations: int = 12
    max_segments: int = 200
    max_nodes: int = 3000
    min_degree: int = 3
    max_degree: int = 14
    max_seconds: float = DEFAULT_SOLVE_SECONDS
    #: Start from the ``previous`` solution's meshes, not the problem's first ones (a sweep point
    #: from its finished neighbour).  Primal only: its multipliers as well (IPOPT warm start,
    #: mu_init 1e-6) took 307 iterations on case 1's omega_f neighbour against 21 without.
    mesh_from_previous: bool = False
    #: Passed to the backend as is (IPOPT options for ``ipopt``, sqpmethod options for ``sqp``).
    backend_options: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        positive = ("nlp_tol", "mesh_tol", "objective_tol", "max_iterations")
        positive += ("max_mesh_iterations", "max_segments", "max_nodes", "max_seconds")
        for name in positive:
            value = getattr(self, name)
            if value is not None and not (value > 0 and math.isfinite(value)):
                raise InputError(
                    f"SolveOptions.{name}",
                    f"must be positive and finite (got {value!r})",
                    "give a number > 0",
                )
        if self.max_nodes > MAX_TOTAL_NODES:
            raise InputError(
                "SolveOptions.max_nodes",
                f"{self.max_nodes} is above the limit of {MAX_TOTAL_NODES} nodes",
                f"give at most {MAX_TOTAL_NODES}",
            )
        if not 1 <= self.min_degree <= self.max_degree:
            raise InputError(
                "SolveOptions.min_degree",
                f"{self.min_degree} with max_degree {self.max_degree}",
                "need 1 <= min_degree <= max_degree",
            )


#: Estimated bytes per Jacobian nonzero of the NLP: the CasADi expression graph, its derivatives,
#: IPOPT's copies and the MUMPS factors (measured on the brachistochrone at 50 x 20 and 100 x 50
#: nodes: 320-520 bytes per nonzero of peak resident memory; twice that for the factor fill of a
#: converging run).
BYTES_PER_NONZERO = 1000


def nlp_size(problem: Problem, meshes: Mapping[str, Mesh] | None = None) -> tuple[int, int]:
    """(variables, Jacobian nonzeros) of the NLP of ``problem`` on ``meshes``, estimated from
    the mesh alone (nothing is built): each LGL segment couples all its nodes."""
    meshes = dict(meshes or {})
    variables = len(problem.parameters)
    nonzeros = 0
    for phase in problem.phases:
        mesh = meshes.get(phase.name, phase.mesh)
        states, controls = len(phase.states), len(phase.controls)
        width = states + controls + 2 + len(problem.parameters)
        variables += mesh.total_nodes * (states + controls) + 2
        for degree in mesh.degrees:
            nonzeros += degree * states * (degree + 1 + width)
        nonzeros += mesh.total_nodes * len(phase.path) * width
    return variables, nonzeros


def nlp_too_large(problem: Problem, meshes: Mapping[str, Mesh] | None = None) -> str | None:
    """Why the NLP on ``meshes`` is too large to build (over
    :data:`~workbench.limits.MAX_TOTAL_NODES` nodes or an estimated
    :data:`~workbench.limits.MAX_NLP_BYTES`), or None; from the mesh alone."""
    meshes = dict(meshes or {})
    nodes = sum(meshes.get(p.name, p.mesh).total_nodes for p in problem.phases)
    if nodes > MAX_TOTAL_NODES:
        return f"{nodes} nodes, above the limit of {MAX_TOTAL_NODES}"
    variables, nonzeros = nlp_size(problem, meshes)
    estimate = nonzeros * BYTES_PER_NONZERO
    if estimate > MAX_NLP_BYTES:
        return (
            f"the NLP ({variables} variables, {nonzeros} Jacobian nonzeros) needs about "
            f"{estimate / 2**30:.1f} GiB, above the limit of {MAX_NLP_BYTES / 2**30:.0f} GiB"
        )
    return None


def check_nlp_size(problem: Problem, meshes: Mapping[str, Mesh] | None = None) -> None:
    """InputError when the NLP of the given (initial) meshes is too large
    (:func:`nlp_too_large`), checked before anything is built."""
    reason = nlp_too_large(problem, meshes)
    if reason is not None:
        raise InputError("mesh", reason, "use fewer or smaller segments")


def solve_on_mesh(
    problem: Problem,
    options: SolveOptions,
    meshes: Mapping[str, Mesh] | None = None,
    previous: Solution | None = None,
    check: bool = True,
    max_seconds: float | None = None,
) -> Solution:
    """One NLP solve on the given meshes (the problem's own by default).

    ``check`` re-integrates the result to fill ``max_defect`` (refinement does it once, at the end).
    ``max_seconds`` is the time left for the NLP (default ``options.max_seconds``).
    """
    max_seconds = options.max_seconds if max_seconds is None else max_seconds
    start = time.perf_counter()
    tr = Transcription(problem, meshes)
    guesses = phase_guesses(problem, options.guess, previous)
    values0 = initial_values(tr, guesses, previous.parameters if previous else None)
    transcribe_seconds = time.perf_counter() - start
    backend = get_backend(options.solver)
    reason = backend.unavailable_reason()
    nlp = tr.nlp(values0)
    nlp_options = NLPOptions(
        max_seconds=max_seconds,
        nlp_tol=options.nlp_tol,
        max_iterations=options.max_iterations,
        verbose=options.verbose,
        near_optimal_start=previous is not None and previous.success,
        backend_options=dict(options.backend_options),
    )
    result = backend.unavailable_result(nlp, reason) if reason else backend.solve(nlp, nlp_options)
    if not np.all(np.isfinite(result.z)):
        values, lam_g = values0, None
    else:
        values, lam_g = tr.to_values(result.z), result.lam_g
    phases = [decode_phase(tr, layout, values, lam_g) for layout in tr.layouts]
    solution = Solution(
        problem=problem.name,
        status=result.status,
        message=result.message,
        objective=result.objective,
        iterations=result.iterations,
        setup_seconds=transcribe_seconds + result.setup_seconds,
        solve_seconds=result.solve_seconds,
        backend=result.backend,
        phases=phases,
        parameters={name: float(values[i]) for name, i in tr.parameter_index.items()},
        values=values,
        lam_g=lam_g,
    )
    if check and lam_g is not None:
        solution.max_defect = verify(problem, solution)
    return solution
