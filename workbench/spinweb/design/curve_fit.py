"""Mode (a): fit a law's M(ω, t) to the reference's (ω, M) samples over the deployment.

Cost J = (1/T) ∫ ((M_law(ω*(t), t) − M*(t)) / max|M*|)² dt (trapezoidal weights on the
samples), minimised over the family's free parameters by bounded least squares.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .families import LawFamily
from .least_squares import minimise
from .reference import ReferenceTrajectory
from .result import FitResult, fit_result


def trapezoid_weights(t: np.ndarray) -> np.ndarray:
    """w with Σ w f(t_i) = ∫ f dt / T by the trapezoidal rule."""
    widths = np.diff(t)
    weights = np.zeros_like(t)
    weights[:-1] += widths / 2
    weights[1:] += widths / 2
    return weights / (t[-1] - t[0])


def curve_residuals(family: LawFamily, reference: ReferenceTrajectory):
    """θ -> residual vector whose squared sum is the mode-(a) cost."""
    roots = np.sqrt(trapezoid_weights(reference.t))
    peak = max(float(np.max(np.abs(reference.torque))), 1e-12)
    omega, t, torque = reference.omega, reference.t, reference.torque

    def residuals(theta: np.ndarray) -> np.ndarray:
        law = family.build(theta, reference)
        with np.errstate(all="ignore"):
            return roots * (law.torque(omega, t) - torque) / peak

    return residuals


def fit_curve(
    family: LawFamily, reference: ReferenceTrajectory, start: Sequence[float] | None = None
) -> FitResult:
    """Mode (a) fit with its ±1 % cost profile."""
    residuals = curve_residuals(family, reference)
    start = family.start(reference) if start is None else start
    found = minimise(residuals, start, family.lower, family.upper)
    return fit_result(family, reference, "curve", start, found, residuals)
