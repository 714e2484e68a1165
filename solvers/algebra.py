"""What an NLP walk asks of a modelling language, and the labelled blocks it yields.

The transcription's walk (:mod:`workbench.ps.nlp_walk`) writes the NLP once against an
:class:`ExpressionAlgebra`: a math namespace of :mod:`workbench.mathns` plus the few array
operations the walk needs on tables of expressions (rows: variables, columns: nodes).  CasADi
(whole MX rows at once) and Pyomo (one scalar expression per node) each implement it, so both
build the same NLP, block by block and row by row, from one walk.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import scipy.sparse as sp

from workbench.mathns import MathNamespace

#: A model function ``f(env, m)``: an expression tree's ``evaluate`` or a vector field.
ModelFunction = Callable[[dict[str, Any], MathNamespace], Any]


@dataclass(frozen=True)
class Block:
    """Rows ``lower <= g <= upper`` of one labelled part of the NLP, or one objective term."""

    #: "defects", "path", "duration", "boundary" (rows of g) or "cost" (a term of f).
    kind: str
    label: str
    #: The rows as the algebra's flat column (:meth:`ExpressionAlgebra.flatten`), or the
    #: scalar term of the objective for kind "cost".
    expr: Any
    lower: float = -math.inf
    upper: float = math.inf
    #: The phase the block belongs to; None for the boundary rows and the Mayer term.
    phase: str | None = None


class ExpressionAlgebra(Protocol):
    """Expressions of one modelling language over its own decision variables z."""

    math: MathNamespace

    def decision_values(self, shift: np.ndarray, scale: np.ndarray) -> Any:
        """The vector ``shift + scale · z``, indexable by an int."""

    def take(self, vector: Any, index: np.ndarray) -> Any:
        """The table ``vector[index]`` for a 2-D int array (table[i, :] is row i)."""

    def node_times(self, start: Any, duration: Any, fractions: np.ndarray) -> Any:
        """The row ``start + duration · fractions``."""

    def environment(self, base: dict[str, Any], rows: dict[str, Any], n: int) -> Any:
        """What :meth:`rows_of` and :meth:`table_of` evaluate at: ``base`` plus ``rows``."""

    def rows_of(self, function: ModelFunction, env: Any, n: int) -> Any:
        """``function`` at every one of the ``n`` columns of ``env``, as a row."""

    def table_of(self, function: ModelFunction, names: Iterable[str], env: Any, n: int) -> Any:
        """The entries ``names`` of the mapping ``function`` returns, one row per name."""

    def product(self, table: Any, matrix: sp.csr_matrix) -> Any:
        """``table · matrixᵀ``."""

    def divide_rows(self, table: Any, divisors: np.ndarray) -> Any:
        """Row i of ``table`` divided by ``divisors[i]``."""

    def weighted_sum(self, row: Any, weights: np.ndarray) -> Any:
        """``Σ_j weights[j] · row[j]``."""

    def flatten(self, value: Any) -> Any:
        """A scalar, row or table as one column, column by column (CasADi's ``vec``)."""


#: The walk of an NLP: its blocks in the order of g, written in the given algebra.
Walk = Callable[[ExpressionAlgebra], Iterable[Block]]
