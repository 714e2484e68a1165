"""Forward simulation of a hybrid model under a feedback law: scipy ``solve_ivp`` with events.

The active regime is integrated until one of its guards fires (regime switch or terminal
status), the hub rate crosses zero (recorded; terminal on request), the arms enter or leave the
deployed band, or a watchdog trips (step cap, wall time, non-finite or runaway state: status
"diverged" with the time reached).  With a delayed law the run advances in chunks no longer than
the shortest delay (method of steps), so every delayed value lies in finished segments.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from workbench.errors import InputError
from workbench.laws import FeedbackLaw, innermost
from workbench.mathns import NUMPY, MathNamespace

from .hybrid import Guard, HybridModel, Regime
from .options import SimulationOptions
from .result import SimulationEvent, SimulationResult
from .scalar_math import SCALAR
from .status import STATUS_RANK
from .torque_chain import History, TorqueChain

_NUMERIC_ERRORS = (ArithmeticError, ValueError)


@dataclass
class _Watch:
    """Counters shared by the right-hand side and the watchdog event."""

    options: SimulationOptions
    started: float = field(default_factory=time.perf_counter)
    evaluations: int = 0
    last_t: float = 0.0
    reason: str = ""
    trip_time: float | None = None

    def tripped(self, y: np.ndarray) -> bool:
        if self.evaluations > self.options.max_rhs_evaluations:
            self.reason = f"cap of {self.options.max_rhs_evaluations} model evaluations reached"
        elif time.perf_counter() - self.started > self.options.max_wall_seconds:
            self.reason = f"wall-time cap of {self.options.max_wall_seconds:g} s reached"
        elif not np.all(np.isfinite(y)):
            self.reason = "state became non-finite"
        elif abs(y[0]) > self.options.omega_limit:
            self.reason = f"|omega| exceeded {self.options.omega_limit:g} rad/s"
        return bool(self.reason)


@dataclass
class _Segment:
    regime: str
    t: np.ndarray
    y: np.ndarray


def _event(function, terminal: bool, direction: int):
    function.terminal = terminal
    function.direction = direction
    return function


class _Run:
    """One simulation: the loop over solver segments and the bookkeeping of events."""

    def __init__(self, model, p, law, x0, regime, options, namespace=SCALAR):
        self.model: HybridModel = model
        self.p = p
        self.law: FeedbackLaw = law
        self.base_law = innermost(law)
        self.options: SimulationOptions = options
        self.n = model.size
        self.chain = TorqueChain(law, self.n)
        self.t = options.t_start
        self.y = self.chain.initial_state(self.t, np.asarray(x0, dtype=float), extra=2)
        self.history = History(self.t, self.y.copy())
        self.regime = regime
        self.watch = _Watch(options)
        self.segments: list[_Segment] = []
        self.events: list[SimulationEvent] = []
        self.switches = 0
        self.inside_band_since: float | None = None
        self.status = "ok"
        self.notes: list[str] = []
        self.stop = False
        self.m = namespace

    # -- right-hand side ------------------------------------------------------------------------
    def _rhs(self, regime: Regime):
        model, p, law, chain, n = self.model, self.p, self.law, self.chain, self.n
        watch, base, history, mm = self.watch, self.base_law, self.history, self.m
        controls, rhs = model.controls, regime.rhs

        def fun(t, y):
            watch.evaluations += 1
            watch.last_t = t
            x = y[:n].tolist()  # Python floats: several times faster arithmetic than NumPy scalars
            torque = chain.torque(t, y, history) if chain.has_memory else law.torque(x[0], t)
            dx = rhs(x, controls(x, torque, t, base, p, mm), p, mm)
            if chain.has_memory:
                dx = [*dx, *chain.limiter_rates(t, y, history)]
            return [*dx, torque, torque * x[0]]

        return fun

    # -- events -----------------------------------------------------------------------------------
    def _events(self, regime: Regime) -> list:
        n, p, options = self.n, self.p, self.options
        events = [
            _event(
                lambda t, y, g=guard: g.function(y[:n].tolist(), p, self.m), True, guard.direction
            )
            for guard in regime.guards
        ]
        events.append(_event(lambda t, y: y[0], options.stop_on_hub_reversal, 0))
        events.append(_event(lambda t, y: self._watchdog(t, y), True, -1))
        if options.stops_when_deployed:
            direction = 1 if self.inside_band_since is not None else -1
            events.append(_event(lambda t, y: self._band_value(y), True, direction))
        return events

    def _watchdog(self, t: float, y: np.ndarray) -> float:
        """t_trip − t: positive until a cap trips at the end of an accepted step, then a root
        just before that step's end, or exactly at the segment's start when it trips there
        (monotone in t, so the event locator can bracket it)."""
        watch = self.watch
        if watch.trip_time is None and watch.tripped(y):
            watch.trip_time = t - 1e-9 * abs(t - self.t)
        return (math.inf if watch.trip_time is None else watch.trip_time) - t

    def _log(self, t: float, kind: str, detail: str = "") -> None:
        self.events.append(SimulationEvent(float(t), kind, self.regime, detail))

    # -- main loop --------------------------------------------------------------------------------
    def _band_value(self, y: np.ndarray) -> float:
        """max(|α|/tol_α, |α̇|/tol_α̇) − 1: negative inside the deployed band."""
        options = self.options
        angle, rate = y[self.model.angle_index], y[self.model.angle_rate_index]
        return (
            max(
                abs(angle) / options.deployed_alpha_tolerance,
                abs(rate) / options.deployed_alpha_rate_tolerance,
            )
            - 1.0
        )

    def run(self) -> None:
        options = self.options
        if options.stops_when_deployed and self._band_value(self.y) < 0:
            self.inside_band_since = self.t
        while not self.stop and self.t < options.t_end:
            regime = self.model.regimes[self.regime]
            t_stop = min(options.t_end, self.t + self.chain.shortest_delay)
            if self.inside_band_since is not None:
                t_stop = min(t_stop, self.inside_band_since + options.deployed_hold_time)
            events = self._events(regime)
            try:
                with np.errstate(all="ignore"):
                    solution = solve_ivp(
                        self._rhs(regime),
                        (self.t, t_stop),
                        self.y,
                        method=options.method,
                        rtol=options.rtol,
                        atol=options.atol,
                        max_step=options.max_step,
                        events=events,
                        dense_output=bool(self.chain.delays),
                    )
            except _NUMERIC_ERRORS as error:
                self._diverge(self.watch.last_t, f"numerical error: {error}")
                return
            self.segments.append(_Segment(self.regime, solution.t, solution.y))
            self.history.add(self.t, solution.sol)
            self._record_reversals(solution.t_events[len(regime.guards)])
            self.t, self.y = float(solution.t[-1]), solution.y[:, -1].copy()
            if solution.status == -1:
                self._diverge(self.t, solution.message)
                return
            if solution.status == 1:
                self._handle_terminal(regime, solution)
            elif self.inside_band_since is not None and self.t >= (
                self.inside_band_since + options.deployed_hold_time
            ):
                self._log(self.t, "deployed", "arms held inside the deployed band")
                self.notes.append(f"deployed at t = {self.t:.6g} s")
                self.stop = True

    def _raise_status(self, status: str) -> None:
        """Keep the most severe status: diverged > hub_reversed > recoiled > ok."""
        if STATUS_RANK[status] > STATUS_RANK[self.status]:
            self.status = status

    def _record_reversals(self, times: np.ndarray) -> None:
        for t in times:
            self._log(t, "hub_reversed", "omega crossed zero")
            self._raise_status("hub_reversed")
        if len(times) and self.options.stop_on_hub_reversal:
            self.stop = True

    def _fired(self, solution, index: int) -> bool:
        times = solution.t_events[index]
        return len(times) > 0 and times[-1] == solution.t[-1]

    def _handle_terminal(self, regime: Regime, solution) -> None:
        n_guards = len(regime.guards)
        for index, guard in enumerate(regime.guards):
            if self._fired(solution, index):
                self._cross(guard)
                return
        if self._fired(solution, n_guards + 1):
            self._diverge(self.t, self.watch.reason)
            return
        if self.options.stops_when_deployed and self._fired(solution, n_guards + 2):
            entering = self.inside_band_since is None
            self.inside_band_since = self.t if entering else None
            self._log(self.t, "band", "entered deployed band" if entering else "left band")

    def _cross(self, guard: Guard) -> None:
        x = self.y[: self.n]
        if guard.snap is not None:
            self.y[: self.n] = guard.snap(x, self.p, NUMPY)
        if guard.status is not None:
            self._log(self.t, "stop", guard.name)
            self.notes.append(f"{guard.name} at t = {self.t:.6g} s")
            self._raise_status(guard.status)
            self.stop = True
            return
        came_from = self.model.regimes[self.regime]
        self.regime = guard.target
        target = self.model.regimes[guard.target]
        self._log(self.t, "regime", f"{came_from.name} -> {target.name}")
        self.switches += 1
        if target.coiled and not came_from.coiled:
            self._raise_status("recoiled")
            if self.options.stop_on_recoil:
                self.stop = True
        if not target.coiled and self.options.stop_when_straight:
            self.notes.append(f"arms straight at t = {self.t:.6g} s")
            self.stop = True
        if self.switches > self.options.max_events:
            self._diverge(self.t, f"more than {self.options.max_events} regime switches")

    def _diverge(self, t: float, reason: str) -> None:
        self._raise_status("diverged")
        self.notes.append(f"diverged at t = {t:.6g} s: {reason}")
        self._log(t, "stop", f"diverged: {reason}")
        self.stop = True

    # -- result ---------------------------------------------------------------------------------
    def result(self) -> SimulationResult:
        n = self.n
        if self.segments and self.segments[-1].regime != self.regime:
            # stopped right at a switch: show the final state in its new regime
            self.segments.append(_Segment(self.regime, np.array([self.t]), self.y[:, None]))
        columns = {key: [] for key in ("t", "y", "torque", "length", "tension", "H", "E", "reg")}
        for segment in self.segments:
            regime = self.model.regimes[segment.regime]
            y = segment.y
            x = y[:n]
            with np.errstate(all="ignore"):
                torque = np.broadcast_to(
                    self.chain.torque(segment.t, y, self.history), segment.t.shape
                )
                u = self.model.controls(x, torque, segment.t, self.base_law, self.p, NUMPY)
                outputs = regime.outputs(x, u, self.p, NUMPY)
            columns["t"].append(segment.t)
            columns["y"].append(y)
            columns["torque"].append(np.asarray(torque, dtype=float))
            for key in ("length", "tension", "H", "E"):
                columns[key].append(np.broadcast_to(outputs[key], segment.t.shape))
            columns["reg"].append(np.full(segment.t.shape, segment.regime, dtype=object))
        joined = {
            key: np.concatenate(value, axis=-1) if value else np.empty((0,))
            for key, value in columns.items()
        }
        y = joined["y"] if self.segments else np.empty((n + 2, 0))
        return SimulationResult(
            status=self.status,
            message=self._message(),
            model=self.model.name,
            law=self.law.name,
            t=joined["t"],
            states={name: y[i] for i, name in enumerate(self.model.state_names)},
            torque=joined["torque"],
            length=joined["length"],
            tension=joined["tension"],
            angular_momentum=joined["H"],
            energy=joined["E"],
            torque_impulse=y[-2],
            torque_work=y[-1],
            regime=joined["reg"],
            events=self.events,
            law_parameters=self.law.parameters(),
        )

    def _message(self) -> str:
        parts = list(self.notes)
        if not self.stop:
            parts.append(f"ran to t = {self.t:.6g} s")
        switches = sum(e.kind == "regime" for e in self.events)
        parts.append(f"{switches} regime switches")
        reversals = [e.t for e in self.events if e.kind == "hub_reversed"]
        if reversals:
            parts.append(f"hub reversed first at t = {reversals[0]:.6g} s")
        return "; ".join(parts)


def simulate(
    model: HybridModel,
    p: Any,
    law: FeedbackLaw,
    x0: Any,
    regime: str,
    options: SimulationOptions | None = None,
    namespace: MathNamespace = SCALAR,
) -> SimulationResult:
    """Integrate ``model`` with constants ``p`` from ``x0`` in ``regime`` under ``law``.

    ``namespace`` evaluates the right-hand side once per solver call (Python floats by default;
    :data:`~workbench.mathns.NUMPY` works too, slower).  Never raises on a numerical failure: a
    blow-up or a tripped cap is status "diverged".
    """
    options = options or SimulationOptions()
    model.check_law(law)
    if regime not in model.regimes:
        known = ", ".join(model.regimes)
        raise InputError("initial regime", f"unknown regime {regime!r}", f"use one of {known}")
    if not np.all(np.isfinite(np.asarray(x0, dtype=float))):
        raise InputError("initial state", "must be finite", "check the parameters")
    run = _Run(model, p, law, x0, regime, options, namespace)
    run.run()
    return run.result()
