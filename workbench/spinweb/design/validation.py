"""Validation of a law on the analytical model: closed loop vs the optimum.

The law runs from the reference's start to t_f + ``tail_time``; the deployment metrics are
taken up to t_f, the residual arm oscillation over the tail after the torque ends (from t_f
when the torque has not ended by then): its amplitude max|α| and whether it decays (the later
half of the tail at most 90 % of the earlier half, or below 1e-6 rad).  Without damping the
straight arms and the hub behave like a harmonic oscillator once the torque ends (thesis
§4.1, paper 2), so a law that stops pushing before α = α̇ = 0 leaves an oscillation that
does not decay.

The verdict judges the closed loop over [t₀, t_f] with the case's design requirements
(:func:`workbench.spinweb.requirements.evaluate`): the report passes only when every requirement
passes and the simulation ran to its end.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import pandas as pd

from workbench.laws import FeedbackLaw
from workbench.results import StatusResult, summary_of
from workbench.sim.result import SimulationResult
from workbench.spinweb.requirements import (
    Requirements,
    Verdict,
    Verdicts,
    case_requirements,
    evaluate,
    resolve,
    trajectory_of_simulation,
)

from .closed_loop import closed_loop_run
from .reference import ReferenceTrajectory

#: Share of the peak torque below which the torque counts as ended.
TORQUE_END_SHARE = 0.01


@dataclass
class ValidationReport(StatusResult):
    """Metrics of one closed-loop run (``.metrics``: name -> float), its verdicts and the run.

    ``status`` is the verdict: "pass" or "fail"."""

    status: Verdict
    message: str
    metrics: dict[str, float]
    run: SimulationResult
    verdicts: Verdicts

    success_status: ClassVar[str] = "pass"

    @property
    def hub_reversed(self) -> bool:
        return bool(self.metrics["hub_reversal"])

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame([self.metrics])

    def summary(self) -> dict[str, Any]:
        return {**summary_of(self, "metrics"), "verdicts": self.verdicts.summary()}


def requirements_until(case: Mapping[str, Any], end: float) -> Requirements:
    """The case's requirements judged up to ``end`` (a run's own end, e.g. a simulated
    reference or an FE run), unless its ``[requirements]`` table sets ``final_time`` itself."""
    requirements = case_requirements(case)
    if (case.get("requirements") or {}).get("final_time") is not None:
        return requirements
    return dataclasses.replace(requirements, final_time=float(end))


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


def _verdict(run: SimulationResult, verdicts: Verdicts) -> tuple[Verdict, str]:
    """Pass when every requirement passes and the run ended normally (status "ok": not
    diverged, re-coiled or hub reversed)."""
    if run.status != "ok":
        return "fail", f"the simulation ended {run.status} ({run.message}); {verdicts.message}"
    return verdicts.status, verdicts.message


def validate(
    law: FeedbackLaw,
    reference: ReferenceTrajectory,
    requirements: Requirements | None = None,
    tail_time: float | None = None,
) -> ValidationReport:
    """Closed-loop metrics and verdicts of ``law`` against ``reference`` (tail default: half
    the span; requirements default: those of the reference's web)."""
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
    requirements = requirements or resolve(None, reference.parameters)
    verdicts = evaluate(trajectory_of_simulation(run), requirements)
    status, message = _verdict(run, verdicts)
    return ValidationReport(status, message, metrics, run, verdicts)
