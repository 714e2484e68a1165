"""The NLP every backend solves, its options (:class:`NLPOptions`), and the result type.

The transcription (``workbench.ps.transcription``) produces an :class:`NLP` as CasADi (MX)
expressions: decision vector ``z``, objective ``f(z)``, constraints ``lbg <= g(z) <= ubg``, bounds
``lbz <= z <= ubz`` and a start point.  Backends consume it however they like (CasADi's own
solvers directly, C-API solvers through CasADi functions for derivatives) and return an
:class:`NLPResult`.  Nothing here knows about phases or physics.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
import pandas as pd

from solvers.algebra import Walk
from workbench.results import SolveStatus, StatusResult, summary_of

#: Result statuses shared by all backends (``workbench.results.SolveStatus``).
STATUSES = ("optimal", "infeasible", "not_converged", "error")


@dataclass
class NLP:
    """``min f(z)  s.t.  lbg <= g(z) <= ubg,  lbz <= z <= ubz`` as CasADi expressions."""

    z: Any
    f: Any
    g: Any
    lbz: np.ndarray
    ubz: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    z0: np.ndarray
    lam_g0: np.ndarray | None = None
    lam_z0: np.ndarray | None = None
    #: The walk that built f and g, for backends that rebuild the same NLP in their own modelling
    #: language (Pyomo): its blocks in any :class:`~solvers.algebra.ExpressionAlgebra`, g's order.
    walk: Walk | None = None


@dataclass
class NLPOptions:
    """Options of one NLP solve, common to all backends (``SolveOptions`` drives the mesh).

    ``nlp_tol`` is the backend's convergence tolerance (IPOPT ``tol``, sqpmethod ``tol_pr`` and
    ``tol_du``); ``backend_options`` are passed to the backend as they are."""

    nlp_tol: float = 1e-10
    max_iterations: int = 3000
    verbose: bool = False
    warm_start: bool = False
    #: The start point is a neighbouring optimum (a refinement pass) but without multipliers:
    #: interior-point solvers start with a small barrier and push the point little off its bounds.
    near_optimal_start: bool = False
    backend_options: dict[str, Any] = field(default_factory=dict)
    #: Time budget of this solve [s] (IPOPT ``max_wall_time``, ``max_cpu_time`` for the system
    #: IPOPT of cyipopt and pyomo); None: no budget.
    max_seconds: float | None = None


@dataclass
class NLPResult(StatusResult):
    """What a backend returns: status, objective, primal and dual values, counters, timings."""

    backend: str
    status: SolveStatus
    message: str
    objective: float
    iterations: int
    setup_seconds: float
    solve_seconds: float
    z: np.ndarray
    lam_g: np.ndarray
    lam_z: np.ndarray

    success_status: ClassVar[str] = "optimal"

    def to_dataframe(self) -> pd.DataFrame:
        """One row per decision variable: its value and its bound multiplier."""
        return pd.DataFrame({"z": self.z, "lam_z": self.lam_z})

    def summary(self) -> dict[str, Any]:
        names = ("objective", "iterations", "setup_seconds", "solve_seconds")
        return {"backend": self.backend, **summary_of(self, *names)}


class Backend(ABC):
    """An NLP solver behind the common interface."""

    name: str

    @abstractmethod
    def unavailable_reason(self) -> str | None:
        """``None`` if the backend can run here, else why not (missing package, …)."""

    @abstractmethod
    def solve(self, nlp: NLP, options: NLPOptions) -> NLPResult:
        """Solve ``nlp``; never raise on solver failure, report it in the result's status."""

    def failure_result(
        self, nlp: NLP, message: str, setup_seconds: float = 0.0, solve_seconds: float = 0.0
    ) -> NLPResult:
        """A result with status "error" and no solution (NaN primal values)."""
        n, m = len(nlp.z0), len(nlp.lbg)
        nan = float("nan")
        return NLPResult(
            self.name, "error", message, nan, 0, setup_seconds, solve_seconds,
            np.full(n, nan), np.zeros(m), np.zeros(n),
        )  # fmt: skip

    def unavailable_result(self, nlp: NLP, reason: str) -> NLPResult:
        """The result of asking an unavailable backend to solve."""
        return self.failure_result(nlp, f"backend '{self.name}' unavailable: {reason}")
