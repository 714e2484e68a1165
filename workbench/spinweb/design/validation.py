"""Validation of a law on the analytical model: closed loop vs the optimum.

The law runs from the reference's start to t_f + ``tail_time``; the deployment metrics are
taken up to t_f, the residual arm oscillation over the tail after the torque ends (from t_f
when the torque has not ended by then): its amplitude max|α| and whether it decays (the later
half of the tail at most 90 % of the earlier half, or below 1e-6 rad).  Without damping the
straight arms and the hub behave like a harmonic oscillator once the torque ends (thesis
§4.1, paper 2), so a law that stops pushing before α = α̇ = 0 leaves an oscillation that
does not decay.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.laws import FeedbackLaw
from workbench.sim.result import SimulationResult

from .closed_loop import closed_loop_run
from .reference import ReferenceTrajectory

#: Share of the peak torque below which the torque counts as ended.
TORQUE_END_SHARE = 0.01


@dataclass
class ValidationReport:
    """Metrics of one closed-loop run (``.metrics``: name -> float) and the run itself."""

    status: str
    message: str
    metrics: dict[str, float]
    run: SimulationResult

    @property
    def hub_reversed(self) -> bool:
        return bool(self.metrics["hub_reversal"])

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame([self.metrics])


def _distinct(t: np.ndarray) -> np.ndarray:
    return np.concatenate([[True], np.diff(t) > 0])


def _tail_oscillation(t: np.ndarray, angle: np.ndarray, start: float) -> tuple[float, bool]:
    tail = t >= start
    if np.count_nonzero(tail) < 4:
        return float("nan"), False
    t_tail, a_tail = t[tail], np.abs(angle[tail])
    middle = 0.5 * (t_tail[0] + t_tail[-1])
    early, late = a_tail[t_tail <= middle].max(), a_tail[t_tail > middle].max()
    decays = bool(late <= 0.9 * early or max(early, late) < 1e-6)
    return float(max(early, late)), decays


def validate(
    law: FeedbackLaw, reference: ReferenceTrajectory, tail_time: float | None = None
) -> ValidationReport:
    """Closed-loop metrics of ``law`` against ``reference`` (tail default: half the span)."""
    span = reference.final_time - reference.t[0]
    tail_time = 0.5 * span if tail_time is None else tail_time
    run = closed_loop_run(law, reference, t_end=reference.final_time + tail_time)
    keep = _distinct(run.t)
    t, torque, omega = run.t[keep], run.torque[keep], run.omega[keep]
    angle_name = "alpha" if "alpha" in run.states else "phi"
    angle = run.states[angle_name][keep]
    angle_rate = run.states[f"{angle_name}_dot"][keep]
    tf = reference.final_time
    during = t <= tf
    peak = float(np.max(np.abs(torque[during])))
    effort = float(np.trapezoid(torque[during] ** 2, t[during]))
    pushing = t[np.abs(torque) > TORQUE_END_SHARE * peak]
    torque_end = float(pushing[-1]) if pushing.size else float(t[0])
    ended_in_tail = tf < torque_end < t[-1] - 0.25 * tail_time
    amplitude, decays = _tail_oscillation(t, angle, torque_end if ended_in_tail else tf)
    rms = np.sqrt(np.mean((np.interp(reference.t, t, omega) - reference.omega) ** 2))
    reversed_ = bool(run.event_times("hub_reversed")) or bool(np.min(omega[during]) <= 0)

    def at_tf(values: np.ndarray) -> float:
        return float(np.interp(tf, t, values))

    metrics = {
        "omega_min": float(np.min(omega[during])),
        "hub_reversal": float(reversed_),
        "torque_peak": peak,
        "torque_rate_peak": float(np.max(np.abs(np.diff(torque[during]) / np.diff(t[during])))),
        "torque_squared_integral": effort,
        "torque_squared_ratio": effort / max(reference.torque_squared_integral, 1e-300),
        "energy_supplied": float(np.trapezoid((torque * omega)[during], t[during])),
        "straight_time": float(run.straight_time) if run.straight_time is not None else np.nan,
        "final_omega_error": at_tf(omega) - float(reference.omega[-1]),
        "final_alpha": at_tf(angle),
        "final_alpha_dot": at_tf(angle_rate),
        "omega_rms_error": float(rms),
        "torque_end_time": torque_end if torque_end < t[-1] else np.nan,
        "residual_alpha_amplitude": amplitude,
        "residual_decays": float(decays),
    }
    return ValidationReport(run.status, run.message, metrics, run)
