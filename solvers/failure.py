"""The result of a solve that broke off with an exception (status "error", no iterate)."""

from __future__ import annotations

import re

import numpy as np

from solvers.base import NLP, NLPResult


def failed_result(backend: str, nlp: NLP, message: str, setup: float, elapsed: float) -> NLPResult:
    """An "error" result with NaN primal values, for a solver that raised instead of returning."""
    n, m = len(nlp.z0), len(nlp.lbg)
    return NLPResult(
        backend,
        "error",
        message,
        float("nan"),
        0,
        setup,
        elapsed,
        np.full(n, np.nan),
        np.zeros(m),
        np.zeros(n),
    )


def option_error(error: Exception) -> str:
    """One line for a solver that rejected its options: CasADi's innermost message (the last
    ``.../file.cpp:N: message`` line, without its path)."""
    messages = re.findall(r"^\.\.\./\S+:\d+: (.+)$", str(error), flags=re.MULTILINE)
    reason = messages[-1] if messages else str(error).strip().splitlines()[0]
    return f"the solver rejected its options: {reason}; fix [solver].backend_options"
