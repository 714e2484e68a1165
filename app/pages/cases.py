"""Cases: choose a case file, a saved or stored case or an upload; edit it with messages beside
each field, each field with its schema unit and help (:mod:`app.case_schema`), closed sets as
drop-downs; read its problem as equations; save the edited case under a new name or download it
as TOML.  The edited case becomes the session's current case; the chosen case is kept in the
address (``/?case=cases/web-case1.toml``), its edits in the session.  Each edit is validated off the
request thread within a budget (:mod:`app.validation`); meanwhile the status says
"validating…" (the callbacks' ``running``)."""

from __future__ import annotations

from urllib.parse import urlencode

import dash
from dash import ALL, Input, Output, State, callback, ctx, dcc, html, no_update

from workbench.errors import InputError
from workbench.numbers import case_json

from .. import casework
from ..equations import Bold, Code, Math, Piece, case_equations
from ..labels import shipped_cases
from ..layout import NO_STORED_CASES, URL, notice
from ..mathml import to_mathml
from ..store_access import get_store

DEFAULT_CASE = "cases/yoyo.toml"
STORED_PREFIX = "stored:"
SAVED_PREFIX = "saved:"
STATUS_STYLE = {"marginTop": "0.5rem"}
#: While a callback validates: "validating…" shown, the previous verdict hidden.
VALIDATING = [
    (Output("case-validating", "children"), "validating…", ""),
    (Output("case-status", "style"), {"display": "none"}, STATUS_STYLE),
]


def _stored_options() -> list[dict[str, str]]:
    """The latest stored run of each case name (at most 50 names)."""
    frame = get_store().query(limit=200, metrics=False)
    latest = frame.drop_duplicates("case_name").head(50)
    return [
        {
            "label": f"stored: {row.case_name} (its latest {row.kind} run)",
            "value": f"{STORED_PREFIX}{row.run_id}",
            "title": f"the case of run {row.run_id}",
        }
        for row in latest.itertuples()
    ]


def _saved_options() -> list[dict[str, str]]:
    """The cases saved from this page that no run uses yet (a run of one lists it as stored)."""
    return [
        {"label": f"saved: {name}", "value": f"{SAVED_PREFIX}{case_hash}"}
        for case_hash, name in get_store().saved_cases()
    ]


def _case_options() -> list[dict[str, str]]:
    files = [{"label": label, "value": label} for label in casework.catalogue()]
    return files + _saved_options() + _stored_options()


def _list_notice(options: list[dict[str, str]]) -> html.P | None:
    """What to do while the list holds the shipped files only."""
    shipped = set(casework.catalogue())
    if any(option["value"] not in shipped for option in options):
        return None
    return notice(NO_STORED_CASES, "case-list-notice")


def _keeping() -> html.Div:
    """Save the edited case under a new name, or download it as TOML."""
    return html.Div(
        [
            dcc.Input(id="case-save-name", placeholder="new case name", type="text", size="20"),
            html.Button("Save as a new case", id="case-save"),
            html.Button("Download TOML", id="case-download-button"),
            dcc.Download(id="case-download"),
            html.Div(id="case-save-status"),
        ],
        className="row",
        style={"marginTop": "0.5rem", "gap": "0.5rem", "alignItems": "center"},
    )


def layout(**query) -> html.Div:
    options = _case_options()
    asked = query.get("case")
    chosen = asked if any(option["value"] == asked for option in options) else DEFAULT_CASE
    return html.Div(
        [
            html.H2("Cases"),
            html.Div(
                [
                    html.Div(
                        [
                            html.Div(
                                [
                                    html.Label("Case"),
                                    dcc.Dropdown(
                                        id="case-choice",
                                        options=options,
                                        value=chosen,
                                        clearable=False,
                                        persistence=True,
                                        persistence_type="session",
                                    ),
                                    _list_notice(options),
                                    # no max_size here: the browser would drop a larger file
                                    # without a word; parse_upload says it is too large
                                    dcc.Upload(
                                        html.Button("Upload a case file (TOML, ≤ 64 kB)"),
                                        id="case-upload",
                                        accept=".toml,text/plain",
                                        style={"marginTop": "0.5rem"},
                                    ),
                                    html.Div(
                                        id="case-validating",
                                        className="muted",
                                        style={"marginTop": "0.5rem"},
                                    ),
                                    html.Div(id="case-status", style=STATUS_STYLE),
                                    _keeping(),
                                ],
                                className="panel",
                            ),
                            html.Div(id="case-form", className="panel"),
                        ],
                        className="column",
                    ),
                    html.Div(
                        [html.H3("Problem"), html.Div(id="case-equations")],
                        className="column panel",
                    ),
                ],
                className="row",
            ),
        ]
    )


dash.register_page(__name__, path="/", title="Cases", name="Cases", layout=layout)


def _input(field: casework.Field):
    """The field's input: a dropdown for a closed set (the current value kept among the
    choices, so that an unknown one is shown and named by the validator), else a text box."""
    key = {"type": "case-field", "path": field.path, "text": int(field.is_text)}
    choices = field.doc.choices
    if choices:
        options = list(choices) + ([field.text] if field.text not in ("", *choices) else [])
        return dcc.Dropdown(
            id=key, options=options, value=field.text or None, clearable=False, searchable=False
        )
    return dcc.Input(
        id=key,
        value=field.text,
        placeholder=field.placeholder,
        type="text",
        debounce=True,
        size="24",
    )


def _form(data: dict) -> list:
    """Fieldsets of inputs, one per case section, each input with its unit (the schema's, in
    brackets), its help as a tooltip and its message span."""
    sections: dict[str, list] = {}
    for field in casework.editable_fields(data):
        sections.setdefault(field.section, []).append(
            html.Div(
                [
                    html.Label(field.label, htmlFor=field.path),
                    _input(field),
                    html.Span(f"[{field.doc.unit}]", className="field-unit"),
                    html.Span(
                        id={"type": "case-message", "path": field.path}, className="field-message"
                    ),
                ],
                className="field",
                title=field.doc.help,
            )
        )
    return [html.Fieldset([html.Legend(name), *rows]) for name, rows in sections.items()]


def _status(data: dict, error: InputError | None, unplaced: bool) -> html.Div:
    kind = casework.case_kind(data)
    if error is None:
        return html.Div(f"✔ {casework.case_name(data)} ({kind}) is valid", className="status-ok")
    text = f"✘ {error}" if unplaced else "✘ invalid: see the message beside the field"
    return html.Div(text, className="status-bad", id="case-error")


def _current(label: str, data: dict, error: InputError | None) -> dict:
    if error is None:
        data = case_json(data)  # what was validated, ±inf kept as "inf" through the browser
    return {
        "label": label,
        "name": casework.case_name(data),
        "kind": casework.case_kind(data),
        "data": data,
        "valid": error is None,
        "message": "" if error is None else str(error),
    }


def _piece(piece: Piece):
    """A formula as MathML generated by :func:`app.mathml.to_mathml` (the only HTML a Markdown
    here is allowed: allowlisted elements, text escaped; its LaTeX as code where it does not
    convert); text as React text, which cannot carry markup."""
    if isinstance(piece, Math):
        markup = to_mathml(piece.tex, piece.display)
        if markup is None:
            return html.Code(piece.tex)
        kind = "formula-display" if piece.display else "formula"
        return dcc.Markdown(markup, dangerously_allow_html=True, className=kind)
    if isinstance(piece, Bold):
        return html.B(piece.text)
    if isinstance(piece, Code):
        return html.Code(piece.text)
    return piece


def _equations(data: dict) -> list[html.Div]:
    """The case's problem: one Div per paragraph of :func:`app.equations.case_equations`."""
    return [
        html.Div([_piece(piece) for piece in paragraph], className="equation-paragraph")
        for paragraph in case_equations(data)
    ]


@callback(
    Output("case-form", "children"),
    Output("case-status", "children"),
    Output("current-case", "data"),
    Output("case-equations", "children"),
    Input("case-choice", "value"),
    Input("case-upload", "contents"),
    State("case-upload", "filename"),
    State("current-case", "data"),
    running=VALIDATING,
)
def load_case(label, contents, filename, current):
    """A case from the list (or the session's edited copy of it) or from an upload, with its
    equations (in the same response: no second round trip for them).  An empty choice (a
    stored run no longer among the listed ones) keeps the session's current case."""
    label = label or (current or {}).get("label") or DEFAULT_CASE
    try:
        if ctx.triggered_id == "case-upload" and contents:
            label = f"upload:{filename}"
            data = casework.parse_upload(contents, filename or "upload")
        elif current and current.get("label") == label:
            data = current["data"]
        elif label.startswith(STORED_PREFIX):
            data = get_store().load(label.removeprefix(STORED_PREFIX)).case
        elif label.startswith(SAVED_PREFIX):
            data = _saved_case(label.removeprefix(SAVED_PREFIX))
        else:
            data = casework.read_catalogue_case(label)
    except InputError as error:
        return no_update, html.Div(f"✘ {error}", className="status-bad"), no_update, no_update
    error = casework.validate_case(data)
    form, status = _form(data), _status(data, error, True)
    return form, status, _current(label, data, error), _equations(data)


@callback(
    Output(URL, "search", allow_duplicate=True),
    Input("case-choice", "value"),
    prevent_initial_call="initial_duplicate",
)
def choice_to_url(label):
    """The chosen case (a file, a saved or a stored case) in the address (``?case=``)."""
    return "?" + urlencode({"case": label}) if label else ""


@callback(
    Output({"type": "case-message", "path": ALL}, "children"),
    Output("case-status", "children", allow_duplicate=True),
    Output("current-case", "data", allow_duplicate=True),
    Output("case-equations", "children", allow_duplicate=True),
    Input({"type": "case-field", "path": ALL, "text": ALL}, "value"),
    State("current-case", "data"),
    prevent_initial_call=True,
    running=VALIDATING,
)
def edit_case(values, current):
    """Apply the form to the current case, validate it with the CLI's loader, show its
    equations (edited numbers appear in them)."""
    if not current or not ctx.triggered_id:
        return [no_update] * len(ctx.outputs_list[0]), no_update, no_update, no_update
    ids = [item["id"] for item in ctx.inputs_list[0]]
    edits = {
        key["path"]: (value, bool(key["text"])) for key, value in zip(ids, values, strict=True)
    }
    base = current["data"]
    data = casework.apply_edits(base, edits)
    if data == base:  # the form was (re)rendered, nothing edited: load_case already validated
        return [no_update] * len(ctx.outputs_list[0]), no_update, no_update, no_update
    error = casework.validate_case(data)
    fields = casework.editable_fields(base)
    target = casework.field_for_error(error, fields) if error else None
    messages = [str(error) if item["id"]["path"] == target else "" for item in ctx.outputs_list[0]]
    status = _status(data, error, target is None)
    return messages, status, _current(current["label"], data, error), _equations(data)


def _saved_case(case_hash: str) -> dict:
    definitions = get_store().case_definitions([case_hash])
    if case_hash not in definitions:
        raise InputError("case", "no saved case of that name is stored", "choose one from the list")
    return definitions[case_hash]


def _renamed(data: dict, name: str) -> dict:
    """The case under a new name (``[case].name``, or a benchmark's top-level ``name``)."""
    if "name" in data and "name" not in data.get("case", {}):
        return {**data, "name": name}
    return {**data, "case": {**data.get("case", {}), "name": name}}


def _new_name(text: str | None) -> str:
    """The name typed for a saved case; InputError when blank, too long or taken."""
    name = (text or "").strip()
    taken = set(shipped_cases())
    taken |= {saved for _, saved in get_store().saved_cases()}
    if not name or len(name) > 200:
        raise InputError("new case name", "is blank or longer than 200 characters", "type a name")
    if name in taken:
        raise InputError("new case name", f"{name!r} is taken", "choose a name no case has")
    return name


def _valid_current(current: dict | None) -> dict:
    if not current or not current.get("valid"):
        raise InputError("case", "is not valid", "fix the field marked in the form first")
    return current


@callback(
    Output("case-choice", "options"),
    Output("case-choice", "value"),
    Output("current-case", "data", allow_duplicate=True),
    Output("case-save-status", "children"),
    Input("case-save", "n_clicks"),
    State("case-save-name", "value"),
    State("current-case", "data"),
    prevent_initial_call=True,
)
def save_case(clicks, text, current):
    """Store the edited (valid) case under a new name and make it the session's case."""
    if not clicks:  # the button rendered again with the page, not pressed
        return no_update, no_update, no_update, no_update
    try:
        name = _new_name(text)
        data = _renamed(_valid_current(current)["data"], name)
        case_hash = get_store().save_case(name, data)
    except InputError as error:
        return no_update, no_update, no_update, html.Div(f"✘ {error}", className="status-bad")
    label = f"{SAVED_PREFIX}{case_hash}"
    saved = html.Div(f"✔ saved as {name}", className="status-ok")
    return _case_options(), label, _current(label, data, None), saved


@callback(
    Output("case-download", "data"),
    Output("case-save-status", "children", allow_duplicate=True),
    Input("case-download-button", "n_clicks"),
    State("current-case", "data"),
    prevent_initial_call=True,
)
def download_case(clicks, current):
    """The edited (valid) case as "NAME.toml" (the browser makes NAME a safe file name)."""
    if not clicks:
        return no_update, no_update
    try:
        current = _valid_current(current)
    except InputError as error:
        return no_update, html.Div(f"✘ {error}", className="status-bad")
    text = casework.case_toml(current["data"])
    return dcc.send_string(text, f"{current['name']}.toml"), ""
