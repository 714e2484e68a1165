"""A math namespace on Python floats (the ``math`` module): the fastest way to evaluate one
model right-hand side per solver call in a forward simulation."""

from __future__ import annotations

import math

from workbench.mathns import namespace


def _sign(value: float) -> float:
    return float(value > 0) - float(value < 0)


SCALAR = namespace("math", math, abs=abs, fmax=max, fmin=min, sign=_sign)
