"""What every feedback law is: a frozen dataclass of float parameters plus one formula.

A law maps the measured hub rate ω [rad/s] and the time t [s] to a hub torque M [N m];
positive torque spins the hub up (dH/dt = M).  ``torque`` works on floats and on NumPy arrays
(batch runs put arrays in the fields).  Laws are plain data so other back ends (the numba FE
kernel) can read the fields and re-implement the formula.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from workbench.errors import InputError
from workbench.numbers import infinity


@dataclass(frozen=True)
class FeedbackLaw:
    """Base of all laws and wrappers; subclasses set ``name`` and implement :meth:`torque`."""

    name: ClassVar[str] = ""

    def torque(self, omega: Any, t: Any) -> Any:
        raise NotImplementedError

    def parameters(self) -> dict[str, Any]:
        """Field name -> value (wrapped laws as nested dicts)."""
        out: dict[str, Any] = {}
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            out[field.name] = (
                {"name": value.name, **value.parameters()}
                if isinstance(value, FeedbackLaw)
                else value
            )
        return out


def check_finite(where: str, **values: Any) -> None:
    """InputError unless every value is finite (arrays: all entries)."""
    for key, value in values.items():
        if not np.all(np.isfinite(value)):
            raise InputError(f"{where}.{key}", f"must be finite (got {value!r})")


def check_positive(where: str, **values: Any) -> None:
    """InputError unless every value is finite and > 0."""
    check_finite(where, **values)
    for key, value in values.items():
        if not np.all(np.asarray(value) > 0):
            raise InputError(f"{where}.{key}", f"must be > 0 (got {value!r})")


def as_number(where: str, value: Any) -> float:
    """A user value as float, InputError if it is not a real number."""
    if infinity(value) is not None:  # an infinity as the job layer writes it ("inf")
        value = infinity(value)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(where, f"expected a number, got {value!r}")
    if not math.isfinite(value):
        raise InputError(where, f"must be finite (got {value!r})")
    return float(value)
