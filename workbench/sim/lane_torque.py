"""Torque sources of the lane integrator (:mod:`workbench.sim.lanes`), one value per lane.

A source has ``law`` (the law the model's ``controls`` read), ``torque(t, y)`` at every
right-hand-side evaluation and ``advance(t, y, live)``, called before every step, which returns
the time each lane's step may not pass (``inf``: no limit) and whether any torque changed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import InputError
from workbench.laws import Delay, FeedbackLaw, RateLimit


def check_memoryless(law: FeedbackLaw) -> None:
    """Lanes evaluate ``law.torque`` directly: saturation is fine, rate limits and delays not."""
    node = law
    while True:
        if isinstance(node, RateLimit | Delay):
            raise InputError(
                "law", f"batch runs need a memoryless law; {node.name!r} has memory", "drop it"
            )
        if not hasattr(node, "law"):
            return
        node = node.law


@dataclass(frozen=True)
class Feedback:
    """Continuous feedback M = law(ω, t) from the first state, the hub rate ω."""

    law: FeedbackLaw

    def __post_init__(self) -> None:
        check_memoryless(self.law)

    def torque(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        return self.law.torque(y[:, 0], t) + 0.0 * t

    def advance(self, t: np.ndarray, y: np.ndarray, live: np.ndarray) -> tuple[float, bool]:
        return np.inf, False


#: ``sample(due, k, y)``: each lane's torque at its sample k (only the ``due`` lanes are used).
Sampler = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


@dataclass
class ZeroOrderHold:
    """A digital controller on every lane: at t = k·``period`` lane i samples its torque and
    holds it until the next sample, so every step ends on the lane's next sample time."""

    law: FeedbackLaw
    period: float
    lanes: int
    sample: Sampler
    index: np.ndarray = field(init=False)
    held: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        check_memoryless(self.law)
        self.index = np.full(self.lanes, -1)
        self.held = np.zeros(self.lanes)

    def torque(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        return self.held

    def advance(self, t: np.ndarray, y: np.ndarray, live: np.ndarray) -> tuple[np.ndarray, bool]:
        due = live & (t >= (self.index + 1) * self.period)
        sampling = bool(np.any(due))
        if sampling:
            self.index = np.where(due, self.index + 1, self.index)
            self.held = np.where(due, self.sample(due, self.index, y), self.held)
        return (self.index + 1) * self.period, sampling
