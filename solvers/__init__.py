"""NLP backends behind one interface; look them up by name with :func:`get_backend`."""

from __future__ import annotations

from solvers.base import NLP, STATUSES, Backend, NLPOptions, NLPResult
from solvers.casadi_ipopt import CasadiIpopt
from solvers.casadi_sqp import CasadiSQP
from solvers.cyipopt_backend import CyIpopt
from solvers.pyomo_backend import PyomoCyIpopt

BACKENDS: dict[str, Backend] = {
    backend.name: backend for backend in (CasadiIpopt(), CasadiSQP(), CyIpopt(), PyomoCyIpopt())
}
DEFAULT_BACKEND = "ipopt"


def get_backend(name: str) -> Backend:
    """The backend called ``name``; raises KeyError listing the known names."""
    try:
        return BACKENDS[name]
    except KeyError:
        raise KeyError(f"unknown solver '{name}'; known solvers: {', '.join(BACKENDS)}") from None


__all__ = [
    "NLP",
    "STATUSES",
    "Backend",
    "NLPResult",
    "NLPOptions",
    "BACKENDS",
    "DEFAULT_BACKEND",
    "get_backend",
]
