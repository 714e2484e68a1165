"""One-line messages for solver failures (CasADi errors without their source paths)."""

from __future__ import annotations

import re


def option_error(error: Exception) -> str:
    """One line for a solver that rejected its options: CasADi's innermost message (the last
    ``.../file.cpp:N: message`` line, without its path)."""
    messages = re.findall(r"^\.\.\./\S+:\d+: (.+)$", str(error), flags=re.MULTILINE)
    reason = messages[-1] if messages else str(error).strip().splitlines()[0]
    return f"the solver rejected its options: {reason}; fix [solver].backend_options"
