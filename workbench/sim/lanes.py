"""Many runs of one hybrid model at once ("lanes"): one vectorised integrator, pluggable steppers.

Every lane carries its own constants (arrays in the constants record and in the law's fields),
time, step size, regime and status, so a Monte-Carlo batch is one NumPy loop instead of a
thousand ``solve_ivp`` calls.  Each step evaluates the regimes present for all lanes and picks
each lane's own regime (the same pure regime functions the event simulator uses).  The stepper
(:mod:`workbench.sim.steppers`: adaptive Dormand–Prince 5(4), fixed-step RK4) advances every
lane; the torque source (:mod:`workbench.sim.lane_torque`: continuous feedback or a sampled
zero-order hold) says where steps must end.  A step that crosses a guard of its lane's regime
is shortened by secant steps until it ends within ``guard_tolerance`` past the boundary; the
lane is then snapped onto the boundary and switches regime or stops with the guard's status,
like the event location of :mod:`workbench.sim.simulate`.

Statuses are the event simulator's (:mod:`workbench.sim.status`, the most severe is kept):
"hub_reversed" at the end of the step where ω changed sign, "recoiled" on a switch from an
uncoiled regime into a coiled one, "diverged" for a non-finite step, |ω| above
``omega_limit`` or a lane still running after ``max_iterations`` steps.  A lane's arithmetic
uses only its own values, so its result does not depend on which other lanes share its batch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from workbench.errors import InputError
from workbench.laws import FeedbackLaw, innermost
from workbench.mathns import NUMPY

from .hybrid import Guard, HybridModel
from .options import SimulationOptions
from .progress import progress_bar
from .status import STATUS_RANK, STATUSES
from .steppers import Trial

_RECOILED, _HUB_REVERSED, _DIVERGED = (
    STATUS_RANK[name] for name in ("recoiled", "hub_reversed", "diverged")
)
_OMEGA_LIMIT = SimulationOptions.model_fields["omega_limit"].default
#: A step within this share of the distance to its lane's stop ends exactly on the stop.
_LANDING = 1e-12


class TorqueSource(Protocol):
    """See :mod:`workbench.sim.lane_torque`."""

    law: FeedbackLaw

    def torque(self, t: np.ndarray, y: np.ndarray) -> np.ndarray: ...

    def advance(self, t: np.ndarray, y: np.ndarray, live: np.ndarray) -> tuple[Any, bool]: ...


class Stepper(Protocol):
    """See :mod:`workbench.sim.steppers`."""

    fsal: bool

    def initial_step(self, t_end: float) -> float: ...

    def step(self, rates, t, y, h, f) -> Trial: ...


@dataclass
class LaneSummary:
    """Per-lane outcome of :func:`run_lanes` (no time histories).

    ``straight_time``: first switch into an uncoiled regime; ``first_reversal``: end of the
    first step where ω changed sign (NaN: never); ``capped``: lanes stopped by the step cap.
    """

    status: np.ndarray
    t_reached: np.ndarray
    final_state: np.ndarray
    omega_min: np.ndarray
    straight_time: np.ndarray
    first_reversal: np.ndarray
    torque_peak: np.ndarray
    power_peak: np.ndarray
    switches: np.ndarray
    capped: np.ndarray
    steps: int


def run_lanes(
    model: HybridModel,
    p: Any,
    source: TorqueSource,
    x0: np.ndarray,
    regimes: list[str],
    t_end: float,
    stepper: Stepper,
    stop_on_hub_reversal: bool = False,
    guard_tolerance: float = 1e-10,
    max_iterations: int = 200_000,
    omega_limit: float = _OMEGA_LIMIT,
    progress: bool = False,
) -> LaneSummary:
    """Integrate ``len(x0)`` lanes from ``x0`` (lanes × states), lane i from ``regimes[i]``.

    ``progress`` shows the time reached by the slowest lane on stderr.
    """
    model.check_law(source.law)
    run = _LaneRun(model, p, source, stepper, x0, regimes, t_end, guard_tolerance, omega_limit)
    with np.errstate(all="ignore"), progress_bar("batch", t_end, progress) as bar:
        while not np.all(run.done) and run.steps < max_iterations:
            run.step(stop_on_hub_reversal)
            if run.steps % 25 == 0:
                bar.update(float(np.min(np.where(run.done, t_end, run.t))))
    return run.summary()


def _columns(y: np.ndarray) -> list[np.ndarray]:
    return [y[:, i] for i in range(y.shape[1])]


class _LaneRun:
    """The state of every lane and one step of all of them."""

    def __init__(self, model, p, source, stepper, x0, regimes, t_end, guard_tolerance, limit):
        self.model, self.p, self.source, self.stepper = model, p, source, stepper
        self.t_end, self.guard_tolerance, self.omega_limit = t_end, guard_tolerance, limit
        self.names = list(model.regimes)
        self.y = _initial_state(model, x0, regimes)
        lanes = self.y.shape[0]
        self.code = np.array([self.names.index(name) for name in regimes])
        self.base_law = innermost(source.law)
        self.t = np.zeros(lanes)
        self.h = np.full(lanes, stepper.initial_step(t_end))
        self.f: np.ndarray | None = None
        self.done = np.zeros(lanes, dtype=bool)
        self.status = np.zeros(lanes, dtype=int)
        self.steps = 0
        self.sign0 = np.sign(self.y[:, 0])
        self.omega_min = self.y[:, 0].copy()
        self.straight_time = np.full(lanes, np.nan)
        self.first_reversal = np.full(lanes, np.nan)
        self.torque_peak = np.zeros(lanes)
        self.power_peak = np.zeros(lanes)
        self.switches = np.zeros(lanes, dtype=int)
        self.guards: list[tuple[int, Guard]] = [
            (index, guard)
            for index, name in enumerate(self.names)
            for guard in model.regimes[name].guards
        ]

    def rates(self, t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dy/dt of every lane in its own regime, and the torque."""
        model = self.model
        x = _columns(y)
        torque = self.source.torque(t, y)
        u = model.controls(x, torque, t, self.base_law, self.p, NUMPY)
        present = np.flatnonzero(np.bincount(self.code, minlength=len(self.names)))
        if len(present) == 1:  # the common case: every lane in one regime
            rates = model.regimes[self.names[present[0]]].rhs(x, u, self.p, NUMPY)
            return np.column_stack(np.broadcast_arrays(*rates)), torque
        out = np.zeros_like(y)
        for index in present:
            mask = self.code == index
            rates = model.regimes[self.names[index]].rhs(x, u, self.p, NUMPY)
            out[mask] = np.column_stack(np.broadcast_arrays(*rates))[mask]
        return out, torque

    def step(self, stop_on_hub_reversal: bool) -> None:
        self.steps += 1
        live = ~self.done
        stop, resampled = self.source.advance(self.t, self.y, live)
        stop = np.minimum(stop, self.t_end)
        if self.stepper.fsal and (self.f is None or resampled):
            self.f = self.rates(self.t, self.y)[0]
        remaining = stop - self.t
        h = np.minimum(self.h, remaining)
        lands = h >= remaining * (1 - _LANDING)
        h = np.where(self.done, 0.0, np.where(lands, remaining, h))
        trial = self.stepper.step(self.rates, self.t, self.y, h, self.f)
        accept, h_next, fired = self._locate_guards(trial, trial.accept & live, h)
        diverged = ~trial.finite & live
        self._raise(diverged, _DIVERGED)
        self.done |= diverged
        self.t = np.where(accept, np.where(lands, stop, self.t + h), self.t)
        self.y = np.where(accept[:, None], trial.y, self.y)
        if self.f is not None:
            self.f = np.where(accept[:, None], trial.f, self.f)
        self.h = np.maximum(h_next, 1e-12)
        torque = trial.torque if trial.torque is not None else self.source.torque(self.t, self.y)
        self._record(accept, torque, stop_on_hub_reversal)
        self._cross(accept & (fired >= 0), fired)
        self.done |= self.t >= self.t_end

    def _locate_guards(self, trial: Trial, accept, h):
        """Reject steps that end too far past a guard (next try: the secant share of ``h``);
        ``fired``: the guard (index in ``self.guards``) each accepted step ends on, else −1."""
        h_next = trial.h_next
        fired = np.full(len(h), -1)
        x_old, x_new = _columns(self.y), _columns(trial.y)
        lane = {index: accept & (self.code == index) for index in range(len(self.names))}
        for number, (index, guard) in enumerate(self.guards):
            if not np.any(lane[index]):
                continue
            g0 = guard.function(x_old, self.p, NUMPY) * guard.direction
            g1 = guard.function(x_new, self.p, NUMPY) * guard.direction
            crossed = lane[index] & (g0 < 0) & (g1 >= 0) & (fired < 0)
            close = crossed & (g1 <= self.guard_tolerance)
            far = crossed & ~close
            theta = np.clip(g0 / (g0 - g1), 0.05, 0.999)
            h_next = np.where(far, h * theta, h_next)
            accept = accept & ~far
            fired = np.where(close, number, fired)
        return accept, h_next, fired

    def _record(self, accept, torque, stop_on_hub_reversal: bool) -> None:
        omega = self.y[:, 0]
        self.omega_min = np.where(accept, np.minimum(self.omega_min, omega), self.omega_min)
        self.torque_peak = np.maximum(self.torque_peak, np.where(accept, np.abs(torque), 0.0))
        power = np.where(accept, np.abs(torque * omega), 0.0)
        self.power_peak = np.maximum(self.power_peak, power)
        reversed_now = accept & (omega * self.sign0 <= 0) & np.isnan(self.first_reversal)
        self.first_reversal = np.where(reversed_now, self.t, self.first_reversal)
        self._raise(reversed_now, _HUB_REVERSED)
        if stop_on_hub_reversal:
            self.done |= reversed_now
        runaway = accept & (np.abs(omega) > self.omega_limit)
        self._raise(runaway, _DIVERGED)
        self.done |= runaway

    def _cross(self, crossing, fired) -> None:
        """Lanes on a guard: snap onto it, then stop with its status or switch regime."""
        switched = False
        for number in np.unique(fired[crossing]):
            index, guard = self.guards[number]
            lane = crossing & (fired == number)
            if guard.snap is not None:
                snapped = guard.snap(_columns(self.y), self.p, NUMPY)
                for i, value in enumerate(snapped):
                    self.y[lane, i] = np.broadcast_to(value, lane.shape)[lane]
            if guard.status is not None:
                self._raise(lane, STATUS_RANK[guard.status])
                self.done |= lane
                continue
            origin, target = self.model.regimes[self.names[index]], self.model.regimes[guard.target]
            if target.coiled and not origin.coiled:
                self._raise(lane, _RECOILED)
            if not target.coiled:
                first = lane & np.isnan(self.straight_time)
                self.straight_time = np.where(first, self.t, self.straight_time)
            self.code = np.where(lane, self.names.index(guard.target), self.code)
            self.switches += lane
            switched = True
        if switched and self.f is not None:
            self.f = self.rates(self.t, self.y)[0]

    def _raise(self, lanes: np.ndarray, rank: int) -> None:
        self.status = np.where(lanes, np.maximum(self.status, rank), self.status)

    def summary(self) -> LaneSummary:
        capped = ~self.done
        self._raise(capped, _DIVERGED)
        return LaneSummary(
            status=np.array(STATUSES)[self.status],
            t_reached=self.t,
            final_state=self.y,
            omega_min=self.omega_min,
            straight_time=self.straight_time,
            first_reversal=self.first_reversal,
            torque_peak=self.torque_peak,
            power_peak=self.power_peak,
            switches=self.switches,
            capped=capped,
            steps=self.steps,
        )


def _initial_state(model: HybridModel, x0, regimes: list[str]) -> np.ndarray:
    y = np.array(x0, dtype=float)
    if y.ndim != 2 or y.shape[1] != model.size:
        raise InputError("initial states", f"need lanes × {model.size} values (got {y.shape})")
    if not np.all(np.isfinite(y)):
        raise InputError("initial states", "must be finite", "check the parameters")
    if len(regimes) != len(y):
        raise InputError("initial regimes", f"need one per lane ({len(y)}, got {len(regimes)})")
    unknown = sorted(set(regimes) - set(model.regimes))
    if unknown:
        known = ", ".join(model.regimes)
        raise InputError("initial regimes", f"unknown regime {unknown[0]!r}", f"use one of {known}")
    return y
