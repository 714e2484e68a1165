"""Run: launch a solve, simulate, fit, design, robust or FE job on the current case with the
shared launcher (:mod:`app.launch`: a background callback with progress and cancel); the record
is stored and opens in the run view (Trajectories, or Web for an FE run, Laws for fit, design
and robust)."""

from __future__ import annotations

import json

import dash
from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError
from workbench.numbers import case_json
from workbench.store import RUN_KINDS

from ..casework import RUN_KINDS_FOR
from ..launch import launch_controls, register_launcher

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
                    *launch_controls("run"),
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


#: Longest options text read [characters].
MAX_OPTIONS_TEXT = 20_000


def parse_options(text: str) -> dict:
    """The options box as a JSON object (json.loads; never evaluated), as the jobs check it
    (:func:`workbench.numbers.case_json`: no NaN, bounded nesting); ``db`` is refused: jobs run
    on the dashboard's own store."""
    if len(text or "") > MAX_OPTIONS_TEXT:
        raise InputError("options", f"longer than {MAX_OPTIONS_TEXT} characters", "shorten them")
    try:
        options = json.loads(text or "{}")
    except json.JSONDecodeError as error:
        raise InputError(
            "options", f"not JSON: {error.msg}", 'write e.g. {"samples": 100}'
        ) from None
    except RecursionError:
        raise InputError("options", "nested too deeply", "flatten the object") from None
    if not isinstance(options, dict):
        raise InputError("options", "must be a JSON object", 'write e.g. {"samples": 100}')
    if "db" in options:
        raise InputError(
            "options.db", "jobs run on the dashboard's own store", "remove the db option"
        )
    return case_json(options, "options")


def run_request(kind: str, options_text: str, _current: dict) -> tuple[str, dict]:
    """The Run page's job: the chosen kind with the options box's object."""
    return kind, parse_options(options_text)


register_launcher("run", [State("run-kind", "value"), State("run-options", "value")], run_request)
