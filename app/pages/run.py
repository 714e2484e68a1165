"""Run: launch a job on the current case with the shared launcher (:mod:`app.launch`: a
background callback with progress, cancel and a status line); only the kinds of run the case
fits are offered (:func:`app.casework.run_kinds`), and the chosen kind's options are form
fields with their defaults (:mod:`app.job_forms`), an "Advanced (JSON)" box overriding them.

``/run?solve=ID`` is "fit or design a law to this solve": the stored solve's case becomes the
current case, the design kind is chosen and ``solve_run_id`` is filled in with the solve's id.
The chosen kind is kept in the address (``/run?kind=fit``); the case is the session's.
"""

from __future__ import annotations

from urllib.parse import urlencode

import dash
from dash import ALL, Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError
from workbench.store.record import RUN_KINDS

from ..casework import run_kinds, validate_case
from ..job_forms import FIELD, job_options, options_form
from ..launch import launch_controls, register_launcher
from ..layout import URL
from ..store_access import get_store
from .cases import STORED_PREFIX
from .cases import _current as current_case

#: The kind chosen when the page opens on a solve (``?solve=``).
SOLVE_KIND = "design"
ADVANCED_HINT = "A JSON object; its keys override the fields above (tables such as closed_loop)."


def layout(solve: str | None = None, kind: str | None = None, **_query) -> html.Div:
    solve_id, solve_message = stored_solve(solve)
    kind = SOLVE_KIND if solve_id else (kind if kind in RUN_KINDS else None)
    prefill = {"solve_run_id": solve_id} if solve_id else {}
    return html.Div(
        [
            html.H2("Run"),
            dcc.Store(id="run-solve", data=solve_id),
            html.Div(solve_message, id="run-solve-message", className="status-bad"),
            html.Div(
                [
                    html.Div(id="run-case", className="muted"),
                    html.Label("Kind of run"),
                    dcc.RadioItems(id="run-kind", options=[], value=kind, inline=True),
                    html.Div(options_hint(kind), id="run-options-hint", className="muted"),
                    html.Div(options_form(kind, prefill) if kind else [], id="run-options-form"),
                    html.Details(
                        [
                            html.Summary("Advanced (JSON)"),
                            html.Div(ADVANCED_HINT, className="muted"),
                            dcc.Textarea(id="run-options", value="{}", style={"width": "100%"}),
                        ],
                        id="run-advanced",
                    ),
                    *launch_controls("run"),
                ],
                className="panel",
            ),
        ]
    )


dash.register_page(__name__, path="/run", title="Run", name="Run", layout=layout)


def stored_solve(solve: str | None) -> tuple[str | None, str]:
    """The full id of the stored solve ``?solve=`` names (None without one), and the error
    when it names no stored solve."""
    if not solve:
        return None, ""
    try:
        record = get_store().load(solve.strip())
    except InputError as error:
        return None, f"✘ {error}"
    if record.kind != "solve":
        return None, f"✘ run {solve}: is a {record.kind} run; give the id of a solve run"
    return record.run_id, ""


def solve_label(solve: str) -> str:
    """The current case's label once the solve's case is current (as the Cases page's)."""
    return f"{STORED_PREFIX}{solve}"


def options_hint(kind: str | None) -> str:
    if not kind:
        return "No kind of run: choose a case on the Cases page first."
    return f"{kind} options, their defaults shown:"


@callback(
    Output("run-case", "children"),
    Output("run-kind", "options"),
    Output("run-kind", "value"),
    Input("current-case", "data"),
    State("run-kind", "value"),
    State("run-solve", "data"),
)
def show_case(current, kind, solve):
    """The current case and the kinds it fits; the chosen kind kept when the case fits it,
    else its first kind (on ``?solve=``, nothing changes until the solve's case is current)."""
    if solve and (current or {}).get("label") != solve_label(solve):
        return f"Opening the case of solve {solve[:8]}…", no_update, no_update
    kinds = run_kinds(current)
    if not current:
        return "No current case: choose one on the Cases page.", [], None
    state = "valid" if current.get("valid") else f"invalid: {current.get('message')}"
    chosen = no_update if kind in kinds else (kinds[0] if kinds else None)
    text = f"Current case: {current['name']} ({current['kind']}, {state})"
    return text, list(kinds), chosen


@callback(
    Output("run-options-hint", "children"),
    Output("run-options-form", "children"),
    Input("run-kind", "value"),
    State("run-solve", "data"),
    prevent_initial_call=True,
)
def show_options(kind, solve):
    """The chosen kind's option fields (``solve_run_id`` filled in on ``?solve=``)."""
    if not kind:
        return options_hint(kind), []
    return options_hint(kind), options_form(kind, {"solve_run_id": solve} if solve else {})


@callback(
    Output(URL, "search", allow_duplicate=True),
    Input("run-kind", "value"),
    State("run-solve", "data"),
    prevent_initial_call="initial_duplicate",
)
def kind_to_url(kind, solve):
    """The chosen kind (and the solve it designs to) in the address."""
    query = {key: value for key, value in (("solve", solve), ("kind", kind)) if value}
    return "?" + urlencode(query) if query else ""


@callback(
    Output("current-case", "data", allow_duplicate=True),
    Input("run-solve", "data"),
    prevent_initial_call="initial_duplicate",
)
def case_of_solve(solve):
    """On ``?solve=ID``: the stored solve's case as the current case (validated as the Cases
    page validates a stored case)."""
    if not solve:
        return no_update
    case = get_store().load(solve).case
    return current_case(solve_label(solve), case, validate_case(case))


def run_request(
    kind: str, values: list, ids: list[dict], options_text: str, current: dict
) -> tuple[str, dict]:
    """The Run page's job: the chosen kind (one the case fits) with the fields' options and
    the advanced box's keys over them."""
    kinds = run_kinds(current)
    if kind not in kinds:
        fits = ", ".join(kinds) or "none"
        raise InputError("kind", f"a {kind} run does not fit this case", f"choose one of {fits}")
    pairs = zip(ids, values, strict=True)
    fields = {key["name"]: value for key, value in pairs if key["kind"] == kind}
    return kind, job_options(kind, fields, options_text)


register_launcher(
    "run",
    [
        State("run-kind", "value"),
        State({"type": FIELD, "kind": ALL, "name": ALL}, "value"),
        State({"type": FIELD, "kind": ALL, "name": ALL}, "id"),
        State("run-options", "value"),
    ],
    run_request,
)
