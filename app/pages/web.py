"""Web: the FE deployment of a stored FE run as a plotly animation (play, pause, time slider)
with ω(t) and M(t) of the stored run beside it.

The fe job stores the deployment (node snapshots thinned to the animation's frames,
``workbench.jobs.fe.stored_deployment``), so the page only reads them.  FE runs stored before
that have histories only: for those the animation replays the run's case through the FE job
(deterministic: same case, same web) in a background callback with progress, and keeps the
figure in the disk cache under the run id.
"""

from __future__ import annotations

import dash
import plotly.graph_objects as go
from dash import Input, Output, callback, dcc, html, no_update

from workbench.errors import InputError

from ..cache import get_cache
from ..deployment import deployment_animation, stored_animation
from ..figures import LAYOUT, label_of, overlay_figure
from ..layout import run_options, split_ids
from ..records import load_record, recent_runs
from ..store_access import fresh_store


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
                    html.Progress(id="web-progress", value="0", max="100"),
                    html.Div(id="web-progress-text", className="muted"),
                    dcc.Store(id="web-replay"),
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


def _empty(title: str) -> go.Figure:
    fig = go.Figure()
    fig.update_layout(title=title, height=620, **LAYOUT)
    return fig


def _key(run_id: str) -> str:
    return f"web-animation:{run_id}"


def replayed_animation(record, progress) -> go.Figure:
    """Replay a stored FE run for its snapshots and cache its animation under the run id."""
    from workbench.jobs.fe import execute

    progress(0.0, f"replaying FE run {str(record.run_id)[:8]} for its snapshots")
    _, objects = execute(record.case, record.case_name, {"compare": False}, progress)
    figure = deployment_animation(objects["model"], objects["result"])
    get_cache()[_key(record.run_id)] = figure.to_dict()
    return figure


@callback(
    Output("web-omega", "figure"),
    Output("web-message", "children"),
    Input("web-run", "value"),
)
def show_histories(run_id):
    if not run_id:
        return _empty("Choose an FE run"), ""
    try:
        record = load_record(run_id)
    except InputError as error:
        return _empty("ω(t)"), str(error)
    omega = overlay_figure([record], ("omega", "torque"))
    omega.update_layout(height=620, title="ω(t) and M(t) (FE; analytical model when compared)")
    return omega, f"{label_of(record)}: {record.status} ({record.message})"


@callback(
    Output("web-animation", "figure"),
    Output("web-replay", "data"),
    Input("web-run", "value"),
)
def show_animation(run_id):
    """The stored (or cached) animation at once; otherwise ask the background job to replay."""
    if not run_id:
        return _empty("Choose an FE run"), no_update
    try:
        record = load_record(run_id)
    except InputError as error:
        return _empty(f"No animation: {error}"), no_update
    if record.kind != "fe":
        return _empty(f"No animation: run {run_id[:8]} is a {record.kind} run"), no_update
    stored = stored_animation(record)
    if stored is not None:
        return stored, no_update
    cached = get_cache().get(_key(run_id))
    if cached is not None:
        return go.Figure(cached), no_update
    return _empty("Replaying the FE run for its animation…"), run_id


@callback(
    Output("web-animation", "figure", allow_duplicate=True),
    Input("web-replay", "data"),
    background=True,
    progress=[Output("web-progress", "value"), Output("web-progress-text", "children")],
    prevent_initial_call=True,
)
def replay_animation(set_progress, run_id):
    def progress(fraction: float, text: str) -> None:
        set_progress((str(round(100 * max(0.0, min(1.0, fraction)))), text))

    try:
        record = fresh_store().load(run_id)  # this runs in a job process: its own connection
        if record.kind != "fe":
            raise InputError(f"run {run_id[:8]}", f"is a {record.kind} run", "choose an FE run")
        figure = replayed_animation(record, progress)
    except InputError as error:
        return _empty(f"No animation: {error}")
    set_progress(("100", "animation ready: play, pause or drag the time slider"))
    return figure
