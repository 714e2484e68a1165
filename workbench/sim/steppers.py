"""Steppers of the lane integrator (:mod:`workbench.sim.lanes`): one step of every lane at once.

``step(rates, t, y, h, f)`` advances lanes × states ``y`` from times ``t`` by steps ``h`` (one
per lane); ``rates(t, y)`` returns (dy/dt, torque) with each lane in its own regime, and ``f``
is dy/dt at (t, y) for steppers that reuse their last stage (``fsal``).  The returned
:class:`Trial` says which lanes stayed finite, which steps are accepted and the next step size.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

Rates = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]

# Dormand–Prince 5(4) tableau (the coefficients of scipy's RK45).
_C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1])
_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
]
_B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_E = np.array([-71 / 57600, 0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])


@dataclass
class Trial:
    """One tried step of every lane; ``f`` and ``torque`` at its end where the stepper has them."""

    y: np.ndarray
    finite: np.ndarray
    accept: np.ndarray
    h_next: np.ndarray
    f: np.ndarray | None = None
    torque: np.ndarray | None = None


@dataclass(frozen=True)
class DormandPrince5:
    """Adaptive Dormand–Prince 5(4) with scipy RK45's error norm and step-size factors."""

    rtol: float = 1e-8
    atol: float = 1e-8
    first_step: float = 0.01
    fsal: ClassVar[bool] = True

    def initial_step(self, t_end: float) -> float:
        return min(self.first_step, t_end)

    def step(self, rates: Rates, t, y, h, f) -> Trial:
        stages = [f]
        for row, c in zip(_A[1:], _C[1:], strict=True):
            slope = sum(a * k for a, k in zip(row, stages, strict=False))
            k, _ = rates(t + c * h, y + h[:, None] * slope)
            stages.append(k)
        y_new = y + h[:, None] * sum(b * k for b, k in zip(_B, stages, strict=False))
        f_new, torque = rates(t + h, y_new)
        stages.append(f_new)
        error = h[:, None] * sum(e * k for e, k in zip(_E, stages, strict=True))
        scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
        norm = np.sqrt(np.mean((error / scale) ** 2, axis=1))
        finite = np.all(np.isfinite(y_new), axis=1) & np.isfinite(norm)
        accept = finite & (norm <= 1.0)
        factor = np.clip(0.9 * np.where(norm > 0, norm, 1e-10) ** -0.2, 0.2, 10.0)
        h_next = np.where(accept, h * factor, h * np.minimum(factor, 1.0))
        return Trial(y_new, finite, accept, h_next, f_new, torque)


@dataclass(frozen=True)
class ClassicalRK4:
    """Classical Runge–Kutta 4 with the fixed step ``dt`` [s]: every finite step is accepted."""

    dt: float
    fsal: ClassVar[bool] = False

    def initial_step(self, t_end: float) -> float:
        return self.dt

    def step(self, rates: Rates, t, y, h, f) -> Trial:
        half, hh = 0.5 * h, h[:, None]
        k1, _ = rates(t, y)
        k2, _ = rates(t + half, y + 0.5 * hh * k1)
        k3, _ = rates(t + half, y + 0.5 * hh * k2)
        k4, _ = rates(t + h, y + hh * k3)
        y_new = y + hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        finite = np.all(np.isfinite(y_new), axis=1)
        return Trial(y_new, finite, finite, np.full_like(h, self.dt))
