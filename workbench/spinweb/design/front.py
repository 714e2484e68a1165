"""The trade-off front of a law family: least effort against moved requirements.

Each point is a design (:mod:`.designer`) with one requirement moved and the others as the case
states them: ω_min shifted by a share of itself, or the final-rate tolerance widened or
narrowed.  It answers what a margin on ω_min, or a tighter final rate, costs in ∫M² dt / J*.
"""

from __future__ import annotations

import dataclasses

import pandas as pd

from workbench.spinweb.requirements import Requirements

from .designer import DesignOptions, Progress, make_designer, tell
from .reference import ReferenceTrajectory

#: Trade-off front levels: the ω_min requirement moved by these shares of ω_min, and the
#: relative final-rate tolerance |ω(t_f) − ω_f| / ω_f.
OMEGA_MIN_SHIFTS = (-0.2, -0.1, 0.0, 0.1, 0.2, 0.3)
FINAL_OMEGA_TOLERANCES = (0.002, 0.005, 0.01, 0.02, 0.05)


def trade_off_front(
    law: str,
    reference: ReferenceTrajectory,
    req: Requirements,
    options: DesignOptions | None = None,
    progress: Progress = None,
) -> pd.DataFrame:
    """The least ∫M²/J* of the family against the ω_min margin and the ω_f error.

    Each point is a design with one requirement moved (the others as given), started from its
    neighbour's solution.  Columns: law, requirement, level (ω_min − the case's ω_min [rad/s],
    or the final-rate tolerance), effort_ratio, status (of that point's own requirements).
    """
    options = (options or DesignOptions()).model_copy(update={"objective": "effort"})
    sweeps = [
        ("omega_min", "omega_min", [req.omega_min * (1 + share) for share in OMEGA_MIN_SHIFTS]),
        ("final_omega", "final_omega_tolerance", list(FINAL_OMEGA_TOLERANCES)),
    ]
    total = sum(len(levels) for _, _, levels in sweeps)
    rows, done = [], 0
    for requirement, key, levels in sweeps:
        previous = None
        for level in levels:
            tell(progress, done / total, f"front {law}: {requirement} at {level:.4g}")
            moved = dataclasses.replace(req, **{key: level})
            result = make_designer(law, reference, moved, options).design(previous=previous)
            previous = result.solution or previous
            shown = level - req.omega_min if requirement == "omega_min" else level
            rows.append(
                {
                    "law": law,
                    "requirement": requirement,
                    "level": shown,
                    "effort_ratio": result.effort_ratio,
                    "status": result.status,
                }
            )
            done += 1
    tell(progress, 1.0, f"front {law}: done")
    return pd.DataFrame(rows)


def front_figure(front: pd.DataFrame):
    """Plotly: ∫M²/J* against the ω_min margin and against the final-rate tolerance, per law."""
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=("ω_min margin", "ω(t_f) tolerance"))
    for column, requirement in enumerate(("omega_min", "final_omega"), start=1):
        for law, rows in front[front["requirement"] == requirement].groupby("law"):
            fig.add_scatter(
                x=rows["level"],
                y=rows["effort_ratio"],
                mode="lines+markers",
                name=f"{law} ({requirement})",
                text=rows["status"],
                row=1,
                col=column,
            )
    fig.update_xaxes(title_text="ω_min shift [rad/s]", row=1, col=1)
    fig.update_xaxes(title_text="|ω(t_f) − ω_f| / ω_f allowed", type="log", row=1, col=2)
    fig.update_yaxes(title_text="∫M² dt / J*", row=1, col=1)
    fig.update_layout(title="Trade-off front of the designed laws", template="plotly_white")
    return fig
