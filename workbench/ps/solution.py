"""Decoded solutions: trajectories on the nodes, dense interpolation, costates, Hamiltonian."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.ocp.model import Mesh
from workbench.ps.lgl import lgl_rule
from workbench.results import SolveStatus, StatusResult, summary_of

#: Relative slack for times at the ends of a phase (t0 + (tf - t0) * 1 may round past tf).
ROUNDING = 1e-12


@dataclass
class PhaseSolution:
    """One phase of a solution: node values per segment and the interpolating polynomials."""

    name: str
    state_names: list[str]
    control_names: list[str]
    mesh: Mesh
    t0: float
    tf: float
    #: States at the distinct state nodes, shape (n_states, n_nodes).
    states: np.ndarray
    #: Controls at the same nodes, shape (n_controls, n_nodes).
    controls: np.ndarray
    segment_nodes: list[np.ndarray]
    #: Costate estimates at the nodes (n_states, n_nodes) and the Hamiltonian there.
    costates: np.ndarray | None = None
    hamiltonian: np.ndarray | None = None
    #: ∂H/∂u at the nodes (n_controls, n_nodes): the switching function of each control.
    switching: np.ndarray | None = None
    #: |L| + Σ_i |λ_i f_i| at the nodes: the size of the terms H sums.
    hamiltonian_terms: np.ndarray | None = None
    #: Lower and upper bound of each control, shape (n_controls, 2); the interpolants are
    #: clipped to them (a polynomial through node values on a bound dips past it between nodes).
    control_bounds: np.ndarray | None = None

    @property
    def node_time(self) -> np.ndarray:
        fractions = [0.0]
        for k, degree in enumerate(self.mesh.degrees):
            fractions.extend(self.segment_fractions(k, lgl_rule(degree).nodes)[1:])
        return self.t0 + (self.tf - self.t0) * np.asarray(fractions)

    def segment_fractions(self, k: int, tau: np.ndarray) -> np.ndarray:
        """Phase fractions (0 at t0, 1 at tf) of the points ``tau`` in [-1, 1] of segment k."""
        a, b = self.mesh.fractions[k], self.mesh.fractions[k + 1]
        return a + (b - a) * (tau + 1.0) / 2.0

    def segment_of(self, t: np.ndarray) -> np.ndarray:
        """Index of the segment holding each time (right-continuous at segment boundaries)."""
        s = (np.asarray(t, float) - self.t0) / (self.tf - self.t0)
        k = np.searchsorted(np.asarray(self.mesh.fractions), s, side="right") - 1
        return np.clip(k, 0, self.mesh.segments - 1)

    def interpolate(self, t: np.ndarray | float) -> dict[str, np.ndarray]:
        """States, controls and, when estimated, costates (``costate_<state>``) at times ``t``,
        each from its segment's Lagrange polynomial through the LGL node values (barycentric
        form, :func:`~workbench.ps.lgl.barycentric_matrix`), controls clipped to their bounds.
        Times outside [t0, tf] by more than rounding raise InputError."""
        t = np.atleast_1d(np.asarray(t, float))
        slack = ROUNDING * max(abs(self.t0), abs(self.tf), self.tf - self.t0)
        outside = ~((t >= self.t0 - slack) & (t <= self.tf + slack))
        if np.any(outside):
            raise InputError(
                f"phase {self.name}",
                f"time {t[outside][0]!r} is outside [{self.t0!r}, {self.tf!r}]",
                "interpolate within the phase",
            )
        names = self.state_names + self.control_names
        blocks = [self.states, self.controls]
        if self.costates is not None:
            names = names + [f"costate_{name}" for name in self.state_names]
            blocks.append(self.costates)
        values = np.vstack(blocks)
        out = np.empty((len(values), len(t)))
        k_of_t = self.segment_of(t)
        for k in np.unique(k_of_t):
            rows = k_of_t == k
            a, b = self.mesh.fractions[k], self.mesh.fractions[k + 1]
            s = (t[rows] - self.t0) / (self.tf - self.t0)
            tau = np.clip(2.0 * (s - a) / (b - a) - 1.0, -1.0, 1.0)
            matrix = lgl_rule(self.mesh.degrees[k]).interpolation_matrix(tau)
            out[:, rows] = values[:, self.segment_nodes[k]] @ matrix.T
        if self.control_bounds is not None:
            controls = slice(len(self.state_names), len(self.state_names) + len(self.control_names))
            lower, upper = self.control_bounds[:, :1], self.control_bounds[:, 1:]
            out[controls] = np.clip(out[controls], lower, upper)
        return {name: out[i] for i, name in enumerate(names)}

    def dataframe(self) -> pd.DataFrame:
        """One row per node: time, states, controls, costates, the Hamiltonian and the size of
        its terms (``hamiltonian_terms``), the switching functions."""
        frame = {"t": self.node_time}
        for i, name in enumerate(self.state_names):
            frame[name] = self.states[i]
        for i, name in enumerate(self.control_names):
            frame[name] = self.controls[i]
        if self.costates is not None:
            for i, name in enumerate(self.state_names):
                frame[f"costate_{name}"] = self.costates[i]
            frame["hamiltonian"] = self.hamiltonian
            frame["hamiltonian_terms"] = self.hamiltonian_terms
        if self.switching is not None:
            for i, name in enumerate(self.control_names):
                frame[f"switching_{name}"] = self.switching[i]
        return pd.DataFrame(frame)


def hamiltonian_spread(hamiltonian: np.ndarray, terms: np.ndarray) -> float:
    """Spread of H over one phase's nodes relative to the largest of the terms it sums there
    (finite nodes only; 0 when none is finite)."""
    h, terms = np.asarray(hamiltonian, float), np.asarray(terms, float)
    finite = np.isfinite(h) & np.isfinite(terms)
    if not np.any(finite):
        return 0.0
    return float(np.ptp(h[finite]) / max(float(np.max(terms[finite])), 1e-300))


def mesh_summary(phase: PhaseSolution) -> dict:
    """A phase's mesh and control bounds for the summary: segment boundaries as times (from t0
    to tf exactly), the LGL degree of each segment, [lower, upper] of each control."""
    inner = [phase.t0 + (phase.tf - phase.t0) * f for f in phase.mesh.fractions[1:-1]]
    bounds = phase.control_bounds if phase.control_bounds is not None else []
    return {
        "boundaries": [phase.t0, *inner, phase.tf],
        "degrees": list(phase.mesh.degrees),
        "control_bounds": {
            name: [float(lower), float(upper)]
            for name, (lower, upper) in zip(phase.control_names, bounds, strict=False)
        },
    }


@dataclass
class MeshIteration:
    """One pass of mesh refinement: mesh size, objective, largest segment error."""

    iteration: int
    segments: int
    nodes: int
    objective: float
    max_error: float
    status: str
    iterations: int
    solve_seconds: float


@dataclass
class Solution(StatusResult):
    """The result of solving a problem: status, objective, trajectories, evidence."""

    problem: str
    status: SolveStatus
    message: str
    objective: float
    iterations: int
    setup_seconds: float
    solve_seconds: float
    backend: str
    phases: list[PhaseSolution]
    parameters: dict[str, float] = field(default_factory=dict)
    max_defect: float = float("nan")
    mesh_history: list[MeshIteration] = field(default_factory=list)
    #: Raw primal and dual values in the transcription's ordering (for warm starts).
    values: np.ndarray | None = None
    lam_g: np.ndarray | None = None
    #: Why an unsolved case failed, one finding per line (e.g. an infeasibility diagnosis).
    diagnosis: list[str] = field(default_factory=list)

    success_status: ClassVar[str] = "optimal"

    def phase(self, name: str) -> PhaseSolution:
        """The phase called ``name``; KeyError naming the known phases otherwise."""
        for phase in self.phases:
            if phase.name == name:
                return phase
        known = ", ".join(phase.name for phase in self.phases) or "none"
        raise KeyError(f"no phase {name!r} in the solution of {self.problem}; known: {known}")

    def hamiltonian_variation(self) -> float:
        """Largest spread of H = L + λᵀf along a phase, relative to the largest of the terms it
        sums there (0 for an exactly constant Hamiltonian).  Relative to the terms rather than
        to H itself, because H may be a small difference of large terms or cross zero."""
        spreads = [
            hamiltonian_spread(phase.hamiltonian, phase.hamiltonian_terms)
            for phase in self.phases
            if phase.hamiltonian is not None and phase.hamiltonian_terms is not None
        ]
        return max([0.0, *spreads])

    def to_dataframe(self) -> pd.DataFrame:
        """Every phase's node table (:meth:`PhaseSolution.dataframe`), a ``phase`` column first."""
        frames = [phase.dataframe().assign(phase=phase.name) for phase in self.phases]
        if not frames:
            return pd.DataFrame({"phase": []})
        frame = pd.concat(frames, ignore_index=True)
        return frame[["phase", *[c for c in frame.columns if c != "phase"]]]

    def convergence_table(self) -> pd.DataFrame:
        return pd.DataFrame([vars(item) for item in self.mesh_history])

    def summary(self) -> dict:
        """The JSON-ready summary printed by ``workbench solve --json``."""
        names = ("objective", "iterations", "solve_seconds", "setup_seconds", "max_defect")
        return {
            "problem": self.problem,
            **summary_of(self, *names, "backend", "parameters"),
            "phases": [
                {
                    "name": p.name,
                    "t0": p.t0,
                    "tf": p.tf,
                    "segments": p.mesh.segments,
                    "nodes": p.mesh.total_nodes,
                    **mesh_summary(p),
                }
                for p in self.phases
            ],
            "convergence": [
                {"nodes": item.nodes, "segments": item.segments, "objective": item.objective}
                for item in self.mesh_history
            ],
            "hamiltonian_variation": self.hamiltonian_variation(),
            "mesh_history": [vars(item) for item in self.mesh_history],
            "diagnosis": self.diagnosis,
        }
