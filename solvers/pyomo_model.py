"""The NLP's walk written in Pyomo: the same blocks as the CasADi NLP, from the same model code.

:func:`pyomo_namespace` is the math namespace of :mod:`workbench.mathns` for Pyomo: a phase's
dynamics (expression trees or a model vector field ``f(env, m)``), path constraints, Lagrange,
Mayer and boundary expressions evaluate with it to Pyomo expressions, one node at a time.
:func:`build_model` runs the NLP's walk (:attr:`solvers.base.NLP.walk`) in :class:`PyomoAlgebra`:
one Pyomo variable per entry of the scaled decision vector z and one constraint per row of g, in
the NLP's ordering, so primal values and multipliers map back one to one.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
import pyomo.environ as pyo
import scipy.sparse as sp
from pyomo.core.expr.numvalue import is_potentially_variable

from solvers.algebra import ModelFunction
from solvers.base import NLP
from workbench.mathns import MathNamespace, namespace


def _numeric(*args: Any) -> bool:
    return not any(is_potentially_variable(a) for a in args)


def _fmax(a: Any, b: Any) -> Any:
    """max(a, b) = (a + b + |a − b|) / 2: piecewise linear like CasADi's fmax, no smoothing.

    Not ``Expr_if``: an ``Expr_if`` whose condition holds another one (a max of a max) crashes
    the ASL of Debian's libamplsolver (2019) when PyNumero loads the model; ``abs`` is safe.
    """
    return max(a, b) if _numeric(a, b) else (a + b + abs(a - b)) / 2


def _fmin(a: Any, b: Any) -> Any:
    """min(a, b) = (a + b − |a − b|) / 2."""
    return min(a, b) if _numeric(a, b) else (a + b - abs(a - b)) / 2


def _sign(x: Any) -> Any:
    """sign(x) ∈ {−1, 0, 1} as nested ``Expr_if`` (derivative zero, like CasADi's sign)."""
    if _numeric(x):
        return float(np.sign(x))
    return pyo.Expr_if(IF=x > 0, THEN=1.0, ELSE=pyo.Expr_if(IF=x < 0, THEN=-1.0, ELSE=0.0))


def _atan2(y: Any, x: Any) -> Any:
    """atan2(y, x) by the half-angle identity 2 atan(y / (√(x² + y²) + x)).

    Pyomo has no atan2; the identity is exact and smooth off the branch cut x ≤ 0, y = 0, where
    atan2 itself jumps (and at the origin, where it is undefined).
    """
    if _numeric(y, x):
        return math.atan2(y, x)
    return 2 * pyo.atan(y / (pyo.sqrt(x**2 + y**2) + x))


@cache
def pyomo_namespace() -> MathNamespace:
    """The namespace that builds Pyomo expressions (numbers stay numbers)."""
    return namespace("pyomo", pyo, atan2=_atan2, abs=abs, fmax=_fmax, fmin=_fmin, sign=_sign)


def _bound(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


@dataclass
class PyomoNLPModel:
    """A Pyomo model of one NLP: variables ``model.z[i]``, constraints ``model.g[k]``."""

    model: pyo.ConcreteModel
    #: Rows of g without a Pyomo constraint (constant, or unbounded): their multiplier is 0.
    skipped_rows: frozenset[int]

    def constraint(self, row: int) -> Any:
        """The Pyomo constraint of row ``row`` of g, or None for a skipped row."""
        return None if row in self.skipped_rows else self.model.g[row]


def _objects(shape: tuple[int, ...], entry) -> np.ndarray:
    """An object array of Pyomo expressions, ``entry(*index)`` at each index."""
    table = np.empty(shape, dtype=object)
    for index in np.ndindex(shape):
        table[index] = entry(*index)
    return table


class PyomoAlgebra:
    """:class:`~solvers.algebra.ExpressionAlgebra` over ``model.z``: object arrays, node by node.

    Every model expression is elementwise, so one scalar evaluation per node is the same function
    as CasADi's evaluation on a row of nodes.
    """

    def __init__(self, model: pyo.ConcreteModel):
        self.model = model
        self.math: MathNamespace = pyomo_namespace()
        self._tables = 0

    def decision_values(self, shift: np.ndarray, scale: np.ndarray) -> np.ndarray:
        z = self.model.z
        return _objects(
            shift.shape,
            lambda i: (
                float(shift[i]) + float(scale[i]) * z[i] if shift[i] else float(scale[i]) * z[i]
            ),
        )

    def take(self, vector: np.ndarray, index: np.ndarray) -> np.ndarray:
        return vector[index]

    def node_times(self, start: Any, duration: Any, fractions: np.ndarray) -> np.ndarray:
        return _objects(fractions.shape, lambda j: start + duration * float(fractions[j]))

    def environment(self, base: dict[str, Any], rows: dict[str, Any], n: int) -> list[dict]:
        return [{**base, **{name: row[j] for name, row in rows.items()}} for j in range(n)]

    def rows_of(self, function: ModelFunction, env: list[dict], n: int) -> np.ndarray:
        return _objects((n,), lambda j: function(env[j], self.math))

    def table_of(
        self, function: ModelFunction, names: Iterable[str], env: list[dict], n: int
    ) -> np.ndarray:
        """The table as named Pyomo Expressions: the NL file then holds each once (a defined
        variable that ASL evaluates once per call) instead of a copy in every row using it."""
        values = [function(node_env, self.math) for node_env in env]
        names = list(names)
        component = pyo.Expression(
            range(len(names)), range(n), rule=lambda _, i, j: values[j][names[i]]
        )
        self.model.add_component(f"table_{self._tables}", component)
        self._tables += 1
        return _objects((len(names), n), lambda i, j: component[i, j])

    def product(self, table: np.ndarray, matrix: sp.csr_matrix) -> np.ndarray:
        def entry(i: int, row: int) -> Any:
            stored = slice(matrix.indptr[row], matrix.indptr[row + 1])
            return pyo.quicksum(
                float(w) * table[i, c]
                for w, c in zip(matrix.data[stored], matrix.indices[stored], strict=True)
            )

        return _objects((table.shape[0], matrix.shape[0]), entry)

    def divide_rows(self, table: np.ndarray, divisors: np.ndarray) -> np.ndarray:
        return _objects(table.shape, lambda i, j: table[i, j] / float(divisors[i]))

    def weighted_sum(self, row: np.ndarray, weights: np.ndarray) -> Any:
        return pyo.quicksum(float(w) * value for w, value in zip(weights, row, strict=True))

    def flatten(self, value: Any) -> list[Any]:
        if isinstance(value, np.ndarray):
            return list(value.ravel(order="F"))
        return [value]


def build_model(nlp: NLP, z0: np.ndarray) -> PyomoNLPModel:
    """The Pyomo model of ``nlp``'s walk, started at the scaled point ``z0``."""
    model = pyo.ConcreteModel()
    lbz, ubz, lbg, ubg = nlp.lbz, nlp.ubz, nlp.lbg, nlp.ubg
    model.z = pyo.Var(
        range(len(lbz)),
        bounds=lambda _, i: (_bound(lbz[i]), _bound(ubz[i])),
        initialize=lambda _, i: float(z0[i]),
    )
    objective: Any = 0.0
    rows: list[Any] = []
    for block in nlp.walk(PyomoAlgebra(model)):
        if block.kind == "cost":
            objective = objective + block.expr
        else:
            rows.extend(block.expr)
    skipped = frozenset(
        k
        for k, row in enumerate(rows)
        if not is_potentially_variable(row) or not (np.isfinite(lbg[k]) or np.isfinite(ubg[k]))
    )

    def row_rule(_, k: int) -> Any:
        if k in skipped:
            return pyo.Constraint.Skip
        lower, upper = lbg[k], ubg[k]
        if lower == upper:
            return rows[k] == float(lower)
        return (_bound(lower), rows[k], _bound(upper))

    model.g = pyo.Constraint(range(len(rows)), rule=row_rule)
    model.objective = pyo.Objective(expr=objective, sense=pyo.minimize)
    return PyomoNLPModel(model, skipped)
