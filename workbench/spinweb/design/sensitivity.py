"""Sensitivity of a fit cost to each fitted parameter: a ±1 % profile around the optimum.

For parameter j the cost is evaluated at θ_j (1 ± h) with the others held; the central
differences give dJ/d ln θ_j and d²J/d(ln θ_j)², i.e. how sharply the data pin θ_j down.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np


def cost_profile(
    cost: Callable[[np.ndarray], float],
    theta: Sequence[float],
    names: Sequence[str],
    step: float = 0.01,
) -> dict[str, dict[str, float]]:
    """name -> {cost_minus, cost_plus, d_cost_d_log, d2_cost_d_log2} at relative ``step``."""
    theta = np.asarray(theta, dtype=float)
    centre = cost(theta)
    out = {}
    for j, name in enumerate(names):
        shifted = []
        for sign in (-1.0, 1.0):
            trial = theta.copy()
            trial[j] *= 1.0 + sign * step
            shifted.append(cost(trial))
        minus, plus = shifted
        out[name] = {
            "cost_minus": float(minus),
            "cost_plus": float(plus),
            "d_cost_d_log": float((plus - minus) / (2 * step)),
            "d2_cost_d_log2": float((plus - 2 * centre + minus) / step**2),
        }
    return out
