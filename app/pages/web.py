"""Web: the FE deployment of a stored FE run as a plotly animation (play, pause, time slider)
with ω(t) of the FE web (and of the analytical model when the run compared them) beside it."""

from __future__ import annotations

from types import SimpleNamespace

import dash
import numpy as np
import pandas as pd
import plotly.graph_objects as go
from dash import Input, Output, callback, dcc, html

from workbench.errors import InputError
from workbench.fe.animation import animation_figure
from workbench.fe.case import FECase, fe_section

from ..figures import LAYOUT, label_of, overlay_figure
from ..layout import run_options, split_ids
from ..records import load_record, recent_runs

SNAPSHOTS = "snapshots"


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)[:1]
    return html.Div(
        [
            html.H2("Web"),
            html.Div(
                [
                    html.Label("FE run"),
                    dcc.Dropdown(
                        id="web-run",
                        options=run_options(recent_runs(chosen, ("fe",))),
                        value=chosen[0] if chosen else None,
                    ),
                    html.Div(id="web-message", className="muted"),
                ],
                className="panel",
            ),
            html.Div(
                [
                    dcc.Graph(id="web-animation", className="column"),
                    dcc.Graph(id="web-omega", className="column"),
                ],
                className="row",
            ),
        ]
    )


dash.register_page(__name__, path="/web", title="Web", name="Web", layout=layout)


def fe_model_of(case: dict):
    """The FE model (bars, hub, corner nodes) the run's case describes."""
    from problems.spinweb.cases import case_from_dict

    physics = case_from_dict({key: value for key, value in case.items() if key != "fe"})
    fe = fe_section(case.get("fe", {}))
    return FECase(physics.name, physics, fe).model()


def snapshots_of(frame: pd.DataFrame) -> SimpleNamespace:
    """Node snapshots from a long frame (t, node, x, y[, z]) as the animation's arrays."""
    frame = frame.sort_values(["t", "node"])
    times = np.unique(frame["t"].to_numpy())
    nodes = int(frame["node"].max()) + 1
    columns = [name for name in ("x", "y", "z") if name in frame]
    values = frame[columns].to_numpy(dtype=np.float32).reshape(len(times), nodes, len(columns))
    if len(columns) == 2:
        values = np.concatenate([values, np.zeros_like(values[..., :1])], axis=2)
    return SimpleNamespace(snapshots=values, snapshot_times=times)


def _empty(title: str) -> go.Figure:
    fig = go.Figure()
    fig.update_layout(title=title, height=500, **LAYOUT)
    return fig


@callback(
    Output("web-animation", "figure"),
    Output("web-omega", "figure"),
    Output("web-message", "children"),
    Input("web-run", "value"),
)
def show_web(run_id):
    if not run_id:
        return _empty("Choose an FE run"), _empty("ω(t)"), ""
    try:
        record = load_record(run_id)
        if SNAPSHOTS not in record.trajectories:
            raise InputError(f"run {run_id[:8]}", "has no FE snapshots", "choose an FE run")
        animation = animation_figure(
            fe_model_of(record.case), snapshots_of(record.trajectories[SNAPSHOTS])
        )
    except InputError as error:
        return _empty("No animation"), _empty("ω(t)"), str(error)
    animation.update_layout(height=620, **LAYOUT)
    omega = overlay_figure([record], ("omega", "torque"))
    omega.update_layout(height=620, title="ω(t) and M(t)")
    return animation, omega, f"{label_of(record)}: {record.status} ({record.message})"
