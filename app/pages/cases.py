"""Cases: choose a case file, a stored case or an upload; edit it with messages beside each field;
read its problem as equations.  The edited case becomes the session's current case."""

from __future__ import annotations

import hashlib

import dash
from dash import ALL, Input, Output, State, callback, ctx, dcc, html, no_update

from workbench.errors import InputError

from .. import casework
from ..equations import case_equations
from ..store_access import get_store

DEFAULT_CASE = "cases/yoyo.toml"
STORED_PREFIX = "stored:"


def _stored_options() -> list[dict[str, str]]:
    """The latest stored run of each case name (at most 50 names)."""
    frame = get_store().query(limit=200, metrics=False)
    latest = frame.drop_duplicates("case_name").head(50)
    return [
        {
            "label": f"stored: {row.case_name} ({row.kind} {row.run_id[:8]})",
            "value": f"{STORED_PREFIX}{row.run_id}",
        }
        for row in latest.itertuples()
    ]


def layout(**_query) -> html.Div:
    files = [{"label": label, "value": label} for label in casework.catalogue()]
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
                                        options=files + _stored_options(),
                                        value=DEFAULT_CASE,
                                        clearable=False,
                                        persistence=True,
                                        persistence_type="session",
                                    ),
                                    dcc.Upload(
                                        html.Button("Upload a case file (TOML, ≤ 64 kB)"),
                                        id="case-upload",
                                        max_size=casework.MAX_UPLOAD_BYTES,
                                        accept=".toml,text/plain",
                                        style={"marginTop": "0.5rem"},
                                    ),
                                    html.Div(id="case-status", style={"marginTop": "0.5rem"}),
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


def _form(data: dict) -> list:
    """Fieldsets of inputs, one per case section, each input with its message span."""
    sections: dict[str, list] = {}
    for field in casework.editable_fields(data):
        key = {"type": "case-field", "path": field.path, "text": int(field.is_text)}
        sections.setdefault(field.section, []).append(
            html.Div(
                [
                    html.Label(field.label, htmlFor=field.path),
                    dcc.Input(
                        id=key,
                        value=field.text,
                        placeholder=field.placeholder,
                        type="text",
                        debounce=True,
                        size="24",
                    ),
                    html.Span(
                        id={"type": "case-message", "path": field.path}, className="field-message"
                    ),
                ],
                className="field",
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
    return {
        "label": label,
        "name": casework.case_name(data),
        "kind": casework.case_kind(data),
        "data": data,
        "valid": error is None,
        "message": "" if error is None else str(error),
    }


def _equations(data: dict) -> dcc.Markdown:
    """The case's problem as equations (MathJax typesets them once they are in the page).

    The id follows the text: an edited case gets a new Markdown component, typeset afresh
    (MathJax replaces the formulas' DOM, so an updated Markdown would keep showing the old)."""
    text = case_equations(data)
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    return dcc.Markdown(text, mathjax=True, id=f"case-equations-{digest}")


@callback(
    Output("case-form", "children"),
    Output("case-status", "children"),
    Output("current-case", "data"),
    Output("case-equations", "children"),
    Input("case-choice", "value"),
    Input("case-upload", "contents"),
    State("case-upload", "filename"),
    State("current-case", "data"),
)
def load_case(label, contents, filename, current):
    """A case from the list (or the session's edited copy of it) or from an upload, with its
    equations (in the same response: no second round trip for them)."""
    try:
        if ctx.triggered_id == "case-upload" and contents:
            label = f"upload:{filename}"
            data = casework.parse_upload(contents, filename or "upload")
        elif current and current.get("label") == label:
            data = current["data"]
        elif label.startswith(STORED_PREFIX):
            data = get_store().load(label.removeprefix(STORED_PREFIX)).case
        else:
            data = casework.read_catalogue_case(label)
    except InputError as error:
        return no_update, html.Div(f"✘ {error}", className="status-bad"), no_update, no_update
    error = casework.validate_case(data)
    form, status = _form(data), _status(data, error, True)
    return form, status, _current(label, data, error), _equations(data)


@callback(
    Output({"type": "case-message", "path": ALL}, "children"),
    Output("case-status", "children", allow_duplicate=True),
    Output("current-case", "data", allow_duplicate=True),
    Output("case-equations", "children", allow_duplicate=True),
    Input({"type": "case-field", "path": ALL, "text": ALL}, "value"),
    State("current-case", "data"),
    prevent_initial_call=True,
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
