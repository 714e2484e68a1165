"""Laws: fitted and designed laws by name with their verdicts (pass/fail badge, a table of each
requirement's value, limit and margin), parameters and validation metrics; their closed loops
against the optimal solution (drawn once) with the requirement limits; the trade-off front of
design runs; robustness success rate with its 95 % interval and margin curves; and the
"design to this case" action (:mod:`app.design_action`)."""

from __future__ import annotations

from typing import Any

import dash
import pandas as pd
import plotly.graph_objects as go
from dash import Input, Output, callback, dcc, html

from workbench.errors import InputError

from ..design_action import design_panel
from ..downloads import register_trajectory_download, trajectory_download_controls
from ..figures import LAYOUT, figure_name, graph_config
from ..labels import run_label
from ..law_views import JUDGED_KINDS, law_panel, laws_comparison
from ..layout import keep_choice_in_url, notice, run_picker, split_ids
from ..records import load_records
from ..store_access import get_store

LAW_KINDS = ("fit", "design", "robust")
MARGIN_AXES = {"delay": "actuator delay [s]", "scale": "M̂ scale factor [-]"}


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    return html.Div(
        [
            html.H2("Laws"),
            run_picker(
                "Fit, design and robustness runs",
                "laws-runs",
                chosen,
                LAW_KINDS,
                extra=[trajectory_download_controls("laws")],
            ),
            html.Div(laws_content(chosen), id="laws-content"),
            design_panel(),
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
        name=run_label(record),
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
    config = graph_config(figure_name("robustness", [record]))
    graphs = [
        dcc.Graph(figure=fig, className="column", config=config)
        for fig in figures
        if fig is not None
    ]
    design = payload.get("design") or {}
    if design.get("message"):
        headline += f"; design aid: {design['message']}"
    return html.Div(
        [
            html.H3(f"Robustness of law {payload.get('law', '?')} · {run_label(record)}"),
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
    judged = [record for record in records if record.kind in JUDGED_KINDS]
    panels = laws_comparison(judged)
    for record in records:
        if record.kind in JUDGED_KINDS:
            panels.append(law_panel(record))
        elif record.kind == "robust":
            panels.append(_robust_panel(record))
        else:
            panels.append(html.P(f"{run_label(record)} is a {record.kind} run, not a law"))
    return panels or notice(empty_text())


def empty_text() -> str:
    """What to do on a Laws page with no runs chosen (no law runs stored at all: design one)."""
    store = get_store()
    if not any(store.count(kind=kind) for kind in LAW_KINDS):
        return "no fits yet: design a law below (Design to this case), or fit one on the Run page"
    return (
        "no law runs chosen: pick fit, design or robustness runs above, or tick them on the "
        "Runs page"
    )


@callback(
    Output("laws-content", "children"), Input("laws-runs", "value"), prevent_initial_call=True
)
def show_laws(run_ids):
    return laws_content(run_ids)


register_trajectory_download("laws", "laws-runs")
keep_choice_in_url("laws-runs")
