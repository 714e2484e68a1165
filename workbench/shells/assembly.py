"""Vectorised sparse assembly and direct solve of flat-facet shell models.

A batch of meshes that share one topology (the perturbed meshes of one density) is assembled as
one block-diagonal system: element arrays are stacked over all members, the stiffness is
``K = sum_e A_e (B_m^T D_m B_m + B_b^T D_b B_b)`` built in one COO pass, constrained DOFs are
dropped before the CSR conversion and the system is factorised once with SuperLU.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit
from scipy.sparse.csgraph import reverse_cuthill_mckee

from workbench.results import ShellStatus, StatusResult, summary_of
from workbench.shells import bending
from workbench.shells.elements import shell_element
from workbench.shells.geometry import (
    CLAMPED,
    SYMMETRY,
    ElementGeometry,
    element_geometry,
    hinge_operator,
)
from workbench.shells.membrane import membrane_strain_operator, plane_stress_matrix
from workbench.shells.mesh import EDGE_VERTICES
from workbench.shells.problem import ShellProblem

#: Smallest to largest pivot of the factor below which the stiffness counts as singular (well-posed
#: benchmarks stay above 1e-6, unsupported ones fall to round-off, about 1e-16).
SINGULAR_PIVOT_RATIO = 1e-11


@dataclass(frozen=True)
class StackedMesh:
    """``members`` copies of one topology with their own node coordinates, indices offset."""

    nodes: np.ndarray
    triangles: np.ndarray
    neighbour: np.ndarray
    opposite: np.ndarray
    edge_id: np.ndarray
    edge_codes: np.ndarray
    members: int
    n_nodes: int
    n_elements: int
    n_edges: int


def stack(problem: ShellProblem, nodes_batch: np.ndarray) -> StackedMesh:
    """Stack ``nodes_batch`` ``(M, n, 3)`` over the problem mesh's topology."""
    topo = problem.mesh.topology
    members, n_nodes = nodes_batch.shape[0], problem.mesh.n_nodes
    n_elements, n_edges = problem.mesh.n_elements, len(topo.edges)
    node_shift = (np.arange(members) * n_nodes)[:, None, None]
    elem_shift = (np.arange(members) * n_elements)[:, None, None]
    edge_shift = (np.arange(members) * n_edges)[:, None, None]
    neighbour = np.where(topo.neighbour < 0, -1, topo.neighbour + elem_shift)
    return StackedMesh(
        nodes=nodes_batch.reshape(-1, 3),
        triangles=(topo.triangles + node_shift).reshape(-1, 3),
        neighbour=neighbour.reshape(-1, 3),
        opposite=(topo.opposite + node_shift).reshape(-1, 3),
        edge_id=(topo.edge_id + edge_shift).reshape(-1, 3),
        edge_codes=np.tile(problem.edge_codes(), (members, 1)),
        members=members,
        n_nodes=n_nodes,
        n_elements=n_elements,
        n_edges=n_edges,
    )


def morley_operator(geometry: ElementGeometry, stacked: StackedMesh) -> np.ndarray:
    """Morley curvature ``kappa = B [u_v0, u_v1, u_v2, beta_0, beta_1, beta_2]``, ``(E, 3, 12)``.

    ``beta_i`` is the rotation of edge ``i`` about its global tangent (from its lower to its
    higher node number); the element's mid-edge slope along its outward normal ``m_i`` is
    ``-beta_i (t_e . t_i)`` with ``t_i = n x m_i``, and ``psi_i`` is that slope minus the slope
    of the flat element, ``n . (u_c - u_foot) / h_c`` (half a mirrored hinge angle).
    """
    n_elem = len(stacked.triangles)
    half_hinge = hinge_operator(geometry, np.full((n_elem, 3), CLAMPED))[:, :, :3] / 2.0
    m3d = np.einsum("eik,ekj->eij", geometry.edge_normal, geometry.frame[:, :2])
    tangent = np.cross(geometry.frame[:, None, 2], m3d)
    ends = stacked.triangles[:, EDGE_VERTICES]
    low, high = np.minimum(ends[..., 0], ends[..., 1]), np.maximum(ends[..., 0], ends[..., 1])
    edge_direction = stacked.nodes[high] - stacked.nodes[low]
    orientation = -np.sign(np.einsum("eij,eij->ei", edge_direction, tangent))
    relative_slope = np.concatenate(
        [half_hinge.reshape(n_elem, 3, 9), np.einsum("ei,ij->eij", orientation, np.eye(3))], 2
    )
    return np.einsum("eij,ejk->eik", bending.morley_curvature_matrix(geometry), relative_slope)


def load_vector(problem: ShellProblem, stacked: StackedMesh, area: np.ndarray) -> np.ndarray:
    """Nodal forces ``(M n, 3)``: area load A/3 per vertex, edge loads L/2 per end node, points."""
    force = np.zeros((len(stacked.nodes), 3))
    if any(problem.area_load):
        np.add.at(
            force,
            stacked.triangles.ravel(),
            np.repeat(area / 3, 3)[:, None] * np.asarray(problem.area_load),
        )
    sides = problem.mesh.edge_sides()
    boundary = problem.mesh.topology.boundary
    for bit, load in problem.edge_load.items():
        on_side = np.tile(boundary & ((sides & bit) > 0), (stacked.members, 1))
        ends = stacked.triangles[:, EDGE_VERTICES][on_side]  # (k, 2)
        length = np.linalg.norm(stacked.nodes[ends[:, 0]] - stacked.nodes[ends[:, 1]], axis=1)
        share = np.repeat(length / 2, 2)[:, None] * np.asarray(load)
        np.add.at(force, ends.ravel(), share)
    for point, vector in problem.point_loads:
        node = problem.mesh.node_at(point) + stacked.n_nodes * np.arange(stacked.members)
        force[node] += np.asarray(vector)
    return force


@dataclass(frozen=True)
class ShellSolution(StatusResult):
    """Result of one element on a batch of meshes (``.status`` "ok", "singular" or "failed").

    ``displacement`` is ``(M, n, 3)``; ``membrane_strain`` and ``curvature`` ``(M, E, 3)`` in each
    element's local frame (engineering shear and twist); ``normalised`` is the probe displacement
    divided by the problem's reference, ``(M,)``.
    """

    status: ShellStatus
    message: str
    element: str
    problem: str
    displacement: np.ndarray
    membrane_strain: np.ndarray
    curvature: np.ndarray
    normalised: np.ndarray
    material: object = None
    assembly_seconds: float = 0.0
    solve_seconds: float = 0.0

    def summary(self) -> dict:
        finite = self.normalised[np.isfinite(self.normalised)]
        return {
            **summary_of(self, "element", "problem"),
            "meshes": len(self.normalised),
            "normalised_mean": float(finite.mean()) if finite.size else float("nan"),
            "assembly_seconds": self.assembly_seconds,
            "solve_seconds": self.solve_seconds,
        }

    @property
    def membrane_force(self) -> np.ndarray:
        """Membrane stress resultants ``N = E t / (1 - nu^2) C eps`` [N/m], ``(M, E, 3)``."""
        m = self.material
        factor = m.young_modulus * m.thickness / (1 - m.poisson_ratio**2)
        return factor * self.membrane_strain @ plane_stress_matrix(m.poisson_ratio).T

    @property
    def bending_moment(self) -> np.ndarray:
        """Bending moments ``m = D C kappa`` [N m/m], ``(M, E, 3)``."""
        plane = plane_stress_matrix(self.material.poisson_ratio)
        return self.material.bending_stiffness * self.curvature @ plane.T

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame(
            {
                "problem": self.problem,
                "element": self.element,
                "mesh": np.arange(len(self.normalised)),
                "normalised": self.normalised,
                "status": self.status,
            }
        )


def constitutive_matrix(problem: ShellProblem) -> np.ndarray:
    """Block-diagonal ``diag(D_m, D_b)``: membrane ``E t / (1 - nu^2)`` and bending ``D``."""
    material = problem.material
    plane = plane_stress_matrix(material.poisson_ratio)
    factor = material.young_modulus / (1 - material.poisson_ratio**2)
    constitutive = np.zeros((6, 6))
    constitutive[:3, :3] = factor * material.thickness * plane
    constitutive[3:, 3:] = material.bending_stiffness * plane
    return constitutive


@njit(cache=True)
def _scatter_stiffness(strain, constitutive, area, position, nnz, out):  # pragma: no cover
    """Add ``A B^T D B`` of every element into the CSC data ``out`` (numba kernel).

    ``strain`` is ``(E, 6, n)`` (membrane rows then curvature rows), ``position`` ``(E0, n, n)``
    the CSC index of each entry for member 0 (-1 where constrained); member ``m`` is shifted by
    ``m nnz``.
    """
    n_elem, n_rows, nd = strain.shape
    n_elem0 = position.shape[0]
    weighted = np.empty((n_rows, nd))
    for e in range(n_elem):
        member = e // n_elem0
        local = e - member * n_elem0
        shift = member * nnz
        for a in range(n_rows):
            for j in range(nd):
                total = 0.0
                for b in range(n_rows):
                    total += constitutive[a, b] * strain[e, b, j]
                weighted[a, j] = total * area[e]
        for i in range(nd):
            for j in range(nd):
                p = position[local, i, j]
                if p >= 0:
                    total = 0.0
                    for a in range(n_rows):
                        total += strain[e, a, i] * weighted[a, j]
                    out[shift + p] += total


@dataclass(frozen=True)
class SparsePattern:
    """CSC structure of the constrained block-diagonal stiffness and where each element entry
    lands in it; built for one member and replicated (all members share the pattern)."""

    position: np.ndarray  # (E0, n, n) CSC data index of each entry of member 0, -1 if dropped
    nnz: int  # non-zeros of one member
    indices: np.ndarray
    indptr: np.ndarray
    n_free: int
    rank: np.ndarray  # (n_free,) system index of the i-th free DOF of a member


def sparse_pattern(dofs: np.ndarray, fixed: np.ndarray, members: int) -> SparsePattern:
    """Pattern for element DOFs ``dofs`` ``(E0, n)``, constrained mask ``fixed`` of one member.

    The free DOFs of a member are numbered in reverse Cuthill--McKee order of its graph (fill
    of the factor is then close to minimum-degree orderings, and the ordering is computed once
    for all members instead of by SuperLU on the whole batch).
    """
    n_free = int((~fixed).sum())
    nd = dofs.shape[1]
    rows = np.repeat(dofs, nd, axis=1).ravel()
    cols = np.tile(dofs, (1, nd)).ravel()
    keep = ~(fixed[rows] | fixed[cols])
    ascending = np.cumsum(~fixed) - 1
    graph = sp.csr_matrix(
        (np.ones(int(keep.sum())), (ascending[rows[keep]], ascending[cols[keep]])),
        shape=(n_free, n_free),
    )
    rank = np.argsort(reverse_cuthill_mckee(graph, symmetric_mode=True))
    free_index = np.where(fixed, -1, rank[np.maximum(ascending, 0)])
    key = free_index[cols[keep]] * n_free + free_index[rows[keep]]  # column-major: CSC order
    unique_keys, position = np.unique(key, return_inverse=True)
    nnz = len(unique_keys)
    column_start = np.searchsorted(unique_keys // n_free, np.arange(n_free))
    shift = np.arange(members)[:, None]
    full_position = np.full(rows.shape, -1, dtype=np.int64)
    full_position[keep] = position
    return SparsePattern(
        position=full_position.reshape(len(dofs), nd, nd),
        nnz=nnz,
        indices=((unique_keys % n_free)[None] + n_free * shift).ravel(),
        indptr=np.append((column_start[None] + nnz * shift).ravel(), nnz * members),
        n_free=n_free,
        rank=rank,
    )


class ShellBatch:
    """One problem on ``M`` meshes that share its topology (``nodes_batch`` ``(M, n, 3)``).

    Geometry, hinge and membrane operators, loads, constraints and the sparse pattern are built
    once and shared by every element solved on the batch.  DOFs are numbered member by member:
    ``3 n`` translations, then (Morley only) one rotation per edge.
    """

    def __init__(self, problem: ShellProblem, nodes_batch: np.ndarray | None = None):
        started = time.perf_counter()
        if nodes_batch is None:
            nodes_batch = problem.mesh.nodes[None]
        self.problem = problem
        self.stacked = stack(problem, np.asarray(nodes_batch, dtype=float))
        s = self.stacked
        self.geometry = element_geometry(s.nodes, s.triangles, s.neighbour, s.opposite)
        n_elem = len(s.triangles)
        self.membrane = membrane_strain_operator(self.geometry).reshape(n_elem, 3, 9)
        self.force = load_vector(problem, s, self.geometry.area)
        topo = problem.mesh.topology
        self.vertex_dofs = (3 * topo.triangles[..., None] + np.arange(3)).reshape(-1, 9)
        patch = np.concatenate([topo.triangles, topo.opposite], axis=1)
        self.patch_dofs = (3 * patch[..., None] + np.arange(3)).reshape(-1, 18)
        self._patterns: dict[tuple[bool, bool], SparsePattern] = {}
        self.hinge  # noqa: B018 - built here so that setup_seconds covers the shared geometry
        self.setup_seconds = time.perf_counter() - started

    @cached_property
    def hinge(self) -> np.ndarray:
        return hinge_operator(self.geometry, self.stacked.edge_codes).reshape(-1, 3, 18)

    def member_layout(self, element: str) -> tuple[np.ndarray, np.ndarray, int]:
        """Element DOFs ``(E0, n)``, constrained mask and block size of one member."""
        s = self.stacked
        n_translations = 3 * s.n_nodes
        rotation_free = shell_element(element).rotation_free
        if not rotation_free:
            topo = self.problem.mesh.topology
            dofs = np.concatenate([self.vertex_dofs, n_translations + topo.edge_id], axis=1)
            size = n_translations + s.n_edges
        else:
            dofs, size = self.patch_dofs, n_translations
        fixed = np.zeros(size, dtype=bool)
        fixed[self.problem.fixed_translations()] = True
        if not rotation_free:
            codes = self.problem.edge_codes()
            mirrored = (codes == CLAMPED) | (codes == SYMMETRY)
            fixed[n_translations + self.problem.mesh.topology.edge_id[mirrored]] = True
        return dofs, fixed, size

    def strain_operators(self, element: str) -> tuple[np.ndarray, np.ndarray]:
        """Membrane and curvature operators ``(E, 3, n)`` on the element DOFs."""
        n_elem = len(self.stacked.triangles)
        spec = shell_element(element)
        if not spec.rotation_free:
            curvature = morley_operator(self.geometry, self.stacked)
            membrane = np.concatenate([self.membrane, np.zeros((n_elem, 3, 3))], axis=2)
        else:
            matrix = spec.curvature_matrix(self.geometry, self.stacked.edge_codes)
            curvature = np.matmul(matrix, self.hinge)
            membrane = np.concatenate([self.membrane, np.zeros((n_elem, 3, 9))], axis=2)
        return membrane, curvature

    def stiffness(self, element: str, constrained: bool = True):
        """Assembled stiffness (CSC) with constrained DOFs dropped, or all DOFs kept, plus the
        operators: ``(matrix, membrane, curvature, dofs, fixed, size, rank)``; free DOF ``i``
        of member ``m`` is row ``m n_free + rank[i]``."""
        rotation_free = shell_element(element).rotation_free
        dofs, fixed, size = self.member_layout(element)
        if not constrained:
            fixed = np.zeros_like(fixed)
        family = (rotation_free, constrained)
        if family not in self._patterns:
            self._patterns[family] = sparse_pattern(dofs, fixed, self.stacked.members)
        pattern = self._patterns[family]
        membrane, curvature = self.strain_operators(element)
        strain = np.ascontiguousarray(np.concatenate([membrane, curvature], axis=1))
        data = np.zeros(len(pattern.indices))
        _scatter_stiffness(
            strain,
            constitutive_matrix(self.problem),
            self.geometry.area,
            pattern.position,
            pattern.nnz,
            data,
        )
        n_total = pattern.n_free * self.stacked.members
        matrix = sp.csc_matrix((data, pattern.indices, pattern.indptr), shape=(n_total,) * 2)
        return matrix, membrane, curvature, dofs, fixed, size, pattern.rank

    def solve(self, element: str) -> ShellSolution:
        """Assemble and solve ``element`` on every member of the batch."""
        started = time.perf_counter()
        problem, members = self.problem, self.stacked.members
        matrix, membrane, curvature, dofs, fixed, size, rank = self.stiffness(element)
        rhs = np.zeros((members, size))
        rhs[:, : 3 * self.stacked.n_nodes] = self.force.reshape(members, -1)
        u = np.zeros((members, size))
        assembled = time.perf_counter()
        status, message = "ok", "solved"
        try:
            factor = spla.splu(
                matrix,
                permc_spec="NATURAL" if members > 1 else "MMD_AT_PLUS_A",
                diag_pivot_thresh=0.0,
                options={"SymmetricMode": True},
            )
            pivots = np.abs(factor.U.diagonal())
            if pivots.min() < SINGULAR_PIVOT_RATIO * pivots.max():
                raise RuntimeError(f"pivot ratio {pivots.min() / pivots.max():.1e}")
            system_rhs = np.empty((members, len(rank)))
            system_rhs[:, rank] = rhs[:, ~fixed]
            u[:, ~fixed] = factor.solve(system_rhs.ravel()).reshape(members, -1)[:, rank]
        except RuntimeError as error:
            u[:] = np.nan
            status = "singular"
            message = (
                f"stiffness matrix is singular ({error}): the side conditions leave a rigid-body "
                "motion or mechanism; hold more translations"
            )
        if status == "ok" and not np.all(np.isfinite(u)):
            status, message = "failed", "solution is not finite; check the mesh and the loads"
        solved = time.perf_counter()
        global_dofs = (dofs[None] + size * np.arange(members)[:, None, None]).reshape(
            len(membrane), -1
        )
        element_u = u.ravel()[global_dofs]
        n_elem0 = problem.mesh.n_elements
        strain = np.einsum("eij,ej->ei", membrane, element_u).reshape(members, n_elem0, 3)
        kappa = np.einsum("eij,ej->ei", curvature, element_u).reshape(members, n_elem0, 3)
        displacement = u[:, : 3 * self.stacked.n_nodes].reshape(members, -1, 3)
        probe = problem.mesh.node_at(problem.probe_point)
        direction = np.asarray(problem.probe_direction, dtype=float)
        normalised = displacement[:, probe] @ direction / problem.reference
        return ShellSolution(
            status,
            message,
            element,
            problem.name,
            displacement,
            strain,
            kappa,
            normalised,
            problem.material,
            assembly_seconds=assembled - started,
            solve_seconds=solved - assembled,
        )


def solve(problem: ShellProblem, element: str, nodes_batch: np.ndarray | None = None):
    """Solve ``problem`` with ``element`` on its mesh or on a batch ``(M, n, 3)`` of moved nodes."""
    return ShellBatch(problem, nodes_batch).solve(element)
