"""Generic feedback laws (no torque, constant, tabulated): each a frozen dataclass.

The MK-type laws of the thesis live with the spin-web domain (:mod:`workbench.spinweb.laws`).
Every formula is written with NumPy so it evaluates floats and arrays alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from workbench.errors import InputError

from .base import FeedbackLaw, check_finite


@dataclass(frozen=True)
class NoTorque(FeedbackLaw):
    """M = 0: the uncontrolled deployment of Fig. 4.1."""

    name: ClassVar[str] = "none"

    def torque(self, omega: Any, t: Any) -> Any:
        return 0.0 * omega


@dataclass(frozen=True)
class ConstantTorque(FeedbackLaw):
    """M = value, a constant torque [N m]."""

    name: ClassVar[str] = "constant"
    value: float

    def __post_init__(self) -> None:
        check_finite("law", value=self.value)

    def torque(self, omega: Any, t: Any) -> Any:
        return self.value + 0.0 * omega


@dataclass(frozen=True)
class TabulatedTorque(FeedbackLaw):
    """Open-loop M(t): linear interpolation in (``times``, ``torques``), ends held constant.

    Replays an optimal solution; ω is ignored.
    """

    name: ClassVar[str] = "tabulated"
    times: tuple[float, ...]
    torques: tuple[float, ...]

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float)
        torques = np.asarray(self.torques, dtype=float)
        if times.ndim != 1 or times.shape != torques.shape or times.size < 1:
            raise InputError(
                "law.times", "times and torques need the same length, at least one entry"
            )
        check_finite("law", times=times, torques=torques)
        if np.any(np.diff(times) <= 0):
            raise InputError("law.times", "times must be strictly increasing", "sort them")
        # Arrays once, not a tuple conversion per evaluation (long optimal-torque tables).
        object.__setattr__(self, "_times", times)
        object.__setattr__(self, "_torques", torques)

    def torque(self, omega: Any, t: Any) -> Any:
        return np.interp(t, self._times, self._torques) + 0.0 * np.asarray(omega)
