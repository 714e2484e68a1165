"""Confidence intervals of a success probability."""

from __future__ import annotations

import math

#: Two-sided 95 % normal quantile.
Z95 = 1.959963984540054


def wilson_interval(successes: int, runs: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (Wilson 1927); (0, 1) for no runs."""
    if runs <= 0:
        return 0.0, 1.0
    share = successes / runs
    denominator = 1 + z**2 / runs
    centre = (share + z**2 / (2 * runs)) / denominator
    half = z * math.sqrt(share * (1 - share) / runs + z**2 / (4 * runs**2)) / denominator
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == runs else min(1.0, centre + half)
    return low, high
