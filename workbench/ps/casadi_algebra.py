"""The NLP walk's algebra for CasADi: whole rows of nodes as MX matrices.

Each model expression is evaluated once on rows of nodes, so the graph size does not grow with
the mesh, and the collocation operators enter as sparse constant matrices (DM).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import casadi as ca
import numpy as np
import scipy.sparse as sp

from solvers.algebra import ModelFunction
from workbench.mathns import MathNamespace, casadi_namespace


def _row(value: Any, n: int) -> Any:
    """Broadcast a scalar result of an expression to a 1×n row."""
    if isinstance(value, ca.SX | ca.MX | ca.DM):
        if value.shape == (1, n):
            return value
        if value.numel() == 1:
            return ca.repmat(value, 1, n)
        return ca.reshape(value, 1, n)
    return ca.DM.ones(1, n) * float(value)


class CasadiAlgebra:
    """:class:`~solvers.algebra.ExpressionAlgebra` over the MX decision vector ``z``."""

    def __init__(self, z: ca.MX):
        self.z = z
        self.math: MathNamespace = casadi_namespace()

    def decision_values(self, shift: np.ndarray, scale: np.ndarray) -> ca.MX:
        return ca.DM(shift) + ca.DM(scale) * self.z

    def take(self, vector: ca.MX, index: np.ndarray) -> ca.MX:
        rows, cols = index.shape
        return ca.reshape(vector[index.T.ravel().tolist()], rows, cols)

    def node_times(self, start: Any, duration: Any, fractions: np.ndarray) -> Any:
        return start + duration * ca.DM(fractions).T

    def environment(self, base: dict[str, Any], rows: dict[str, Any], n: int) -> dict[str, Any]:
        return {**base, **rows}

    def rows_of(self, function: ModelFunction, env: dict[str, Any], n: int) -> Any:
        return _row(function(env, self.math), n)

    def table_of(
        self, function: ModelFunction, names: Iterable[str], env: dict[str, Any], n: int
    ) -> Any:
        values = function(env, self.math)
        return ca.vertcat(*(_row(values[name], n) for name in names))

    def product(self, table: Any, matrix: sp.csr_matrix) -> Any:
        return ca.mtimes(table, ca.DM(sp.csc_matrix(matrix.T)))

    def divide_rows(self, table: Any, divisors: np.ndarray) -> Any:
        return table * ca.repmat(ca.DM(1.0 / divisors), 1, table.shape[1])

    def weighted_sum(self, row: Any, weights: np.ndarray) -> Any:
        return ca.mtimes(row, ca.DM(weights))

    def flatten(self, value: Any) -> ca.MX:
        return ca.vec(value if isinstance(value, ca.MX) else ca.MX(value))
