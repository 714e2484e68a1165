"""LGL pseudospectral transcription of a :class:`~workbench.ocp.model.Problem` (section 3.3.2).

Each phase is split into segments; segment k carries the states and controls at its N_k + 1 LGL
nodes, mapped to its share of the phase (Eq. 3.48); neighbouring segments share their end node.
The dynamics are collocated in integral form: with p_f the degree-N interpolant of f over the
segment's nodes,

    X_i − X_0 − ψ_k Σ_j S_ij f_j = 0,   i = 1 … N_k,   S_ij = ∫_{−1}^{τ_i} ℓ_j(s) ds,

i.e. the state at each node is the start value plus the LGL-interpolated integral of the dynamics
(Lobatto IIIA collocation; Eq. 3.58 integrated node by node with the LGL integration matrix).
Every segment adds N_k unknown nodes and N_k equations per state and uses f at all its nodes, so
segment boundaries are neither over-determined (the differential form Eq. 3.58 at every node of
every segment gives two derivative equations for one shared state, which only the controls can
absorb) nor weakened (a summed equation there leaves the one-sided derivatives free, and the
optimiser puts kinks at the boundaries).  Rows are divided by their state's scale.  The Lagrange
term uses the Gauss–Lobatto quadrature (Eq. 3.59).  Decision variables are scaled affinely,
value = shift + scale · z.  These rows and terms are the blocks of one walk
(:mod:`workbench.ps.nlp_walk`); here they are a CasADi MX graph
(:mod:`workbench.ps.casadi_algebra`), and IPOPT gets exact sparse Jacobians and Hessians from
CasADi's matrix-level differentiation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
import scipy.sparse as sp

from solvers.base import NLP
from workbench.ocp.model import Bound, Mesh, Phase, PhaseTime, Problem, Variable
from workbench.ps.casadi_algebra import CasadiAlgebra
from workbench.ps.lgl import lgl_rule
from workbench.ps.nlp_walk import NLPWalk


def variable_scaling(variable: Variable | PhaseTime) -> tuple[float, float]:
    """``(shift, scale)`` with value = shift + scale·z (user scale wins; bounds; magnitude)."""
    if isinstance(variable, PhaseTime):
        lower, upper, user = variable.lower, variable.upper, None
        magnitude = max(abs(lower), abs(upper)) or 1.0
    else:
        lower, upper, user = variable.bound.lower, variable.bound.upper, variable.scale
        magnitude = variable.magnitude()
    if user is not None:
        return 0.0, float(user)
    if math.isfinite(lower) and math.isfinite(upper) and upper > lower:
        return 0.5 * (lower + upper), upper - lower
    return 0.0, magnitude


@dataclass(frozen=True)
class MeshGeometry:
    """Nodes of a phase mesh as fractions of the phase, and its collocation operators."""

    node_fraction: np.ndarray
    segment_nodes: list[np.ndarray]
    #: Quadrature weight of each node as a fraction of the phase duration (sums to 1).
    node_weight: np.ndarray
    #: Row r of X_i − X_0 (node i of its segment minus the segment's first node), rows × nodes.
    difference: sp.csr_matrix
    #: Row r of ψ_k S_i· / duration embedded in the phase's node columns, rows × nodes.
    integral: sp.csr_matrix

    @classmethod
    def of(cls, mesh: Mesh) -> MeshGeometry:
        n = mesh.total_nodes
        node_fraction, node_weight = np.zeros(n), np.zeros(n)
        diff_entries, int_entries, segment_nodes = [], [], []
        node = row = 0
        for k, degree in enumerate(mesh.degrees):
            rule = lgl_rule(degree)
            a, b = mesh.fractions[k], mesh.fractions[k + 1]
            nodes = np.arange(node, node + degree + 1)
            fractions = a + (b - a) * (rule.nodes + 1.0) / 2.0
            fractions[0], fractions[-1] = a, b
            node_fraction[nodes] = fractions
            node_weight[nodes] += 0.5 * (b - a) * rule.weights
            rows = row + np.arange(degree)
            diff_entries.append((np.ones(degree), rows, nodes[1:]))
            diff_entries.append((-np.ones(degree), rows, np.full(degree, nodes[0])))
            r, c = np.meshgrid(rows, nodes, indexing="ij")
            int_entries.append((0.5 * (b - a) * rule.integration[1:].ravel(), r.ravel(), c.ravel()))
            segment_nodes.append(nodes)
            node += degree
            row += degree

        def assemble(entries):
            data, rows, cols = (np.concatenate(part) for part in zip(*entries, strict=True))
            return sp.csr_matrix((data, (rows, cols)), shape=(row, n))

        return cls(
            node_fraction,
            segment_nodes,
            node_weight,
            assemble(diff_entries),
            assemble(int_entries),
        )


@dataclass
class PhaseLayout:
    """Where one phase's unknowns sit in the decision vector, and its mesh geometry."""

    phase: Phase
    mesh: Mesh
    #: z-index of each state / control at each node, shapes (n_states | n_controls, n_nodes).
    x_index: np.ndarray
    u_index: np.ndarray
    t0_index: int | None
    tf_index: int | None
    geometry: MeshGeometry
    #: Rows of the defects in g (node-major: all states of node 0, then node 1, ...).
    defect_rows: slice | None = None


class Transcription:
    """The NLP of a validated problem on given meshes, with the maps to decode its solution."""

    def __init__(self, problem: Problem, meshes: Mapping[str, Mesh] | None = None):
        self.problem = problem
        meshes = dict(meshes or {})
        self.shift: list[float] = []
        self.scale: list[float] = []
        self.lbz: list[float] = []
        self.ubz: list[float] = []
        self.layouts = [
            self._layout(phase, meshes.get(phase.name, phase.mesh)) for phase in problem.phases
        ]
        self.parameter_index = {
            name: self._add(var, var.bound) for name, var in problem.parameters.items()
        }
        self.nz = len(self.shift)
        self.g_blocks: list[tuple[str, slice]] = []
        self.walk = NLPWalk(
            problem,
            self.layouts,
            self.parameter_index,
            np.asarray(self.shift),
            np.asarray(self.scale),
        )
        self._build()

    # -- decision vector ---------------------------------------------------------------------
    def _add(self, variable: Variable | PhaseTime, bound: Bound) -> int:
        shift, scale = variable_scaling(variable)
        self.shift.append(shift)
        self.scale.append(scale)
        self.lbz.append((bound.lower - shift) / scale)
        self.ubz.append((bound.upper - shift) / scale)
        return len(self.shift) - 1

    def _add_time(self, spec: PhaseTime) -> int | None:
        return None if spec.fixed else self._add(spec, Bound(spec.lower, spec.upper))

    def _layout(self, phase: Phase, mesh: Mesh) -> PhaseLayout:
        """Node-major unknowns (all states, then all controls, at node 0, then node 1, ...);
        the first and last node's state bounds meet the initial and final conditions."""
        t0_index = self._add_time(phase.initial_time)
        tf_index = self._add_time(phase.final_time)
        n_nodes = mesh.total_nodes
        variables = [*phase.states.values(), *phase.controls.values()]
        width = len(variables)
        scaling = np.array([variable_scaling(var) for var in variables]).reshape(width, 2)
        lower = np.array([[var.bound.lower] * n_nodes for var in variables]).reshape(width, -1)
        upper = np.array([[var.bound.upper] * n_nodes for var in variables]).reshape(width, -1)
        for i, var in enumerate(phase.states.values()):
            for j, end in ((0, var.initial), (n_nodes - 1, var.final)):
                bound = Bound(lower[i, j], upper[i, j]).intersect(end)
                lower[i, j], upper[i, j] = bound.lower, bound.upper
        shift, scale = scaling[:, :1], scaling[:, 1:]
        start = len(self.shift)
        self.shift.extend(np.broadcast_to(shift, (width, n_nodes)).T.ravel().tolist())
        self.scale.extend(np.broadcast_to(scale, (width, n_nodes)).T.ravel().tolist())
        self.lbz.extend(((lower - shift) / scale).T.ravel().tolist())
        self.ubz.extend(((upper - shift) / scale).T.ravel().tolist())
        index = start + np.arange(width * n_nodes).reshape(n_nodes, width).T
        x_index, u_index = index[: len(phase.states)], index[len(phase.states) :]
        geometry = MeshGeometry.of(mesh)
        return PhaseLayout(phase, mesh, x_index, u_index, t0_index, tf_index, geometry)

    # -- expressions -----------------------------------------------------------------------
    def _build(self) -> None:
        """f and g in CasADi from the walk's blocks; each block's rows of g in ``g_blocks``."""
        self.z_symbol = ca.MX.sym("z", self.nz)
        layouts = {layout.phase.name: layout for layout in self.layouts}
        objective: Any = 0.0
        parts: list[ca.MX] = []
        lbg: list[float] = []
        ubg: list[float] = []
        for block in self.walk(CasadiAlgebra(self.z_symbol)):
            if block.kind == "cost":
                objective = objective + block.expr
                continue
            size = block.expr.numel()
            rows = slice(len(lbg), len(lbg) + size)
            parts.append(block.expr)
            lbg.extend([block.lower] * size)
            ubg.extend([block.upper] * size)
            self.g_blocks.append((block.label, rows))
            if block.kind == "defects":
                layouts[block.phase].defect_rows = rows
        self.f = objective if isinstance(objective, ca.MX) else ca.MX(objective)
        self.g = ca.vertcat(*parts) if parts else ca.MX(0, 1)
        self.lbg = np.asarray(lbg, dtype=float)
        self.ubg = np.asarray(ubg, dtype=float)

    # -- values ----------------------------------------------------------------------------
    def to_scaled(self, values: np.ndarray) -> np.ndarray:
        return (values - np.asarray(self.shift)) / np.asarray(self.scale)

    def to_values(self, z: np.ndarray) -> np.ndarray:
        return np.asarray(self.shift) + np.asarray(self.scale) * z

    def nlp(self, values0: np.ndarray) -> NLP:
        """The NLP with a start point given in unscaled values."""
        lbz, ubz = np.asarray(self.lbz), np.asarray(self.ubz)
        z0 = np.clip(self.to_scaled(values0), lbz, ubz)
        return NLP(self.z_symbol, self.f, self.g, lbz, ubz, self.lbg, self.ubg, z0, walk=self.walk)
