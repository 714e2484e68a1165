"""Many closed-loop runs at once with a sampled-data controller: delay, gain error, noise.

The robustness runs need a pure time delay, which the event simulator handles by the method of
steps (one ``solve_ivp`` call per delay interval: seconds per run for a 0.1 s delay).  Here the
controller is digital: every ``dt`` it reads the hub rate measured ``delay`` earlier (linear
interpolation in a ring buffer of past rates) plus sensor noise, and applies
M = gain · law(ω_measured, t − delay) held over the step (zero-order hold).  The runs are lanes
of :func:`~workbench.sim.lanes.run_lanes` with classical RK4 steps of ``dt``: the model's own
regime functions, guards located and snapped, and the event simulator's statuses.

Lanes are independent element-wise computations, so a lane's result does not depend on which
other lanes share its batch: runs split over processes give bit-identical results.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.laws import FeedbackLaw
from workbench.sim.hybrid import HybridModel
from workbench.sim.lane_torque import ZeroOrderHold
from workbench.sim.lanes import LaneSummary, run_lanes
from workbench.sim.steppers import ClassicalRK4


@dataclass
class Controller:
    """The digital controller of every lane: law, gain factor, delay [s], noise 1σ [rad/s].

    ``noise`` holds each lane's standard-normal sequence, one value per ``noise_period``.
    """

    law: FeedbackLaw
    gain: np.ndarray
    delay: np.ndarray
    noise_sigma: np.ndarray
    noise: np.ndarray
    noise_period: float


class _DelayedReading:
    """The controller's torque at sample k from the hub rates it has sampled so far."""

    def __init__(self, controller: Controller, omega0: np.ndarray, dt: float):
        self.controller, self.dt = controller, dt
        self.ring = int(np.ceil(np.max(controller.delay, initial=0.0) / dt)) + 2
        self.history = np.repeat(omega0[:, None], self.ring, axis=1)
        self.lane = np.arange(len(omega0))

    def __call__(self, due: np.ndarray, k: np.ndarray, y: np.ndarray) -> np.ndarray:
        controller, dt, ring, history = self.controller, self.dt, self.ring, self.history
        history[due, k[due] % ring] = y[due, 0]
        lane = self.lane
        # the rate measured `delay` ago: linear interpolation between the stored samples
        back = np.minimum(controller.delay / dt, k)
        base = np.floor(back).astype(int)
        share = back - base
        newer = history[lane, (k - base) % ring]
        older = history[lane, (k - np.minimum(base + 1, k)) % ring]
        measured = (1 - share) * newer + share * older
        t = k * dt
        slot = np.minimum((t / controller.noise_period).astype(int), controller.noise.shape[1] - 1)
        measured = measured + controller.noise_sigma * controller.noise[lane, slot]
        return controller.gain * controller.law.torque(measured, t - controller.delay)


def run_sampled(
    model: HybridModel,
    p,
    controller: Controller,
    x0: np.ndarray,
    regimes: list[str],
    t_end: float,
    dt: float = 0.02,
) -> LaneSummary:
    """Integrate all lanes from ``x0`` (lanes × states) to ``t_end`` with steps ``dt``.

    A lane stops when its hub reverses.  The step cap allows every sample interval twice over
    (plus 1,000 steps) for the secant steps onto guards.
    """
    y = np.array(x0, dtype=float)
    hold = ZeroOrderHold(controller.law, dt, len(y), _DelayedReading(controller, y[:, 0], dt))
    samples = int(np.ceil(t_end / dt))
    return run_lanes(
        model,
        p,
        hold,
        y,
        regimes,
        t_end,
        ClassicalRK4(dt),
        stop_on_hub_reversal=True,
        max_iterations=2 * samples + 1000,
    )
