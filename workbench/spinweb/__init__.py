"""The spin-web domain: models (thesis §3.2), patterns, MK-type laws, FE, design, web OCPs.

Importing the package registers the MK-type laws (:mod:`.laws`) in :data:`workbench.laws.LAWS`.

Public API for the optimiser and the simulator:

* :mod:`workbench.spinweb.hub_coiled` — ``coiled_clockwise_rhs``, ``straight_rhs``,
  ``coiled_counterclockwise_rhs`` (each ``(x, u, p, m)``), tensions, invariants H and E,
  ``coiled_inertia`` J(L);
* :mod:`workbench.spinweb.spool_coiled` — ``spool_rhs``;
* :mod:`workbench.spinweb.patterns` — folding patterns a(L), b(L), L_max;
* :mod:`workbench.spinweb.parameters` — ``WebParameters``, ``web_parameters_from_table``,
  ``ModelConstants``;
* :mod:`workbench.spinweb.cases` — physics case files.
"""

from . import laws  # noqa: F401  (registers the MK-type laws)
from .parameters import ModelConstants, WebParameters, web_parameters_from_table
from .patterns import PATTERNS, FoldingPattern, get_pattern, register_pattern

__all__ = [
    "PATTERNS",
    "FoldingPattern",
    "ModelConstants",
    "WebParameters",
    "get_pattern",
    "register_pattern",
    "web_parameters_from_table",
]
