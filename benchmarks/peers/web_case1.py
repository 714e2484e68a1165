"""Web case 1 as every tool of the peer benchmark sees it (issue 4, "Peers").

All tools start from the same :class:`~workbench.ocp.model.Problem`, read from
``problems/cases/web-case1.toml`` (:func:`workbench.spinweb.case.load_case`): the peers read
its bounds, fixed end values and time bounds from it, evaluate its dynamics through
``phase.rhs(env, m)`` (the physics regime functions ``coiled_clockwise_rhs`` and
``straight_rhs``) with their own math namespace, and its Lagrange integrand M² through
``phase.lagrange.evaluate``.  The first guess is the same forward simulation under the modified
MK-law, with the switch time from the simulated event.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from workbench.ocp.model import Phase, Problem
from workbench.ps.mesh_solve import SolveOptions
from workbench.spinweb.case import load_case
from workbench.spinweb.ocp import COIL_OFF, STATES, STRAIGHT
from workbench.spinweb.ocp_case import WebOCPCase

#: The case file: its parameters, our first mesh and guess, and our solver settings.
CASE_FILE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "web-case1.toml"
#: Grading of the coil-off elements of the peers (the same 1.25 as ours): short elements first.
COIL_OFF_GRADING = 1.25
#: Reference torque [N m] the peers scale M and the cost by (they report J in N² m² s).
TORQUE_REFERENCE = 1e3
#: NLP tolerance of the peers' IPOPT (ours uses its default, 1e-10).
PEER_TOL = 1e-8


@dataclass
class RunResult:
    """One solve of one tool on one mesh: what the benchmark table prints."""

    tool: str
    mesh: str
    nodes: int
    status: str
    message: str
    objective: float
    switch_time: float
    seconds: float
    iterations: int = 0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def our_options(case: WebOCPCase) -> SolveOptions:
    """Our refinement settings: the case file's (mesh_tol and objective_tol 1e-6)."""
    return SolveOptions(**case.solver.options())


def case1() -> WebOCPCase:
    """Web case 1 as the workbench reads it (problem with the simulated first guess applied)."""
    return load_case(CASE_FILE)


def case1_problem() -> tuple[Problem, float]:
    """The web case-1 problem with the simulated first guess applied; returns the switch guess."""
    case = case1()
    return case.problem, case.guess_switch_time


def phases(problem: Problem) -> tuple[Phase, Phase]:
    """The coil-off and straight phases."""
    return problem.phase(COIL_OFF), problem.phase(STRAIGHT)


def final_time(problem: Problem) -> float:
    """The fixed final time t_f of the straight phase."""
    time = phases(problem)[1].final_time
    if not time.fixed:
        raise ValueError("the peer benchmark models case 1 with a fixed final time")
    return time.lower


def switch_bounds(problem: Problem) -> tuple[float, float]:
    """Bounds of the free switch time (the coil-off phase's final time)."""
    time = phases(problem)[0].final_time
    return time.lower, time.upper


def graded_fractions(elements: int, grading: float) -> np.ndarray:
    """Element boundaries on [0, 1] whose widths grow geometrically by ``grading``."""
    widths = grading ** np.arange(elements)
    fractions = np.concatenate([[0.0], np.cumsum(widths) / widths.sum()])
    fractions[-1] = 1.0
    return fractions


def guess_at(phase: Phase, times: np.ndarray) -> dict[str, np.ndarray]:
    """The first guess of states and torque at ``times`` (simulation, interpolated)."""
    values = phase.guess_function(np.asarray(times, float))
    return {name: np.asarray(values[name], float) for name in (*STATES, "torque")}


def finite(value: float) -> float | None:
    """A bound for a peer API: ``None`` for an infinite one."""
    return value if math.isfinite(value) else None


def relative_difference(value: float, reference: float) -> float:
    return abs(value - reference) / abs(reference)
