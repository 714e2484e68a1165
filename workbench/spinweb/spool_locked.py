"""A spool deployment continued after the arms are fully out: the spools lock.

The spool-coiled simulation (Eqs. 3.32–3.35) ends when L reaches L_max ("fully deployed").
From there the spools hold the arms at L = L_max, L̇ = 0 and each arm swings about its exit
point as the straight arm of the hub-coiled model (Eq. 3.43 at full length, J = J_hub, φ → α;
tests/physics/test_spinweb_simulation.py checks that the spool model at fixed L is that model).
:func:`continue_locked` runs that straight model on to ``t_end`` under the same torque law and
joins the two runs into one spool-coiled result (regime "locked" after the lock), so that a
deployment can be judged at its t_f like a hub-coiled one.  The lock stops the pay-out at once:
its impulse acts along the arms, so H and ω carry over, and the arms' radial kinetic energy
½ a(L) L̇² is lost in it (a spool that brakes the arms over time is not modelled).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from workbench.laws import FeedbackLaw
from workbench.sim.options import SimulationOptions
from workbench.sim.result import SimulationEvent, SimulationResult
from workbench.sim.simulate import simulate

from .models import FULLY_DEPLOYED, HUB_COILED
from .parameters import ModelConstants

#: The regime name of the joined run after the spools have locked.
LOCKED = "locked"


def continue_locked(
    run: SimulationResult,
    law: FeedbackLaw,
    constants: ModelConstants,
    options: SimulationOptions,
) -> SimulationResult:
    """``run`` (spool-coiled) joined with its locked continuation to ``options.t_end``; a run
    that ended otherwise than fully deployed (or already at ``t_end``) is returned as it is."""
    if deployment_time(run) != run.t_reached or run.t_reached >= options.t_end * (1 - 1e-12):
        return run
    x0 = [float(run.states[name][-1]) for name in ("omega", "phi", "phi_dot")]
    tail_options = options.model_copy(update={"t_start": run.t_reached})
    tail = simulate(HUB_COILED, constants, law, x0, "straight", tail_options)
    ones = np.ones_like(tail.t)
    states = {
        "omega": tail.omega,
        "phi": tail.states["alpha"],
        "phi_dot": tail.states["alpha_dot"],
        "L": float(run.states["L"][-1]) * ones,
        "L_dot": 0.0 * ones,
    }
    lock = SimulationEvent(run.t_reached, "regime", LOCKED, "spool -> locked (arms at L_max)")
    events = [*run.events, lock, *(e for e in tail.events if e.kind != "regime")]

    def joined(head: np.ndarray, rest: np.ndarray, offset: float | None = None) -> np.ndarray:
        return np.concatenate([head, rest if offset is None else rest + offset])

    return dataclasses.replace(
        run,
        status=tail.status,
        message=f"{run.message}; spools locked at t = {run.t_reached:.6g} s; {tail.message}",
        t=joined(run.t, tail.t),
        states={name: joined(run.states[name], states[name]) for name in run.states},
        torque=joined(run.torque, tail.torque),
        length=joined(run.length, tail.length),
        tension=joined(run.tension, tail.tension),
        angular_momentum=joined(run.angular_momentum, tail.angular_momentum),
        energy=joined(run.energy, tail.energy),
        torque_impulse=joined(run.torque_impulse, tail.torque_impulse, run.torque_impulse[-1]),
        torque_work=joined(run.torque_work, tail.torque_work, run.torque_work[-1]),
        regime=joined(run.regime, np.full(tail.t.shape, LOCKED, dtype=run.regime.dtype)),
        events=events,
    )


def deployment_time(run: SimulationResult) -> float:
    """When the spool arms were fully out (the run's "fully deployed" stop); inf if never."""
    times = [e.t for e in run.events if e.kind == "stop" and e.detail == FULLY_DEPLOYED]
    return times[0] if times else float("inf")
