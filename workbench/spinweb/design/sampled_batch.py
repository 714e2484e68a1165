"""Many closed-loop runs at once with a sampled-data controller: delay, gain error, noise.

The robustness runs need a pure time delay, which the event simulator handles by the method of
steps (one ``solve_ivp`` call per delay interval: seconds per run for a 0.1 s delay).  Here the
controller is digital: every ``dt`` it reads the hub rate measured ``delay`` earlier (linear
interpolation in a ring buffer of past rates) plus sensor noise, and applies
M = gain · law(ω_measured, t − delay) held over the step (zero-order hold).  The plant is the
hub-coiled model's own regime functions (no second copy of the equations), advanced by
classical RK4 per lane ("lane" = one run), with each lane's regime switch placed on its guard by
a secant step and the state snapped onto the boundary, as the event simulator does.

Lanes are independent element-wise computations, so a lane's result does not depend on which
other lanes share its batch: runs split over processes give bit-identical results.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.laws import FeedbackLaw
from workbench.mathns import NUMPY
from workbench.sim.hybrid import HybridModel


@dataclass
class LaneSummary:
    """Per-lane outcome arrays of :func:`run_sampled`."""

    status: np.ndarray
    omega_min: np.ndarray
    final_state: np.ndarray
    straight_time: np.ndarray
    first_reversal: np.ndarray
    torque_peak: np.ndarray


def _rates(model: HybridModel, names, codes, y, torque, p) -> np.ndarray:
    x = [y[:, i] for i in range(model.size)]
    u = [torque]
    present = np.flatnonzero(np.bincount(codes, minlength=len(names)))
    if len(present) == 1:  # the common case: every lane in one regime
        rates = model.regimes[names[present[0]]].rhs(x, u, p, NUMPY)
        return np.column_stack(np.broadcast_arrays(*rates))
    out = np.zeros_like(y)
    for index in present:
        rates = model.regimes[names[index]].rhs(x, u, p, NUMPY)
        mask = codes == index
        out[mask] = np.column_stack(np.broadcast_arrays(*rates))[mask]
    return out


def _rk4(model, names, codes, y, torque, p, h) -> np.ndarray:
    h = h[:, None]
    k1 = _rates(model, names, codes, y, torque, p)
    k2 = _rates(model, names, codes, y + 0.5 * h * k1, torque, p)
    k3 = _rates(model, names, codes, y + 0.5 * h * k2, torque, p)
    k4 = _rates(model, names, codes, y + h * k3, torque, p)
    return y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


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


def run_sampled(
    model: HybridModel,
    p,
    controller: Controller,
    x0: np.ndarray,
    regimes: list[str],
    t_end: float,
    dt: float = 0.02,
) -> LaneSummary:
    """Integrate all lanes from ``x0`` (lanes × states) to ``t_end`` with steps ``dt``."""
    names = list(model.regimes)
    y = np.array(x0, dtype=float)
    lanes = y.shape[0]
    codes = np.array([names.index(name) for name in regimes])
    steps = int(round(t_end / dt))
    ring = int(np.ceil(np.max(controller.delay, initial=0.0) / dt)) + 2
    history = np.repeat(y[:, :1], ring, axis=1)
    status = np.full(lanes, "ok", dtype=object)
    done = np.zeros(lanes, dtype=bool)
    omega_min, torque_peak = y[:, 0].copy(), np.zeros(lanes)
    straight_time = np.full(lanes, np.nan)
    first_reversal = np.full(lanes, np.nan)
    lane_index = np.arange(lanes)
    full = np.full(lanes, dt)
    with np.errstate(all="ignore"):
        for k in range(steps):
            t = k * dt
            history[:, k % ring] = y[:, 0]
            # the rate measured `delay` ago: linear interpolation between the stored samples
            back = np.minimum(controller.delay / dt, k)
            base = np.floor(back).astype(int)
            share = back - base
            newer = history[lane_index, (k - base) % ring]
            older = history[lane_index, (k - np.minimum(base + 1, k)) % ring]
            measured = (1 - share) * newer + share * older
            slot = np.minimum(int(t / controller.noise_period), controller.noise.shape[1] - 1)
            measured = measured + controller.noise_sigma * controller.noise[:, slot]
            torque = controller.gain * controller.law.torque(measured, t - controller.delay)
            torque = np.where(done, 0.0, torque)
            y_new = _rk4(model, names, codes, y, torque, p, full)
            y_new = _switch(model, names, codes, y, y_new, torque, p, dt, status, done)
            finite = np.all(np.isfinite(y_new), axis=1)
            diverged = ~finite & ~done
            status[diverged] = "diverged"
            done |= diverged
            y = np.where(done[:, None], y, y_new)
            omega = y[:, 0]
            live = ~done
            omega_min = np.where(live, np.minimum(omega_min, omega), omega_min)
            torque_peak = np.where(live, np.maximum(torque_peak, np.abs(torque)), torque_peak)
            reversed_now = live & (omega <= 0)
            first_reversal[reversed_now] = t + dt
            status[reversed_now] = "hub_reversed"
            done |= reversed_now
            straight = live & np.isnan(straight_time) & (codes == names.index("straight"))
            straight_time[straight] = t + dt
    return LaneSummary(status.astype(str), omega_min, y, straight_time, first_reversal, torque_peak)


def _switch(model, names, codes, y, y_new, torque, p, dt, status, done) -> np.ndarray:
    """Lanes whose step crossed a guard of their regime: step onto it, snap, switch, finish."""
    x_old = [y[:, i] for i in range(model.size)]
    x_new = [y_new[:, i] for i in range(model.size)]
    for index in np.flatnonzero(np.bincount(codes, minlength=len(names))):
        lane = (codes == index) & ~done
        for guard in model.regimes[names[index]].guards:
            g0 = guard.function(x_old, p, NUMPY) * guard.direction
            g1 = guard.function(x_new, p, NUMPY) * guard.direction
            crossed = lane & (g0 < 0) & (g1 >= 0)
            if not np.any(crossed):
                continue
            share = np.clip(g0 / (g0 - g1), 0.0, 1.0)
            part = _rk4(model, names, codes, y, torque, p, share * dt)
            if guard.status is not None:
                status[crossed] = guard.status
                done |= crossed
                y_new[crossed] = part[crossed]
                continue
            snapped = guard.snap([part[:, i] for i in range(model.size)], p, NUMPY)
            for i, value in enumerate(snapped):
                part[:, i] = np.broadcast_to(value, crossed.shape)
            target = names.index(guard.target)
            new_codes = np.where(crossed, target, codes)
            rest = _rk4(model, names, new_codes, part, torque, p, (1.0 - share) * dt)
            y_new[crossed] = rest[crossed]
            codes[crossed] = target
            lane = lane & ~crossed
    return y_new
