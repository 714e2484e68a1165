"""Run: launch a solve, simulate, fit, robust or FE job on the current case as a background
callback (diskcache manager: a separate process), with progress and cancel; the record is stored
and opens in the run view (Trajectories, or Web for an FE run, Laws for fit and robust)."""

from __future__ import annotations

import json
from urllib.parse import urlencode

import dash
from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError
from workbench.store import RUN_KINDS

from ..casework import RUN_KINDS_FOR
from ..store_access import fresh_store

#: Where a stored run of each kind opens.
VIEW_OF = {"fe": "/web", "fit": "/laws", "robust": "/laws"}
#: The kind of run chosen when the page opens (until the current case asks for another).
DEFAULT_KIND = "simulate"


def layout(**_query) -> html.Div:
    return html.Div(
        [
            html.H2("Run"),
            html.Div(
                [
                    html.Div(id="run-case", className="muted"),
                    html.Label("Kind of run"),
                    dcc.RadioItems(
                        id="run-kind", options=list(RUN_KINDS), value=DEFAULT_KIND, inline=True
                    ),
                    html.Label("Options (a JSON object; see the defaults below)"),
                    dcc.Textarea(id="run-options", value="{}", style={"width": "100%"}),
                    html.Div(options_hint(DEFAULT_KIND), id="run-options-hint", className="muted"),
                    html.Div(
                        [
                            html.Button("Launch", id="run-launch", n_clicks=0),
                            html.Button("Cancel", id="run-cancel", n_clicks=0, disabled=True),
                        ],
                        style={"margin": "0.5rem 0"},
                    ),
                    html.Progress(id="run-progress", value="0", max="100"),
                    html.Div(id="run-progress-text", className="muted"),
                    html.Div(id="run-result"),
                    # in the page: a callback with an output outside the page would also run
                    # when the page is rendered (Dash ignores prevent_initial_call then)
                    dcc.Location(id="run-navigate", refresh="callback-nav"),
                ],
                className="panel",
            ),
        ]
    )


dash.register_page(__name__, path="/run", title="Run", name="Run", layout=layout)


@callback(
    Output("run-case", "children"),
    Output("run-kind", "value"),
    Input("current-case", "data"),
    State("run-kind", "value"),
)
def show_case(current, kind):
    """The current case; its first kind of run chosen (left as it is when it is already the
    chosen one: the options hint rendered with the page stands, no second round trip)."""
    if not current:
        return "No current case: choose one on the Cases page.", no_update
    state = "valid" if current.get("valid") else f"invalid: {current.get('message')}"
    kinds = RUN_KINDS_FOR.get(current.get("kind"), ("simulate",))
    first = no_update if kinds[0] == kind else kinds[0]
    return f"Current case: {current['name']} ({current['kind']}, {state})", first


@callback(
    Output("run-options-hint", "children"), Input("run-kind", "value"), prevent_initial_call=True
)
def options_hint(kind):
    """The options the chosen job accepts, with their defaults (the job module's OPTIONS)."""
    from workbench.jobs import job_module

    try:
        defaults = getattr(job_module(kind), "OPTIONS", {})
    except InputError as error:
        return str(error)
    if not defaults:
        return f"The {kind} job takes no options."
    return f"{kind} options and their defaults: {json.dumps(defaults)}"


def parse_options(text: str) -> dict:
    """The options box as a JSON object (json.loads; never evaluated)."""
    try:
        options = json.loads(text or "{}")
    except json.JSONDecodeError as error:
        raise InputError(
            "options", f"not JSON: {error.msg}", 'write e.g. {"samples": 100}'
        ) from None
    if not isinstance(options, dict):
        raise InputError("options", "must be a JSON object", 'write e.g. {"samples": 100}')
    return options


def launch_job(kind: str, current: dict, options: dict, progress) -> tuple[str, object]:
    """Run the job, store its record (success or failure alike); (run id, record)."""
    from workbench.jobs import run_job

    record = run_job(kind, current["data"], options, progress=progress, source=current["label"])
    return fresh_store().save(record), record


@callback(
    Output("run-result", "children"),
    Output("run-navigate", "href"),
    Input("run-launch", "n_clicks"),
    State("run-kind", "value"),
    State("run-options", "value"),
    State("current-case", "data"),
    background=True,
    running=[
        (Output("run-launch", "disabled"), True, False),
        (Output("run-cancel", "disabled"), False, True),
    ],
    cancel=[Input("run-cancel", "n_clicks")],
    progress=[Output("run-progress", "value"), Output("run-progress-text", "children")],
    prevent_initial_call=True,
)
def run_case(set_progress, _clicks, kind, options_text, current):
    if not current:
        return html.Span("Choose a case on the Cases page.", className="status-bad"), no_update
    if not current.get("valid"):
        return html.Span(f"✘ {current['message']}", className="status-bad"), no_update
    try:
        options = parse_options(options_text)
    except InputError as error:
        return html.Span(f"✘ {error}", className="status-bad"), no_update

    def progress(fraction: float, text: str) -> None:
        set_progress((str(round(100 * max(0.0, min(1.0, fraction)))), text))

    set_progress(("0", f"starting {kind} of {current['name']}"))
    run_id, record = launch_job(kind, current, options, progress)
    view = VIEW_OF.get(kind, "/trajectories")
    summary = html.Div(
        [
            f"{kind} {record.status}: {record.message} — ",
            dcc.Link(f"open run {run_id[:8]}", href=f"{view}?runs={run_id}"),
        ],
        id="run-done",
    )
    return summary, f"{view}?{urlencode({'runs': run_id})}"
