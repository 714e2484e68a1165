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
from ..downloads import register_trajectory_download, trajectory_download_controls
from ..figures import figure_name, graph_config, overlay_figure, series_of
from ..labels import run_label
from ..layout import NOTHING_TO_DRAW, keep_choice_in_url, notice, run_picker, split_ids
from ..records import load_record
from ..store_access import fresh_store

NO_FE_RUN = (
    "no FE run chosen: choose one above, tick one on the Runs page, or launch an fe case on "
    "the Run page"
)
REPLAYING = "replaying the FE run for its animation (progress above)…"


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)[:1]
    run_id = chosen[0] if chosen else None
    omega, message, animation, replay = web_content(run_id)
    # a run stored without its deployment: the store below starts the replay once rendered
    pending = [dcc.Store(id="web-pending", data=replay)] if replay else []
    return html.Div(
        [
            html.H2("Web"),
            run_picker(
                "FE run",
                "web-run",
                chosen,
                ("fe",),
                extra=[
                    html.Div(message, id="web-message", className="muted"),
                    html.Progress(id="web-progress", value="0", max="100"),
                    html.Div(id="web-progress-text", className="muted"),
                    trajectory_download_controls("web"),
                    dcc.Store(id="web-replay"),
                    *pending,
                ],
                multi=False,
            ),
            html.Div(
                [
                    html.Div(animation, id="web-animation-slot", className="column"),
                    html.Div(omega, id="web-omega-slot", className="column"),
                ],
                className="row",
            ),
        ]
    )


dash.register_page(__name__, path="/web", title="Web", name="Web", layout=layout)


def _key(run_id: str) -> str:
    return f"web-animation:{run_id}"


def animation_graph(record, figure: go.Figure) -> dcc.Graph:
    config = graph_config(figure_name("web", [record]) + "_deployment")
    return dcc.Graph(id="web-animation", figure=figure, config=config)


def replayed_animation(record, progress) -> go.Figure:
    """Replay a stored FE run for its snapshots and cache its animation under the run id."""
    from workbench.jobs.fe import execute

    progress(0.0, f"replaying FE run {str(record.run_id)[:8]} for its snapshots")
    _, objects = execute(record.case, record.case_name, {"compare": False}, progress)
    figure = deployment_animation(objects["model"], objects["result"])
    get_cache()[_key(record.run_id)] = figure.to_dict()
    return figure


def _omega_part(record):
    if not series_of(record):
        return notice(NOTHING_TO_DRAW, "web-notice")
    omega = overlay_figure([record], ("omega", "torque"))
    omega.update_layout(height=620, title="ω(t) and M(t) (FE; analytical model when compared)")
    config = graph_config(figure_name("web", [record]) + "_omega")
    return dcc.Graph(id="web-omega", figure=omega, config=config)


def web_content(run_id: str | None):
    """(ω and M plot, message, animation, run id to replay or None) of an FE run: the stored
    (or cached) animation at once; a run stored without frames asks for a replay.  Where there
    is nothing to draw, the plots are what-to-do lines."""
    if not run_id:
        return notice(NO_FE_RUN, "web-notice"), "", None, None
    try:
        record = load_record(run_id)
    except InputError as error:
        return notice(str(error), "web-notice"), "", None, None
    message = f"{run_label(record)}: {record.status} ({record.message})"
    omega = _omega_part(record)
    if record.kind != "fe":
        text = f"no animation: {run_label(record)} is a {record.kind} run; choose an FE run"
        return omega, message, notice(text, "web-animation-notice"), None
    stored = stored_animation(record)
    if stored is not None:
        return omega, message, animation_graph(record, stored), None
    cached = get_cache().get(_key(run_id))
    if cached is not None:
        return omega, message, animation_graph(record, go.Figure(cached)), None
    return omega, message, notice(REPLAYING, "web-animation-notice"), run_id


@callback(
    Output("web-omega-slot", "children"),
    Output("web-message", "children"),
    Output("web-animation-slot", "children"),
    Output("web-replay", "data"),
    Input("web-run", "value"),
    prevent_initial_call=True,
)
def show_run(run_id):
    omega, message, animation, replay = web_content(run_id)
    return omega, message, animation, replay or no_update


@callback(
    Output("web-replay", "data", allow_duplicate=True),
    Input("web-pending", "data"),
    prevent_initial_call="initial_duplicate",
)
def start_pending_replay(run_id):
    """Start the replay of the run the page was opened on (stored without its deployment)."""
    return run_id or no_update


@callback(
    Output("web-animation-slot", "children", allow_duplicate=True),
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
        return notice(f"no animation: {error}", "web-animation-notice")
    set_progress(("100", "animation ready: play, pause or drag the time slider"))
    return animation_graph(record, figure)


register_trajectory_download("web", "web-run")
keep_choice_in_url("web-run")
