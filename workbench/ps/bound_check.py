"""State bounds between the nodes: where the interpolating polynomials leave a bound.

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
from workbench.ps.solution import PhaseSolution, Solution

#: Sample points per segment, evenly spaced in τ (ends included).
SAMPLES_PER_NODE = 12


def _bounds(problem: Problem, phase_name: str) -> tuple[np.ndarray, np.ndarray]:
    phase = problem.phase(phase_name)
    lower = np.array([variable.bound.lower for variable in phase.states.values()])
    upper = np.array([variable.bound.upper for variable in phase.states.values()])
    return lower, upper


def phase_violations(
    phase: PhaseSolution, lower: np.ndarray, upper: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(largest excursion, phase fraction where it occurs) for each segment."""
    worst = np.zeros(phase.mesh.segments)
    where = np.zeros(phase.mesh.segments)
    for k, degree in enumerate(phase.mesh.degrees):
        tau = np.linspace(-1.0, 1.0, SAMPLES_PER_NODE * (degree + 1))
        values = (
            phase.states[:, phase.segment_nodes[k]] @ lgl_rule(degree).interpolation_matrix(tau).T
        )
        excursion = np.maximum(lower[:, None] - values, values - upper[:, None])
        column = np.max(excursion, axis=0)
        i = int(np.argmax(column))
        worst[k] = max(float(column[i]), 0.0)
        a, b = phase.mesh.fractions[k], phase.mesh.fractions[k + 1]
        where[k] = a + (b - a) * (tau[i] + 1.0) / 2.0
    return worst, where


def segment_violations(
    problem: Problem, solution: Solution
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """:func:`phase_violations` of every phase of ``solution``."""
    return {
        phase.name: phase_violations(phase, *_bounds(problem, phase.name))
        for phase in solution.phases
    }
