"""Math namespaces: the tiny vocabulary every model is written against.

A model (dynamics, path constraint, feedback law) is written once as a Python function that takes
its inputs and a namespace ``m`` and uses only ``m.sin``, ``m.cos``, ``m.sqrt``, ... .  Handing it
:data:`NUMPY` gives fast numeric evaluation (forward simulation); handing it
:func:`casadi_namespace` gives CasADi expressions for the NLP; later back ends (Pyomo) add their
own namespace with the same fields.  This is the "one source of truth for dynamics" of DESIGN.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from functools import cache
from types import ModuleType
from typing import Any

import numpy as np

Fn = Callable[..., Any]


@dataclass(frozen=True)
class MathNamespace:
    """Functions and constants a model may use; one instance per numeric back end."""

    name: str
    sin: Fn
    cos: Fn
    tan: Fn
    asin: Fn
    acos: Fn
    atan: Fn
    atan2: Fn
    sinh: Fn
    cosh: Fn
    tanh: Fn
    exp: Fn
    log: Fn
    sqrt: Fn
    abs: Fn
    fmax: Fn
    fmin: Fn
    sign: Fn
    pi: float = math.pi

    def function(self, name: str) -> Fn:
        """The function called ``name`` (one of :data:`FUNCTION_NAMES`)."""
        if name not in FUNCTION_NAMES:
            raise KeyError(name)
        return getattr(self, name)


#: Names of the unary and binary functions every namespace provides.
FUNCTION_NAMES = tuple(f.name for f in fields(MathNamespace) if f.name not in ("name", "pi"))


def namespace(name: str, module: ModuleType, **spelled: str | Fn) -> MathNamespace:
    """The namespace whose functions are ``module``'s attributes of the same name.

    ``spelled`` names the exceptions: a function the module spells otherwise (a string, the
    attribute's name) or provides not at all (a callable).
    """
    unknown = sorted(set(spelled) - set(FUNCTION_NAMES))
    if unknown:
        raise KeyError(unknown[0])
    chosen = {fn: spelled.get(fn, fn) for fn in FUNCTION_NAMES}
    return MathNamespace(
        name=name,
        **{fn: getattr(module, f) if isinstance(f, str) else f for fn, f in chosen.items()},
    )


NUMPY = namespace(
    "numpy",
    np,
    asin="arcsin",
    acos="arccos",
    atan="arctan",
    atan2="arctan2",
    fmax="maximum",
    fmin="minimum",
)


@cache
def casadi_namespace() -> MathNamespace:
    """The namespace that builds CasADi SX/MX expressions (imported lazily)."""
    import casadi as ca

    return namespace("casadi", ca, abs="fabs")
