"""A bounded least-squares driver (scipy ``least_squares``) that keeps the best point seen.

Every residual evaluation is recorded, so the returned parameters are never worse by the cost
Σ r² than the start, whatever the optimiser's own stopping point.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares


@dataclass
class Minimum:
    theta: np.ndarray
    cost: float
    start_cost: float
    evaluations: int
    message: str


def minimise(
    residuals: Callable[[np.ndarray], np.ndarray],
    start: Sequence[float],
    lower: Sequence[float],
    upper: Sequence[float],
    max_evaluations: int = 200,
    diff_step: float = 1e-6,
    tolerance: float = 1e-12,
) -> Minimum:
    """min Σ r(θ)² over lower ≤ θ ≤ upper from ``start`` (clipped into the bounds)."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    start = np.clip(np.asarray(start, float), lower, upper)
    best = {"theta": start.copy(), "cost": np.inf, "count": 0}

    def recorded(theta: np.ndarray) -> np.ndarray:
        r = np.asarray(residuals(theta), dtype=float)
        cost = float(r @ r) if np.all(np.isfinite(r)) else np.inf
        best["count"] += 1
        if cost < best["cost"]:
            best.update(theta=np.array(theta, dtype=float), cost=cost)
        return np.where(np.isfinite(r), r, 1e6)

    start_cost = float(np.sum(recorded(start) ** 2))
    scale = np.where(np.abs(start) > 0, np.abs(start), 1.0)
    try:
        solution = least_squares(
            recorded,
            start,
            bounds=(lower, upper),
            x_scale=scale,
            diff_step=diff_step,
            ftol=tolerance,
            xtol=tolerance,
            gtol=tolerance,
            max_nfev=max_evaluations,
        )
        message = solution.message
    except (ValueError, ArithmeticError) as error:
        message = f"optimiser stopped: {error}"
    return Minimum(best["theta"], best["cost"], start_cost, best["count"], message)
