"""Legendre–Gauss–Lobatto (LGL) numerics in double precision (thesis section 3.3.2).

Everything here avoids the monomial basis (docs/references.md §3): Legendre values come from the
three-term recurrence, nodes from Newton's method, interpolation from the barycentric formula.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre


def legendre_values(n: int, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(P_n(x), P_{n-1}(x))`` by the three-term recurrence (n >= 1)."""
    p_prev = np.ones_like(x)
    p = x.copy()
    for k in range(2, n + 1):
        p_prev, p = p, ((2 * k - 1) * x * p - (k - 1) * p_prev) / k
    return p, p_prev


def _newton_nodes(n: int) -> np.ndarray:
    """Roots of (1 − x²) P_n'(x) by Newton from Chebyshev–Gauss–Lobatto starting points.

    (1 − x²) P_n' = n (P_{n−1} − x P_n), so Newton's step on g = x P_n − P_{n−1} is
    Δx = g / g' with g' = (n + 1) P_n, as in the classical LGL node algorithm.
    Only the left half is iterated; the right half is its mirror image, so the nodes are exactly
    symmetric and the middle node of an even degree is exactly zero.
    """
    half = n // 2 + 1
    x = -np.cos(np.pi * np.arange(half) / n)
    interior = slice(1, half)
    for _ in range(100):
        p, p_prev = legendre_values(n, x[interior])
        step = (x[interior] * p - p_prev) / ((n + 1) * p)
        x[interior] -= step
        if np.max(np.abs(step), initial=0.0) < 1e-17:
            break
    if n % 2 == 0:
        x[-1] = 0.0
    full = np.empty(n + 1)
    full[:half] = x
    full[n + 1 - half :] = -x[::-1]
    return full


@dataclass(frozen=True)
class LGLRule:
    """The LGL rule of degree ``n``: n + 1 nodes on [−1, 1] and everything built on them."""

    degree: int
    nodes: np.ndarray
    weights: np.ndarray
    #: P_N at the nodes; the barycentric weights are proportional to 1 / P_N(τ_j).
    legendre_at_nodes: np.ndarray
    differentiation: np.ndarray

    @property
    def barycentric_weights(self) -> np.ndarray:
        """Barycentric weights λ_j ∝ 1 / P_N(τ_j) (since d/dx[(1 − x²) P_N'] = −N(N+1) P_N)."""
        return 1.0 / self.legendre_at_nodes

    def integrate(self, values: np.ndarray) -> np.ndarray:
        """Gauss–Lobatto quadrature ∫_{-1}^{1} f dτ ≈ Σ w_i f_i (Eq. 3.59) along the last axis."""
        return values @ self.weights

    @property
    def integration(self) -> np.ndarray:
        """S with (S f)_i = ∫_{−1}^{τ_i} p(s) ds for the degree-N interpolant p of nodal f."""
        return integration_matrix(self.degree)

    def interpolation_matrix(self, points: np.ndarray) -> np.ndarray:
        """Matrix E with E @ f = the degree-N interpolant of nodal values f at ``points``."""
        return barycentric_matrix(self.nodes, self.barycentric_weights, np.asarray(points, float))


def differentiation_matrix(nodes: np.ndarray, legendre_at_nodes: np.ndarray) -> np.ndarray:
    """LGL differentiation matrix, Eq. 3.57 as corrected in docs/references.md §1.

    D_ij = P_N(τ_i) / (P_N(τ_j) (τ_i − τ_j)) for i ≠ j; the diagonal is minus the row sum of
    the off-diagonal entries (exact differentiation of constants, accurate at large N).
    """
    diff = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(diff, 1.0)
    d = (legendre_at_nodes[:, None] / legendre_at_nodes[None, :]) / diff
    np.fill_diagonal(d, 0.0)
    np.fill_diagonal(d, -d.sum(axis=1))
    return d


@lru_cache(maxsize=256)
def integration_matrix(degree: int) -> np.ndarray:
    """The LGL integration matrix of degree N (built in the Legendre basis, never monomials)."""
    tau = lgl_rule(degree).nodes
    vandermonde = legendre.legvander(tau, degree)
    unit = np.eye(degree + 1)
    integrals = np.column_stack(
        [legendre.legval(tau, legendre.legint(unit[n], lbnd=-1.0)) for n in range(degree + 1)]
    )
    matrix = np.linalg.solve(vandermonde.T, integrals.T).T
    matrix.setflags(write=False)
    return matrix


@lru_cache(maxsize=256)
def lgl_rule(degree: int) -> LGLRule:
    """The cached LGL rule of polynomial degree ``degree`` (>= 1), Eqs. 3.56–3.60."""
    if degree < 1:
        raise ValueError(f"LGL degree must be at least 1, got {degree}")
    nodes = _newton_nodes(degree)
    p_n, _ = legendre_values(degree, nodes)
    weights = 2.0 / (degree * (degree + 1) * p_n**2)
    d = differentiation_matrix(nodes, p_n)
    for array in (nodes, weights, p_n, d):
        array.setflags(write=False)
    return LGLRule(degree, nodes, weights, p_n, d)


def barycentric_matrix(nodes: np.ndarray, weights: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Interpolation matrix by the second (true) barycentric formula.

    Rows for points that coincide with a node are the corresponding unit rows, so the
    interpolant reproduces nodal values exactly.
    """
    diff = points[:, None] - nodes[None, :]
    exact = diff == 0.0
    diff[exact] = 1.0
    terms = weights[None, :] / diff
    matrix = terms / terms.sum(axis=1, keepdims=True)
    hit_rows = exact.any(axis=1)
    matrix[hit_rows] = exact[hit_rows].astype(float)
    return matrix
