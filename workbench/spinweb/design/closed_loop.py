"""Mode (b): choose the law parameters so the simulated closed loop follows the reference.

Cost (residuals r, J = Σ r²), on N uniform times t_i of the reference span T:

    J = w_ω (1/N) Σ ((ω(t_i) − ω*(t_i)) / max|ω*|)²            hub rate tracking (∫(ω−ω*)²)
      + w_T Σ_s ((x_s(T) − x*_s(T)) / scale_s)²                 terminal error of every state
      + w_M (∫M² dt / ∫M*² dt − 1)²                             torque effort ∫M² vs optimum
      + w_C (1/N) Σ (max(0, ω_floor − ω(t_i)) / max|ω*|)²        ω ≥ ω_min kept (path bound)

with ω_floor = min(ω_min, min ω*), so the reference itself pays no penalty
(spool runs also track the uncoiled length L / L_max).  The simulation starts from the
reference's first sample.  scipy ``least_squares`` starts from the mode-(a) parameters, or
from the family's nominal start when that has the lower J, and the best point seen is
returned, so the result is never worse than its start by J.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from workbench.sim.options import SimulationOptions
from workbench.sim.result import SimulationResult
from workbench.sim.simulate import simulate
from workbench.spinweb.models import MODELS
from workbench.spinweb.spool_locked import continue_locked

from .families import LawFamily
from .least_squares import minimise
from .reference import ReferenceTrajectory
from .result import FitResult, fit_result


class ClosedLoopOptions(BaseModel):
    """Weights of the mode-(b) cost and the simulation accuracy."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    tracking_weight: float = Field(1.0, ge=0, description="w_ω")
    terminal_weight: float = Field(1.0, ge=0, description="w_T")
    torque_weight: float = Field(0.1, ge=0, description="w_M")
    floor_weight: float = Field(1e4, ge=0, description="w_C")
    samples: int = Field(400, ge=10, description="N tracking times")
    rtol: float = Field(1e-9, gt=0, lt=1)
    max_evaluations: int = Field(60, ge=1, description="optimiser iterations cap")


def start_state(reference: ReferenceTrajectory) -> tuple[list[float], str]:
    """(x0, regime) of the reference's first sample."""
    x0 = [float(values[0]) for values in reference.states.values()]
    if reference.model == "spool-coiled":
        return x0, "spool"
    alpha = x0[1]
    if alpha < -math.pi / 2:
        return x0, "coiled_clockwise"
    return x0, "straight" if alpha <= math.pi / 2 else "coiled_counterclockwise"


def closed_loop_run(
    law,
    reference: ReferenceTrajectory,
    t_end: float | None = None,
    rtol: float = 1e-9,
    max_step: float | None = None,
    locked: bool = False,
) -> SimulationResult:
    """Simulate ``law`` on the reference's model and web from its first sample to ``t_end``
    (``max_step`` default: a 500th of the reference's span).  ``locked``: a spool run that is
    fully deployed before ``t_end`` goes on with the spools locked (:mod:`~workbench.spinweb.
    spool_locked`)."""
    x0, regime = start_state(reference)
    t_end = reference.final_time if t_end is None else t_end
    options = SimulationOptions(
        t_start=float(reference.t[0]),
        t_end=t_end,
        rtol=rtol,
        atol=rtol,
        max_step=max_step or (reference.final_time - reference.t[0]) / 500,
        max_wall_seconds=30.0,
    )
    model, constants = MODELS[reference.model], reference.parameters.constants()
    run = simulate(model, constants, law, x0, regime, options)
    return continue_locked(run, law, constants, options) if locked else run


def closed_loop_residuals(
    family: LawFamily, reference: ReferenceTrajectory, options: ClosedLoopOptions
):
    """θ -> residual vector of the mode-(b) cost."""
    times = np.linspace(reference.t[0], reference.final_time, options.samples)
    target = reference.at(times)
    tracked = ["omega", "L"] if reference.model == "spool-coiled" else ["omega"]
    track_scale = {
        "omega": max(float(np.max(np.abs(reference.omega))), 1e-12),
        "L": reference.parameters.max_length_value,
    }
    final = {name: values[-1] for name, values in reference.states.items()}
    final_scale = {
        name: max(float(np.max(np.abs(values))), 1e-12) for name, values in reference.states.items()
    }
    effort = max(reference.torque_squared_integral, 1e-12)
    w_track = math.sqrt(options.tracking_weight / options.samples)
    w_final, w_torque = math.sqrt(options.terminal_weight), math.sqrt(options.torque_weight)
    w_floor = math.sqrt(options.floor_weight / options.samples)
    floor = min(reference.parameters.omega_min, float(np.min(reference.omega)))

    def residuals(theta: np.ndarray) -> np.ndarray:
        run = closed_loop_run(family.build(theta, reference), reference, rtol=options.rtol)
        t = run.t
        keep = np.concatenate([[True], np.diff(t) > 0])
        parts = []
        for name in tracked:
            simulated = np.interp(times, t[keep], run.states[name][keep])
            parts.append(w_track * (simulated - target[name]) / track_scale[name])
            if name == "omega":
                below = np.maximum(0.0, floor - simulated)
                parts.append(w_floor * below / track_scale[name])
        # a run may end early only by a successful stop (spool arms fully deployed): its final
        # state is then held; any other early end (diverged, re-coiled) pays a fixed penalty
        reached = run.status == "ok" or run.t_reached >= reference.final_time * (1 - 1e-12)
        ends = [
            (run.states[name][-1] - final[name]) / final_scale[name] if reached else 1e3
            for name in reference.states
        ]
        parts.append(w_final * np.asarray(ends))
        used = float(np.trapezoid(run.torque**2, t))
        parts.append([w_torque * (used / effort - 1.0)])
        return np.concatenate(parts)

    return residuals


def fit_closed_loop(
    family: LawFamily,
    reference: ReferenceTrajectory,
    start: Sequence[float],
    options: ClosedLoopOptions | None = None,
) -> FitResult:
    """Mode (b) fit from ``start`` (normally the mode-(a) parameters)."""
    options = options or ClosedLoopOptions()
    residuals = closed_loop_residuals(family, reference, options)
    nominal = np.asarray(family.start(reference), dtype=float)
    if _cost(residuals, nominal) < _cost(residuals, np.asarray(start, dtype=float)):
        start = nominal
    found = minimise(
        residuals,
        start,
        family.lower,
        family.upper,
        max_evaluations=options.max_evaluations,
        diff_step=1e-5,
        tolerance=1e-10,
    )
    return fit_result(family, reference, "closed-loop", start, found, residuals)


def _cost(residuals, theta: np.ndarray) -> float:
    r = residuals(theta)
    return float(r @ r) if np.all(np.isfinite(r)) else math.inf
