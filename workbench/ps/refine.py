"""hp mesh refinement (after Liu, Hager & Rao's ph scheme) on the re-integration error.

Each pass estimates every segment's error with
:func:`~workbench.ps.error_estimate.segment_errors`.
A segment over tolerance whose polynomials look non-smooth (the last two Legendre coefficients
of some state or control carry more than ``SMOOTHNESS`` of its coefficient mass: a kink, a jump,
an active constraint switching on; judged from degree ``SMOOTHNESS_MIN_DEGREE`` up) is halved,
and so is one whose error p-refinement in the previous pass did not cut by ``STALL_RATIO`` (a
kink the coefficient tail missed: raising the degree there only moves the error around).
A smooth one of degree N gets P = ⌈log(e/tol) / log N⌉ more degrees if that stays within
``max_degree``; otherwise it is split into max(⌈(N + P)/6⌉, 2) equal segments of degree 6.
A segment whose polynomial leaves a state bound between the nodes by more than the tolerance
(a junction inside it, see :mod:`~workbench.ps.bound_check`) is split where the excursion is
largest, and where its error is also far above tolerance (``UNRESOLVED``) the larger piece is
halved as well.  Refinement stops when every segment is within tolerance and within its bounds, the
re-integration (:mod:`~workbench.ps.verify`) confirms the tolerance and, with ``objective_tol``,
the objective changed by less than that between the last two passes.  A pass that meets the
error tolerance but not the others is followed by a confirmation pass on a mesh refined to a
tenth of the tolerance (or one degree higher everywhere).  Otherwise the status is
``not_converged``, with a message naming the limit reached (passes, segments, nodes).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.polynomial import legendre

from workbench.ocp.model import Mesh, Problem
from workbench.ps.bound_check import control_junctions, segment_violations
from workbench.ps.error_estimate import segment_errors
from workbench.ps.lgl import lgl_rule
from workbench.ps.mesh_solve import SolveOptions, nlp_too_large, solve_on_mesh
from workbench.ps.solution import MeshIteration, PhaseSolution, Solution
from workbench.ps.verify import verify

SMOOTHNESS = 0.05
#: Below this degree the coefficient tail says nothing (four coefficients of a cubic always
#: carry a large tail), so such segments are never halved for smoothness, only p-refined.
SMOOTHNESS_MIN_DEGREE = 5
#: Degree of the pieces a smooth segment is split into when p-refinement would pass max_degree
#: (Liu, Hager & Rao use N_min = 3; on the long, oscillating straight phase of the web that
#: degree stalled refinement at 2e-4 while segments multiplied).
SPLIT_DEGREE = 6
#: A segment p-refined in the previous pass whose error fell by less than this factor is halved.
#: On web case 1 a torque kink at t = 2.9 s sat in one segment raised from degree 8 to 14 over
#: five passes with its error going 4.6e-5, 1.7e-5, 2.1e-5, 2.8e-7, 6.9e-6, 1.0e-5.
STALL_RATIO = 0.1
#: A segment split at a junction or a bound excursion whose error is over this many tolerances
#: also has its larger piece halved: on the spool case an excursion near one end of a segment
#: with error 0.57 (tolerance 1e-6) shaved a tenth off it per pass for four passes.
UNRESOLVED = 1e3
#: Variation (relative to the variable's size over the phase) below which a polynomial is flat.
VARIATION_FLOOR = 1e-6


def segment_tail(phase: PhaseSolution, k: int) -> float:
    """Largest share of the last two Legendre coefficients among the segment's polynomials.

    Polynomials that hardly vary compared with their variable's size over the phase (a control
    resting on a bound, up to solver noise) are left out.
    """
    nodes = phase.segment_nodes[k]
    tau = lgl_rule(phase.mesh.degrees[k]).nodes
    everything = np.vstack([phase.states, phase.controls])
    sizes = np.maximum(1.0, np.max(np.abs(everything), axis=1))
    worst = 0.0
    for row, size in zip(everything[:, nodes], sizes, strict=True):
        coefficients = np.abs(legendre.legfit(tau, row - row.mean(), len(tau) - 1))
        total = coefficients.sum()
        if total > VARIATION_FLOOR * size:
            worst = max(worst, coefficients[-2:].sum() / total)
    return worst


def split_at_junction(a: float, b: float, at: float, unresolved: bool) -> list[float]:
    """The right ends of the pieces of segment [a, b] split at ``at`` (kept a tenth of the
    segment from its ends); an ``unresolved`` segment also has its larger piece halved."""
    split = min(max(at, a + 0.1 * (b - a)), b - 0.1 * (b - a))
    if not unresolved:
        return [split, b]
    if split - a > b - split:
        return [0.5 * (a + split), split, b]
    return [split, 0.5 * (split + b), b]


def refine_mesh(
    phase: PhaseSolution,
    errors: np.ndarray,
    options: SolveOptions,
    tol: float | None = None,
    violations: tuple[np.ndarray, np.ndarray] | None = None,
    stalled: frozenset[int] = frozenset(),
    junctions: tuple[np.ndarray, np.ndarray] | None = None,
) -> Mesh:
    """The next mesh of one phase given its segment errors (tolerance ``options.mesh_tol``),
    its bound excursions (:func:`~workbench.ps.bound_check.phase_violations`), the segments
    whose p-refinement stalled (:func:`stalled_segments`) and its control junctions
    (:func:`~workbench.ps.bound_check.control_junctions`: a segment over tolerance with a
    control leaving its bound inside is split there)."""
    mesh = phase.mesh
    tol = options.mesh_tol if tol is None else tol
    fractions, degrees = [mesh.fractions[0]], []
    for k, degree in enumerate(mesh.degrees):
        a, b = mesh.fractions[k], mesh.fractions[k + 1]
        error = errors[k]
        junction = junctions is not None and error > tol and junctions[0][k] > 0
        if junction or (violations is not None and violations[0][k] > tol):
            at = junctions[1][k] if junction else violations[1][k]
            pieces = split_at_junction(a, b, at, error > UNRESOLVED * tol)
            fractions.extend(pieces)
            degrees.extend([degree] * len(pieces))
            continue
        if error <= tol:
            fractions.append(b)
            degrees.append(degree)
            continue
        if k in stalled or (
            degree >= SMOOTHNESS_MIN_DEGREE and segment_tail(phase, k) > SMOOTHNESS
        ):
            fractions.extend([0.5 * (a + b), b])
            degrees.extend([degree, degree])
            continue
        ratio = error / tol if math.isfinite(error) else 1e6
        increase = max(1, math.ceil(math.log(ratio) / math.log(max(degree, 2))))
        if degree + increase <= options.max_degree:
            fractions.append(b)
            degrees.append(degree + increase)
            continue
        pieces = max(math.ceil((degree + increase) / SPLIT_DEGREE), 2)
        fractions.extend(a + (b - a) * np.arange(1, pieces + 1) / pieces)
        degrees.extend([max(SPLIT_DEGREE, options.min_degree)] * pieces)
    fractions[-1] = 1.0
    return Mesh(tuple(float(f) for f in fractions), tuple(degrees))


def stalled_segments(
    mesh: Mesh, errors: np.ndarray, previous: tuple[Mesh, np.ndarray] | None
) -> frozenset[int]:
    """Segments of ``mesh`` that the previous pass (its mesh and errors) had at a lower degree
    over the same interval, and whose error fell by less than ``STALL_RATIO`` since."""
    if previous is None:
        return frozenset()
    old_mesh, old_errors = previous
    before = {
        interval: (degree, error)
        for interval, degree, error in zip(
            pairwise(old_mesh.fractions), old_mesh.degrees, old_errors, strict=True
        )
    }
    stalled = set()
    for k, (interval, degree) in enumerate(
        zip(pairwise(mesh.fractions), mesh.degrees, strict=True)
    ):
        old = before.get(interval)
        if old is not None and old[0] < degree and errors[k] > STALL_RATIO * old[1]:
            stalled.add(k)
    return frozenset(stalled)


def confirmation_mesh(phase: PhaseSolution, errors: np.ndarray, options: SolveOptions) -> Mesh:
    """A finer mesh to confirm that the objective has settled: refined to a tenth of the
    tolerance, or (when every segment is already there) one degree higher everywhere."""
    mesh = refine_mesh(phase, errors, options, tol=0.1 * options.mesh_tol)
    if mesh != phase.mesh:
        return mesh
    return Mesh(mesh.fractions, tuple(min(n + 1, options.max_degree) for n in mesh.degrees))


def objective_settled(history: list[MeshIteration], tol: float | None) -> bool:
    """Whether the objective changed by at most ``tol`` (relative) over the last two passes."""
    if tol is None:
        return True
    if len(history) < 2:
        return False
    last, previous = history[-1].objective, history[-2].objective
    return abs(last - previous) <= tol * max(abs(last), 1e-300)


def verified(problem: Problem, solution: Solution, options: SolveOptions) -> bool:
    """Whether re-integration (:func:`~workbench.ps.verify.verify`) confirms the mesh tolerance;
    the defect is kept on the solution."""
    solution.max_defect = verify(problem, solution)
    return solution.max_defect <= options.mesh_tol


@dataclass(frozen=True)
class PassErrors:
    """One pass's per-phase segment errors (:func:`~workbench.ps.error_estimate.segment_errors`),
    bound excursions (:func:`~workbench.ps.bound_check.segment_violations`) and control
    junctions (:func:`~workbench.ps.bound_check.control_junctions`)."""

    errors: dict[str, np.ndarray]
    violations: dict[str, tuple[np.ndarray, np.ndarray]]
    junctions: dict[str, tuple[np.ndarray, np.ndarray]]

    @classmethod
    def of(cls, problem: Problem, solution: Solution) -> PassErrors:
        return cls(
            segment_errors(problem, solution),
            segment_violations(problem, solution),
            control_junctions(solution),
        )

    @property
    def max_error(self) -> float:
        return max(float(np.max(e)) for e in self.errors.values())

    @property
    def max_violation(self) -> float:
        return max(float(np.max(v[0])) for v in self.violations.values())

    def within(self, tol: float) -> bool:
        """Whether every segment is within ``tol`` and within its bounds by ``tol``."""
        return self.max_error <= tol and self.max_violation <= tol


def next_meshes(
    names: list[str],
    solution: Solution,
    found: PassErrors,
    options: SolveOptions,
    previous: dict[str, tuple[Mesh, np.ndarray]],
) -> dict[str, Mesh]:
    """The next mesh of each phase: a confirmation mesh when the pass is within tolerance, else
    refined on its errors, bound excursions and the segments stalled since the ``previous``
    pass (each phase's mesh and errors then)."""
    if found.within(options.mesh_tol):
        return {
            name: confirmation_mesh(solution.phase(name), found.errors[name], options)
            for name in names
        }
    return {
        name: refine_mesh(
            solution.phase(name),
            found.errors[name],
            options,
            violations=found.violations[name],
            junctions=found.junctions[name],
            stalled=stalled_segments(
                solution.phase(name).mesh, found.errors[name], previous.get(name)
            ),
        )
        for name in names
    }


def mesh_limit_message(
    meshes: dict[str, Mesh], options: SolveOptions, max_error: float
) -> str | None:
    """Why ``meshes`` are too large for ``options.max_segments`` / ``max_nodes``, or None."""
    segments = sum(m.segments for m in meshes.values())
    nodes = sum(m.total_nodes for m in meshes.values())
    if segments <= options.max_segments and nodes <= options.max_nodes:
        return None
    return (
        f"mesh limit reached: the next mesh would need {segments} segments / {nodes} nodes "
        f"(limits {options.max_segments} / {options.max_nodes}); error {max_error:.2e}"
    )


def budget_message(options: SolveOptions, passes: int) -> str:
    """Why a solve stopped at its time budget (``max_seconds``, the CLI's --max-seconds)."""
    return (
        f"time budget of {options.max_seconds:g} s (max_seconds, --max-seconds) spent "
        f"after {passes} mesh passes; raise it or solve a smaller mesh"
    )


def _record(index: int, solution: Solution, max_error: float) -> MeshIteration:
    return MeshIteration(
        iteration=index,
        segments=sum(p.mesh.segments for p in solution.phases),
        nodes=sum(p.mesh.total_nodes for p in solution.phases),
        objective=solution.objective,
        max_error=max_error,
        status=solution.status,
        iterations=solution.iterations,
        solve_seconds=solution.solve_seconds,
    )


@dataclass
class _Totals:
    """NLP iterations and times summed over the passes."""

    iterations: int = 0
    setup_seconds: float = 0.0
    solve_seconds: float = 0.0

    def add(self, solution: Solution) -> None:
        self.iterations += solution.iterations
        self.setup_seconds += solution.setup_seconds
        self.solve_seconds += solution.solve_seconds


def _finish(
    problem: Problem,
    solution: Solution,
    outcome: tuple[str, str],
    history: list[MeshIteration],
    totals: _Totals,
) -> Solution:
    """The last pass's solution with the refinement's outcome (status, message), its history
    and the totals over all passes."""
    if solution.lam_g is not None and math.isnan(solution.max_defect):
        solution.max_defect = verify(problem, solution)
    solution.status, solution.message = outcome
    solution.mesh_history = history
    solution.iterations = totals.iterations
    solution.setup_seconds = totals.setup_seconds
    solution.solve_seconds = totals.solve_seconds
    return solution


def first_meshes(
    problem: Problem, options: SolveOptions, previous: Solution | None
) -> dict[str, Mesh]:
    """The first pass's meshes: the problem's own, or with ``options.mesh_from_previous`` the
    ``previous`` solution's final ones (for the phases it has)."""
    meshes = {phase.name: phase.mesh for phase in problem.phases}
    if options.mesh_from_previous and previous is not None:
        found = {phase.name: phase.mesh for phase in previous.phases}
        meshes = {name: found.get(name, mesh) for name, mesh in meshes.items()}
    return meshes


def mesh_progress(
    progress: Callable[[float, str], None], passes: int
) -> Callable[[MeshIteration], None]:
    """A ``refine`` progress report that tells ``progress`` (fraction, text) each mesh pass as
    a share of ``passes`` (the options' ``max_mesh_iterations``)."""

    def report(item: MeshIteration) -> None:
        fraction = min(item.iteration / max(passes, 1), 1.0)
        progress(fraction, f"mesh pass {item.iteration}: error {item.max_error:.1e}")

    return report


def refine(
    problem: Problem,
    options: SolveOptions,
    previous: Solution | None = None,
    progress: Callable[[MeshIteration], None] | None = None,
) -> Solution:
    """Solve and refine the mesh until the re-integration error is below ``options.mesh_tol``.

    ``progress`` is called with each pass's :class:`MeshIteration` (for progress displays).
    """
    meshes = first_meshes(problem, options, previous)
    history: list[MeshIteration] = []
    totals = _Totals()
    last_errors: dict[str, tuple[Mesh, np.ndarray]] = {}
    solution = previous
    outcome = ("not_converged", f"mesh not converged after {options.max_mesh_iterations} passes")
    deadline = time.monotonic() + options.max_seconds
    for index in range(options.max_mesh_iterations):
        left = deadline - time.monotonic()
        if left <= 0 and solution is not None and solution is not previous:
            outcome = ("not_converged", budget_message(options, index))
            break
        solution = solve_on_mesh(
            problem, options, meshes, previous=solution, check=False, max_seconds=max(left, 1e-3)
        )
        totals.add(solution)
        if not solution.success:
            history.append(_record(index, solution, math.nan))
            outcome = (solution.status, f"{solution.message} (mesh pass {index})")
            if time.monotonic() >= deadline:
                outcome = ("not_converged", budget_message(options, index + 1))
            break
        found = PassErrors.of(problem, solution)
        max_error = found.max_error
        history.append(_record(index, solution, max(max_error, found.max_violation)))
        if progress is not None:
            progress(history[-1])
        if (
            found.within(options.mesh_tol)
            and objective_settled(history, options.objective_tol)
            and verified(problem, solution, options)
        ):
            message = f"{solution.message}; mesh converged to {max_error:.2e} in {index + 1} passes"
            outcome = ("optimal", message)
            break
        meshes = next_meshes(list(meshes), solution, found, options, last_errors)
        last_errors = {
            name: (solution.phase(name).mesh, found.errors[name]) for name in found.errors
        }
        limit = mesh_limit_message(meshes, options, max_error)
        too_large = nlp_too_large(problem, meshes)
        if limit is None and too_large is not None:
            limit = f"mesh limit reached: the next mesh is too large ({too_large})"
        if limit is not None:
            outcome = ("not_converged", limit)
            break
    return _finish(problem, solution, outcome, history, totals)
