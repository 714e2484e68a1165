"""State bounds and path constraints between the nodes: where the interpolants leave them.

The NLP enforces a state bound (e.g. ω ≥ ω_min, Eq. 3.47) at the nodes only.  Where the bound
becomes active or inactive inside a segment (a junction), the segment's polynomial has to follow a
kink and overshoots between the nodes.  :func:`segment_violations` samples every segment densely
and returns, per segment, the largest excursion beyond any state bound (in the state's own
units, as a user reads the bound) and the phase fraction where it occurs, so
refinement can split the segment there and put a segment boundary near the junction.
"""

from __future__ import annotations

import numpy as np

from workbench.ocp.model import Problem
from workbench.ps.lgl import lgl_rule
from workbench.ps.numeric import PhaseFunctions
from workbench.ps.solution import PhaseSolution, Solution

#: Sample points per segment and node, evenly spaced in τ (ends included).
SAMPLES_PER_NODE = 12


def segment_samples(phase: PhaseSolution):
    """(segment k, its sample points τ in [-1, 1], their phase fractions) of every segment."""
    for k, degree in enumerate(phase.mesh.degrees):
        tau = np.linspace(-1.0, 1.0, SAMPLES_PER_NODE * (degree + 1))
        yield k, tau, phase.segment_fractions(k, tau)


def _largest(
    excursions: list[np.ndarray], fractions: list[np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Per segment (its samples' excursions and phase fractions), the largest excursion (0 when
    it stays within its bounds) and the fraction where it occurs."""
    worst, where = np.zeros(len(excursions)), np.zeros(len(excursions))
    for k, (column, fraction) in enumerate(zip(excursions, fractions, strict=True)):
        i = int(np.argmax(column))
        worst[k], where[k] = max(float(column[i]), 0.0), fraction[i]
    return worst, where


def _bounds(problem: Problem, phase_name: str) -> tuple[np.ndarray, np.ndarray]:
    phase = problem.phase(phase_name)
    lower = np.array([variable.bound.lower for variable in phase.states.values()])
    upper = np.array([variable.bound.upper for variable in phase.states.values()])
    return lower, upper


def phase_violations(
    phase: PhaseSolution, lower: np.ndarray, upper: np.ndarray, controls: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(largest excursion, phase fraction where it occurs) for each segment, of the states'
    polynomials (or, with ``controls``, the controls')."""
    node_values = phase.controls if controls else phase.states
    columns, fractions = [], []
    for k, tau, fraction in segment_samples(phase):
        rule = lgl_rule(phase.mesh.degrees[k])
        values = node_values[:, phase.segment_nodes[k]] @ rule.interpolation_matrix(tau).T
        excursion = np.maximum(lower[:, None] - values, values - upper[:, None])
        columns.append(np.max(excursion, axis=0))
        fractions.append(fraction)
    return _largest(columns, fractions)


#: A control overshooting its bound by less than this share of its range is leaving the bound
#: with a kink (web case 1's torque at t = 2.85 s: -1.2 N m of 50 kN m); a larger overshoot is
#: the Gibbs ringing of a jump (bang-bang thrust), which splitting at the peak does not resolve
#: (the moon lander's final mass moved from 6.9e-7 to 1.5e-6 off its semi-analytic value).
KINK_OVERSHOOT = 1e-3


def control_junctions(solution: Solution) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per phase and segment, how far the controls' polynomials leave their bounds between the
    nodes, and where, for kinked junctions (overshoot below ``KINK_OVERSHOOT`` of the control's
    range): the interpolant is clipped there, and refinement splits the segment at that point."""
    found = {}
    for phase in solution.phases:
        none = (np.zeros(phase.mesh.segments), np.zeros(phase.mesh.segments))
        bounds = phase.control_bounds
        if bounds is None or not len(bounds):
            found[phase.name] = none
            continue
        worst, where = phase_violations(phase, bounds[:, 0], bounds[:, 1], controls=True)
        spans = np.where(np.isfinite(bounds[:, 1] - bounds[:, 0]), bounds[:, 1] - bounds[:, 0], 0)
        span = max(float(np.max(spans)), float(np.max(np.abs(phase.controls))), 1e-300)
        found[phase.name] = (np.where(worst < KINK_OVERSHOOT * span, worst, 0.0), where)
    return found


def path_violations(
    problem: Problem, phase: PhaseSolution, params: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(largest excursion, phase fraction where it occurs) of the phase's path constraints
    (Eq. 3.60, imposed at the nodes only) on the dense interpolant, per segment; each excursion
    relative to max(1, |the bound it passes|), so a 400 W power limit is held to tol × 400 W."""
    segments = phase.mesh.segments
    constraints = problem.phase(phase.name).path
    if not constraints:
        return np.zeros(segments), np.zeros(segments)
    lower = np.array([c.bound.lower for c in constraints])[:, None]
    upper = np.array([c.bound.upper for c in constraints])[:, None]
    fractions = [fraction for _, _, fraction in segment_samples(phase)]
    fraction = np.concatenate(fractions)
    t = phase.t0 + (phase.tf - phase.t0) * fraction
    dense = phase.interpolate(np.clip(t, phase.t0, phase.tf))
    x = np.array([dense[name] for name in phase.state_names]).reshape(-1, len(t))
    u = np.array([dense[name] for name in phase.control_names]).reshape(-1, len(t))
    functions = PhaseFunctions(problem, problem.phase(phase.name))
    values = functions.along(functions.path, x, u, params, t)
    with np.errstate(invalid="ignore"):
        below = np.where(np.isfinite(lower), (lower - values) / np.maximum(1, abs(lower)), 0)
        above = np.where(np.isfinite(upper), (values - upper) / np.maximum(1, abs(upper)), 0)
    # a point where a constraint cannot be evaluated (NaN) judges nothing
    column = np.nan_to_num(np.max(np.maximum(below, above), axis=0), nan=0.0)
    cuts = np.cumsum([len(samples) for samples in fractions])[:-1]
    return _largest(np.split(column, cuts), fractions)


def _worse(
    first: tuple[np.ndarray, np.ndarray], second: tuple[np.ndarray, np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Per segment, the larger excursion of the two and where it occurs."""
    take = second[0] > first[0]
    return np.where(take, second[0], first[0]), np.where(take, second[1], first[1])


def segment_violations(
    problem: Problem, solution: Solution
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per phase, the worse of :func:`phase_violations` (state bounds) and
    :func:`path_violations` (path constraints) in each segment."""
    params = np.array(list(solution.parameters.values()), dtype=float)
    return {
        phase.name: _worse(
            phase_violations(phase, *_bounds(problem, phase.name)),
            path_violations(problem, phase, params),
        )
        for phase in solution.phases
    }
