"""Plotly figures: fitted laws side by side with the optimum (Fig. 4.6), margin curves."""

from __future__ import annotations

from collections.abc import Mapping

from workbench.sim.result import SimulationResult

from .reference import ReferenceTrajectory
from .robustness import RobustnessReport


def law_comparison_figure(reference: ReferenceTrajectory, runs: Mapping[str, SimulationResult]):
    """Torque, hub rate and arm angle against time, and M against ω, for the optimum and each
    law's closed loop (cf. thesis Fig. 4.6)."""
    from plotly.subplots import make_subplots

    fig = make_subplots(
        rows=2,
        cols=2,
        subplot_titles=("torque M(t)", "hub rate ω(t)", "arm angle α(t)", "M against ω"),
    )
    angle = "alpha" if "alpha" in reference.states else "phi"
    curves = {f"optimal ({reference.source})": (reference.t, reference.torque, reference.states)}
    for label, run in runs.items():
        curves[label] = (run.t, run.torque, run.states)
    for index, (label, (t, torque, states)) in enumerate(curves.items()):
        group = dict(name=label, legendgroup=label, line=dict(dash="solid" if index else "dot"))
        fig.add_scatter(x=t, y=torque, row=1, col=1, **group)
        fig.add_scatter(x=t, y=states["omega"], row=1, col=2, showlegend=False, **group)
        fig.add_scatter(x=t, y=states[angle], row=2, col=1, showlegend=False, **group)
        fig.add_scatter(x=states["omega"], y=torque, row=2, col=2, showlegend=False, **group)
    fig.update_yaxes(title_text="M [N m]", row=1, col=1)
    fig.update_yaxes(title_text="ω [rad/s]", row=1, col=2)
    fig.update_yaxes(title_text=f"{angle} [rad]", row=2, col=1)
    fig.update_yaxes(title_text="M [N m]", row=2, col=2)
    for col in (1, 2):
        fig.update_xaxes(title_text="t [s]", row=1, col=col)
    fig.update_xaxes(title_text="t [s]", row=2, col=1)
    fig.update_xaxes(title_text="ω [rad/s]", row=2, col=2)
    fig.update_layout(
        title=f"{reference.case_name}: optimal control and the fitted laws (cf. thesis Fig. 4.6)"
    )
    return fig


def margin_figure(reports: Mapping[str, RobustnessReport]):
    """Success rate (95 % CI as error bars) against delay and against M̂ scale, per law."""
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=("against delay", "against M̂ scale"))
    for label, report in reports.items():
        for col, (curve, key) in enumerate((("delay", "delay"), ("scale", "scale")), start=1):
            points = report.margins[curve]
            fig.add_scatter(
                x=[p[key] for p in points],
                y=[p["success_rate"] for p in points],
                error_y=dict(
                    type="data",
                    symmetric=False,
                    array=[p["ci95_high"] - p["success_rate"] for p in points],
                    arrayminus=[p["success_rate"] - p["ci95_low"] for p in points],
                ),
                name=label,
                legendgroup=label,
                showlegend=col == 1,
                row=1,
                col=col,
            )
    fig.update_xaxes(title_text="delay [s]", row=1, col=1)
    fig.update_xaxes(title_text="M̂ / M̂_fit", row=1, col=2)
    fig.update_yaxes(title_text="success probability", range=[0, 1.02])
    fig.update_layout(title="Robustness margins (Monte-Carlo, 95 % Wilson intervals)")
    return fig
