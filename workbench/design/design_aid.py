"""Design aid (issue 5, item 4): a recommended M̂ with a stated safety margin.

From the M̂-scale margin curve of a robustness run: the least robust scale s_min is the smallest
grid scale whose success rate has a 95 % Wilson lower bound ≥ ``target``; the recommendation is
M̂ = s_min · (1 + ``safety_margin``) · M̂_fit.  Each grid scale is also run once on the nominal
web with the event simulator, to show what a too large M̂ does: the torque peak and the
residual arm oscillation after the deployment grow (thesis §5.1: "a too high M̂ also gives
rise to oscillations").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.laws import FeedbackLaw

from .reference import ReferenceTrajectory
from .robustness import RobustnessReport
from .validation import validate


@dataclass
class DesignAdvice:
    """The recommendation and the per-scale table behind it."""

    status: str
    message: str
    torque_max_fit: float
    torque_max_recommended: float | None
    least_robust_scale: float | None
    safety_margin: float
    target: float
    table: pd.DataFrame

    def to_dataframe(self) -> pd.DataFrame:
        return self.table

    def summary(self) -> dict:
        return {
            "status": self.status,
            "message": self.message,
            "torque_max_fit": self.torque_max_fit,
            "torque_max_recommended": self.torque_max_recommended,
            "least_robust_scale": self.least_robust_scale,
            "safety_margin": self.safety_margin,
            "target": self.target,
            "scales": self.table.to_dict(orient="records"),
        }


def recommend_torque(
    law: FeedbackLaw,
    reference: ReferenceTrajectory,
    report: RobustnessReport,
    target: float = 0.9,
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
                "nominal_torque_peak": nominal["torque_peak"],
                "nominal_omega_min": nominal["omega_min"],
                "nominal_final_alpha": nominal["final_alpha"],
                "nominal_residual_alpha_amplitude": nominal["residual_alpha_amplitude"],
                "nominal_torque_squared_ratio": nominal["torque_squared_ratio"],
            }
        )
    table = pd.DataFrame(rows)
    robust = table[table["ci95_low"] >= target]
    if robust.empty:
        return DesignAdvice(
            "no_robust_scale",
            f"no M̂ scale on the grid reaches a success lower bound of {target:g}; widen the "
            "scale grid or relax the tolerances",
            law.torque_max,
            None,
            None,
            safety_margin,
            target,
            table,
        )
    least = float(robust["scale"].min())
    recommended = law.torque_max * least * (1 + safety_margin)
    message = (
        f"recommended M̂ = {recommended:.6g} N m: {1 + safety_margin:g} x the least robust "
        f"M̂ {law.torque_max * least:.6g} N m (success lower bound >= {target:g}); "
        + _too_large(table, least)
    )
    return DesignAdvice(
        "ok", message, law.torque_max, recommended, least, safety_margin, target, table
    )


def _too_large(table: pd.DataFrame, least: float) -> str:
    base = table.loc[table["scale"] == least].iloc[0]
    top = table.iloc[int(np.argmax(table["scale"].to_numpy()))]
    return (
        f"at {top['scale']:g} x M̂_fit the nominal torque peak is {top['nominal_torque_peak']:.4g} "
        f"N m (vs {base['nominal_torque_peak']:.4g}), the residual arm oscillation "
        f"{top['nominal_residual_alpha_amplitude']:.3g} rad (vs "
        f"{base['nominal_residual_alpha_amplitude']:.3g}) and the success rate "
        f"{top['success_rate']:.3f}"
    )
