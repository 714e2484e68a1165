"""The same law on the analytical model (``workbench.sim``) and on the FE web."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from workbench.results import StatusResult, summary_of
from workbench.spinweb.fe.simulate import FEResult

#: The two models agree when |Δω| stays within this fraction of ω₀ over the arm deployment and
#: the FE arms are straight within this fraction of the analytical time (issue 15's tolerance).
AGREEMENT = 0.02


@dataclass
class Comparison(StatusResult):
    """ω(t) and tip radius of both models on the analytical time axis, and their differences;
    ``status`` says whether they agree within :data:`AGREEMENT`."""

    success_status: ClassVar[str] = "agree"

    status: Literal["agree", "differ"]
    message: str
    frame: pd.DataFrame  # t, omega_analytical, omega_fe, tip_radius_analytical, tip_radius_fe
    arm_deployment_time: float | None  # the analytical switch time (arms straight)
    max_omega_difference: float  # largest |Δω|/ω₀ over the arm deployment (or the whole run)
    max_tip_radius_difference: float  # largest |Δρ_tip| over the same span [m]
    analytical_omega_final: float  # ω of the analytical model at the compared end
    fe_switch_time: float | None  # FE tip radius first at the analytical switch's tip radius

    def to_dataframe(self) -> pd.DataFrame:
        return self.frame.copy()

    def summary(self) -> dict[str, Any]:
        names = (
            "arm_deployment_time",
            "max_omega_difference",
            "max_tip_radius_difference",
            "analytical_omega_final",
            "fe_switch_time",
        )
        return summary_of(self, *names)

    def figures(self) -> dict[str, Any]:
        """The comparison figures of ``workbench fe --compare --json`` (issue 15, item 4)."""
        return {
            "analytical_agreement": self.status,
            "analytical_max_omega_difference": self.max_omega_difference,
            "analytical_omega_final": self.analytical_omega_final,
            "analytical_switch_time": self.arm_deployment_time,
            "fe_switch_time": self.fe_switch_time,
            "tip_radius_difference": self.max_tip_radius_difference,
        }


def analytical_tip_radius(frame: pd.DataFrame, hub_radius: float) -> np.ndarray:
    """Distance of the arm tip from the axis: √(r² + L²) while coiled (the free arm is tangent),
    √(r² + L² + 2 r L cos α) once straight (arm at angle α to the radius at its root)."""
    length = frame["L"].to_numpy()
    straight = frame["regime"].astype(str).str.startswith("straight").to_numpy()
    cos_alpha = np.where(straight, np.cos(frame["alpha"].to_numpy()), 0.0)
    return np.sqrt(hub_radius**2 + length**2 + 2 * hub_radius * length * cos_alpha)


def first_crossing(t: np.ndarray, values: np.ndarray, level: float) -> float | None:
    """The first time ``values`` reach ``level`` (linear between samples); None if never."""
    above = np.flatnonzero(values >= level)
    if len(above) == 0:
        return None
    k = int(above[0])
    if k == 0:
        return float(t[0])
    fraction = (level - values[k - 1]) / (values[k] - values[k - 1])
    return float(t[k - 1] + fraction * (t[k] - t[k - 1]))


def compare(analytical, fe: FEResult, hub_radius: float, omega0: float) -> Comparison:
    """Lay the FE history beside an analytical :class:`SimulationResult` of the same case."""
    a = analytical.to_dataframe()
    t_end = min(float(a.t.iloc[-1]), float(fe.history.t.iloc[-1]))
    a = a[a.t <= t_end].drop_duplicates("t")
    h = fe.history
    frame = pd.DataFrame(
        {
            "t": a.t.to_numpy(),
            "omega_analytical": a.omega.to_numpy(),
            "omega_fe": np.interp(a.t, h.t, h.omega),
            "tip_radius_analytical": analytical_tip_radius(a, hub_radius),
            "tip_radius_fe": np.interp(a.t, h.t, h.tip_radius),
        }
    )
    switch = analytical.straight_time
    fe_switch = None
    if switch is not None:  # the tip radius of the analytical arms when they become straight
        level = float(np.interp(switch, frame.t, frame.tip_radius_analytical))
        fe_switch = first_crossing(h.t.to_numpy(), h.tip_radius.to_numpy(), level)
    span_end = switch or t_end
    span = frame.t <= span_end
    d_omega = np.abs(frame.omega_fe - frame.omega_analytical)[span].max() / omega0
    d_tip = np.abs(frame.tip_radius_fe - frame.tip_radius_analytical)[span].max()
    what = "arm deployment" if analytical.straight_time else "run"
    on_time = switch is None or (
        fe_switch is not None and abs(fe_switch - switch) <= AGREEMENT * switch
    )
    status = "agree" if d_omega <= AGREEMENT and on_time else "differ"
    verdict = "within" if status == "agree" else "not within"
    message = (
        f"{status} ({verdict} {AGREEMENT:.0%} of ω₀ and of the arms-straight time); "
        f"over the {what} (0–{span_end:.3g} s): max |Δω|/ω₀ = {d_omega:.3g}, "
        f"max |Δρ_tip| = {d_tip:.3g} m; analytical status {analytical.status}, FE {fe.status}"
    )
    if fe_switch is not None:
        message += f"; arms straight at {switch:.4g} s (analytical), {fe_switch:.4g} s (FE)"
    return Comparison(
        status,
        message,
        frame,
        switch,
        float(d_omega),
        float(d_tip),
        float(frame.omega_analytical.iloc[-1]),
        fe_switch,
    )


def comparison_figure(comparison: Comparison, title: str) -> go.Figure:
    """ω(t) and the tip radius (deployed length) of both models in one plotly figure."""
    f = comparison.frame
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08)
    for column, name, dash in [("analytical", "analytical model", "dash"), ("fe", "FE web", None)]:
        fig.add_trace(
            go.Scatter(x=f.t, y=f[f"omega_{column}"], name=f"ω, {name}", line={"dash": dash}),
            row=1,
            col=1,
        )
        fig.add_trace(
            go.Scatter(
                x=f.t, y=f[f"tip_radius_{column}"], name=f"tip radius, {name}", line={"dash": dash}
            ),
            row=2,
            col=1,
        )
    if comparison.arm_deployment_time is not None:
        fig.add_vline(x=comparison.arm_deployment_time, line={"dash": "dot", "color": "grey"})
    fig.update_yaxes(title_text="ω [rad/s]", row=1, col=1)
    fig.update_yaxes(title_text="arm tip radius [m]", row=2, col=1)
    fig.update_xaxes(title_text="t [s]", row=2, col=1)
    fig.update_layout(title=f"{title}: {comparison.message}", height=700)
    return fig
