"""Laws: fitted parameters and validation metrics of fit runs, robustness success rate with its
95 % interval and the margin curves of robust runs, torque and power requirement curves."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import dash
import pandas as pd
import plotly.graph_objects as go
from dash import Input, Output, callback, dcc, html

from workbench.errors import InputError

from ..figures import LAYOUT, column, label_of, overlay_figure
from ..layout import run_options, split_ids, table
from ..records import load_records, recent_runs

LAW_KINDS = ("fit", "robust")
MARGIN_AXES = {"delay": "actuator delay [s]", "scale": "M̂ scale factor [-]"}


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    return html.Div(
        [
            html.H2("Laws"),
            html.Div(
                [
                    html.Label("Fit and robustness runs"),
                    dcc.Dropdown(
                        id="laws-runs",
                        options=run_options(recent_runs(chosen, LAW_KINDS)),
                        value=chosen,
                        multi=True,
                    ),
                ],
                className="panel",
            ),
            html.Div(laws_content(chosen), id="laws-content"),
        ]
    )


dash.register_page(__name__, path="/laws", title="Laws", name="Laws", layout=layout)


def margin_frame(axis: str, items: Any) -> pd.DataFrame:
    """A margin curve (rows {axis, success_rate, ci95_low, ci95_high, ...}) sorted by ``axis``."""
    frame = pd.DataFrame(list(items or []))
    if frame.empty or axis not in frame or "success_rate" not in frame:
        return pd.DataFrame(columns=[axis, "success_rate"])
    return frame.sort_values(axis).reset_index(drop=True)


def margin_figure(axis: str, record) -> go.Figure | None:
    """Success rate against the margin variable with its 95 % interval as error bars."""
    frame = margin_frame(axis, (record.payload.get("margins") or {}).get(axis))
    if frame.empty:
        return None
    error = None
    if {"ci95_low", "ci95_high"} <= set(frame):
        error = {
            "type": "data",
            "symmetric": False,
            "array": frame["ci95_high"] - frame["success_rate"],
            "arrayminus": frame["success_rate"] - frame["ci95_low"],
        }
    fig = go.Figure()
    fig.add_scatter(
        x=frame[axis],
        y=frame["success_rate"],
        error_y=error,
        mode="lines+markers",
        name=label_of(record),
    )
    fig.update_layout(
        title=f"Success versus {axis} (bars: 95 % interval)",
        xaxis_title=MARGIN_AXES[axis],
        yaxis_title="success rate [-]",
        yaxis_range=[-0.05, 1.05],
        height=340,
        **LAYOUT,
    )
    return fig


def _parameter_rows(payload: Mapping[str, Any]) -> list[dict[str, Any]]:
    units = payload.get("units", {}) or {}
    sensitivity = payload.get("sensitivity", {}) or {}
    rows = []
    for name, value in (payload.get("parameters", {}) or {}).items():
        row = {"parameter": name, "value": value, "unit": units.get(name, "")}
        entry = sensitivity.get(name) if isinstance(sensitivity, Mapping) else None
        if isinstance(entry, Mapping):  # cost profile of workbench.spinweb.design.sensitivity
            row["d²J/d(ln θ)²"] = entry.get("d2_cost_d_log2")
            row["dJ/d(ln θ)"] = entry.get("d_cost_d_log")
        elif entry is not None:
            row["sensitivity"] = entry
        rows.append(row)
    return rows


def _fit_panel(record) -> html.Div:
    payload = record.payload
    validation = payload.get("validation", {}) or {}
    metrics = [
        {"metric": k, "value": v}
        for k, v in {**validation, **record.metrics}.items()
        if not isinstance(v, Mapping | Sequence) or isinstance(v, str)
    ]
    curves = [overlay_figure([record], ("omega", "torque", "power"))]
    return html.Div(
        [
            html.H3(f"Fitted law {payload.get('law', '?')} · {label_of(record)}"),
            html.P(f"{record.status}: {record.message}", className="muted"),
            html.Div(
                [
                    html.Div(
                        [html.H4("Parameters"), table(_parameter_rows(payload))], className="column"
                    ),
                    html.Div([html.H4("Validation"), table(metrics)], className="column"),
                ],
                className="row",
            ),
            html.H4("Torque and power requirement (closed loop against the optimal solution)"),
            *[dcc.Graph(figure=figure) for figure in curves],
            html.P(_peaks(record), className="muted"),
        ],
        className="panel fit-panel",
    )


def _peaks(record) -> str:
    parts = []
    for name, frame in record.trajectories.items():
        torque, power = column(frame, "torque"), column(frame, "power")
        if torque is not None and power is not None and len(frame):
            parts.append(
                f"{name}: peak torque {torque.abs().max():.4g} N m, "
                f"peak power {power.abs().max():.4g} W"
            )
    return "; ".join(parts)


def _robust_panel(record) -> html.Div:
    payload = record.payload
    rate, interval = payload.get("success_rate"), payload.get("ci95") or [None, None]
    headline = "success rate: not available"
    if rate is not None:
        low, high = interval
        headline = f"success rate {100 * rate:.1f} %"
        if low is not None and high is not None:
            headline += f" (95 % interval {100 * low:.1f} – {100 * high:.1f} %)"
    figures = [margin_figure(axis, record) for axis in MARGIN_AXES]
    graphs = [dcc.Graph(figure=fig, className="column") for fig in figures if fig is not None]
    design = payload.get("design") or {}
    if design.get("message"):
        headline += f"; design aid: {design['message']}"
    return html.Div(
        [
            html.H3(f"Robustness of law {payload.get('law', '?')} · {label_of(record)}"),
            html.P(headline, className="robust-rate"),
            html.P(f"{record.status}: {record.message}", className="muted"),
            html.Div(graphs, className="row"),
        ],
        className="panel robust-panel",
    )


def laws_content(run_ids):
    """A panel per chosen run (rendered with the page, and again when the choice changes)."""
    try:
        records = load_records(run_ids or [])
    except InputError as error:
        return html.Span(str(error), className="status-bad")
    panels = []
    for record in records:
        if record.kind == "fit":
            panels.append(_fit_panel(record))
        elif record.kind == "robust":
            panels.append(_robust_panel(record))
        else:
            panels.append(html.P(f"{label_of(record)} is a {record.kind} run, not a law"))
    return panels or html.P("Choose fit or robustness runs above.", className="muted")


@callback(
    Output("laws-content", "children"), Input("laws-runs", "value"), prevent_initial_call=True
)
def show_laws(run_ids):
    return laws_content(run_ids)
