"""Curvature of the central element from its patch: the RF elements of paper 4 (section 3.5.3).

Every RF element here computes the constant curvature ``kappa = (k_xx, k_yy, 2 k_xy)`` of the
central element (local frame, ``kappa = grad grad w``) as ``kappa = C theta`` from the three
linearised hinge angles ``theta`` of :func:`workbench.shells.geometry.hinge_operator`; the
elements differ only in the 3 x 3 matrix ``C`` (all agree on uniform meshes, paper 4 / [46]):

* Sabourin--Brunet [137]: constant curvature normal to each edge, ``k_i = 2 theta_i / (h_c +
  h_d)`` (rotation difference over the mean distance to the two opposite vertices), superposed
  as ``kappa = sum_i k_i m_i m_i^T``.
* Onate--Cervera (BST) [123]: the boundary integral ``kappa = (1/A) sum_i L_i m_i (grad w)_i``
  with the edge gradient the mean of the two elements' gradients; since the gradient jump across
  an edge is ``theta_i m_i``, this is ``kappa = sum_i L_i theta_i / (2 A) m_i m_i^T``.
* Guo et al. [59]: Morley's constant curvature (:func:`morley_curvature_matrix`) with the
  mid-edge normal slope estimated from the patch as that of the parabola through the two
  opposite vertices, ``psi_i = h_c theta_i / (h_c + h_d)`` relative to the element.  It equals
  Sabourin--Brunet algebraically, as paper 4 states (tested through both code paths).
* Phaal--Calladine [129, 130]: constant curvature over the whole patch from the complete
  quadratic through the six patch nodes, the neighbours unfolded into the element plane about
  their shared edge (our reading of the refinement for non-coplanar patches).  The quadratic fit
  annihilates linear fields, as the hinge angles do, so it is ``C = G^-1`` where column ``j`` of
  ``G`` holds the hinge angles of the quadratic of unit curvature ``j``; this makes it exact for
  any constant curvature on any interior patch.
* Hybrid (paper 4): Phaal--Calladine on elements with three neighbours, Sabourin--Brunet on
  every element with a boundary edge.

Boundary conditions (section 3.7 of paper 1, as the thesis summarises them): a boundary edge has
a fictitious neighbour, the mirror image ``d`` of the own vertex ``c`` across the edge.

* Edge-based elements (SB, BST, Guo): free and simply supported edges add no hinge (zero normal
  curvature, no moment across the edge: the edge rotation is free); clamped and symmetry edges
  mirror the displacement too, ``theta = 2 n . (u_c - u_foot) / h_c`` (zero slope at the edge,
  ``k = 2 phi / h`` for SB, the BST rule ``(grad w)_edge . m = 0``).  Translations are held by
  the benchmark's side conditions (simply supported and clamped: ``w = 0``; symmetry: the
  normal component).
* Phaal--Calladine: their fictitious-node treatment, with the same mirror geometry and the same
  two hinge rules; the quadratic is then fitted through the fictitious node.
* Morley: the edge rotation DOF is free on free and simply supported edges and zero on clamped
  and symmetry edges.

The equation numbers of [59, 123, 129, 130, 137] could not be checked here (the papers are not
in our library); the formulas above are derived from the descriptions in the thesis and are
verified by the patch, rigid-body and benchmark tests in ``tests/shells``.
"""

from __future__ import annotations

import numpy as np

from workbench.shells.geometry import ElementGeometry, curvature_vector


def sabourin_brunet_matrix(geometry: ElementGeometry) -> np.ndarray:
    """``C`` of shape ``(E, 3, 3)``: column ``i`` is ``2 / (h_c + h_d) v(m_i)``."""
    weight = 2.0 / (geometry.h_c + geometry.h_d)
    return np.swapaxes(curvature_vector(geometry.edge_normal) * weight[..., None], 1, 2)


def onate_cervera_matrix(geometry: ElementGeometry) -> np.ndarray:
    """``C`` of the BST element: column ``i`` is ``L_i / (2 A) v(m_i)``."""
    weight = geometry.edge_length / (2.0 * geometry.area[:, None])
    return np.swapaxes(curvature_vector(geometry.edge_normal) * weight[..., None], 1, 2)


def morley_curvature_matrix(geometry: ElementGeometry) -> np.ndarray:
    """Morley's curvature from the relative mid-edge normal slopes ``psi`` (Morley 1971).

    With ``w`` quadratic, ``dw/dn`` is linear along an edge and its mean is the mid-edge value,
    so ``kappa = (1/A) oint m (grad w) ds = (1/A) sum_i L_i psi_i v(m_i)`` where ``psi_i`` is the
    mid-edge normal slope minus that of the linear interpolant of the corner deflections.
    """
    weight = geometry.edge_length / geometry.area[:, None]
    return np.swapaxes(curvature_vector(geometry.edge_normal) * weight[..., None], 1, 2)


def guo_matrix(geometry: ElementGeometry) -> np.ndarray:
    """Guo et al.: Morley curvature with mid-edge slopes ``psi_i = h_c theta_i / (h_c + h_d)``."""
    slope_estimate = geometry.h_c / (geometry.h_c + geometry.h_d)
    return morley_curvature_matrix(geometry) * slope_estimate[:, None, :]


def unfolded_patch(geometry: ElementGeometry) -> np.ndarray:
    """Plane coordinates ``(E, 6, 2)`` of the patch: vertices, then the neighbour vertices
    rotated about their shared edge into the element plane (mirror images on boundaries)."""
    local = geometry.local
    a = local[:, [1, 2, 0]]
    b = local[:, [2, 0, 1]]
    foot = a + geometry.s_d[..., None] * (b - a)
    neighbours = foot + geometry.h_d[..., None] * geometry.edge_normal
    return np.concatenate([local, neighbours], axis=1)


def phaal_calladine_matrix(geometry: ElementGeometry) -> np.ndarray:
    """``C = G^-1``, ``G[i, j]`` the hinge angle ``i`` of ``w_j`` in ``(x^2/2, y^2/2, x y/2)``."""
    patch = unfolded_patch(geometry)
    x, y = patch[..., 0], patch[..., 1]
    unit_quadratics = np.stack([0.5 * x * x, 0.5 * y * y, 0.5 * x * y], axis=-1)  # (E, 6, 3)
    a, b, c = unit_quadratics[:, [1, 2, 0]], unit_quadratics[:, [2, 0, 1]], unit_quadratics[:, :3]
    d = unit_quadratics[:, 3:]
    s_c, h_c = geometry.s_c[..., None], geometry.h_c[..., None]
    s_d, h_d = geometry.s_d[..., None], geometry.h_d[..., None]
    hinge_of_quadratics = (c - (1 - s_c) * a - s_c * b) / h_c + (d - (1 - s_d) * a - s_d * b) / h_d
    return np.linalg.inv(hinge_of_quadratics)
