"""Design aid: a recommended M̂ with a stated safety margin.

From the M̂-scale margin curve of a robustness run: a grid scale is robust when its success
rate has a 95 % Wilson lower bound ≥ ``target`` (the robust run's own pass criterion,
:data:`~workbench.spinweb.design.robustness.TARGET_PROBABILITY` by default); s_min is the
smallest robust scale and s_max the end of the run of robust scales above it.  The
recommendation is M̂ = min(s_min (1 + margin), s_max) · M̂_fit, the margin ``safety_margin``
being cut (and said so) where s_max comes first.
Each grid scale is also run on the nominal web with the event simulator (torque peak, ω_min,
residual arm oscillation), and the first failing scale above s_max shows what a too large M̂
does (thesis §5.1: "a too high M̂ also gives rise to oscillations").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.laws import FeedbackLaw
from workbench.results import AdviceStatus, TableResult, summary_of

from .reference import ReferenceTrajectory
from .robustness import TARGET_PROBABILITY, RobustnessReport
from .validation import validate


@dataclass
class DesignAdvice(TableResult):
    """The recommendation and the per-scale table behind it."""

    status: AdviceStatus
    message: str
    torque_max_fit: float
    torque_max_recommended: float | None
    least_robust_scale: float | None
    safety_margin: float
    target: float
    table: pd.DataFrame

    def summary(self) -> dict:
        names = ("torque_max_fit", "torque_max_recommended", "least_robust_scale", "safety_margin")
        scales = self.table.to_dict(orient="records")
        return {**summary_of(self, *names, "target"), "scales": scales}


def recommend_torque(
    law: FeedbackLaw,
    reference: ReferenceTrajectory,
    report: RobustnessReport,
    target: float = TARGET_PROBABILITY,
    safety_margin: float = 0.25,
) -> DesignAdvice:
    """Recommend M̂ for ``law`` (its ``torque_max`` is M̂_fit) from ``report``'s scale curve."""
    rows = []
    for point in report.margins["scale"]:
        scale = point["scale"]
        scaled = dataclasses.replace(law, torque_max=law.torque_max * scale)
        nominal = validate(scaled, reference).metrics
        rows.append(
            {
                "scale": scale,
                "torque_max": law.torque_max * scale,
                "success_rate": point["success_rate"],
                "ci95_low": point["ci95_low"],
                "reversal_rate": point["reversal_rate"],
                "nominal_torque_peak": nominal["torque_peak"],
                "nominal_omega_min": nominal["omega_min"],
                "nominal_final_alpha": nominal["final_alpha"],
                "nominal_residual_alpha_amplitude": nominal["residual_alpha_amplitude"],
                "nominal_torque_squared_ratio": nominal["torque_squared_ratio"],
            }
        )
    table = pd.DataFrame(rows).sort_values("scale", ignore_index=True)
    robust = (table["ci95_low"] >= target).to_numpy()
    if not robust.any():
        return DesignAdvice(
            "no_robust_scale",
            f"no M̂ scale on the grid reaches a success lower bound of {target:g}; widen the "
            "scale grid, add margin samples or relax the tolerances",
            law.torque_max, None, None, safety_margin, target, table,
        )  # fmt: skip
    first = int(np.argmax(robust))
    last = first
    while last + 1 < len(table) and robust[last + 1]:
        last += 1
    least, most = float(table["scale"][first]), float(table["scale"][last])
    scale = min(least * (1 + safety_margin), most)
    recommended = law.torque_max * scale
    message = (
        f"recommended M̂ = {recommended:.6g} N m = {scale:g} x M̂_fit: the least robust scale "
        f"{least:g} (success lower bound >= {target:g}) times {scale / least:.3g}"
    )
    if scale < least * (1 + safety_margin):
        message += f" (the {safety_margin:g} margin is cut: scales above {most:g} fail)"
    if last + 1 < len(table):
        message += "; " + _too_large(table.iloc[last + 1], table.iloc[first])
    return DesignAdvice(
        "ok", message, law.torque_max, recommended, least, safety_margin, target, table
    )


def _too_large(row: pd.Series, base: pd.Series) -> str:
    return (
        f"too large: at {row['scale']:g} x M̂_fit the success rate falls to "
        f"{row['success_rate']:.3f} (hub reversal {row['reversal_rate']:.3f}), the nominal torque "
        f"peak is {row['nominal_torque_peak']:.4g} N m (vs {base['nominal_torque_peak']:.4g}) "
        f"and the nominal residual arm oscillation {row['nominal_residual_alpha_amplitude']:.3g} "
        f"rad (vs {base['nominal_residual_alpha_amplitude']:.3g})"
    )
