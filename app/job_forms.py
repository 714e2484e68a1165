"""The Run page's options form: one field per option of the chosen job, with its default and a
one-line help, and the "Advanced (JSON)" box whose keys override the fields.

Everything comes from the job module (:mod:`workbench.jobs`): ``OPTIONS`` (defaults, whose type
picks the field: a checkbox for a bool, a number input for a number, a dropdown for an option in
``option_choices()``, the registries' closed sets), ``OPTION_HELP`` (the options shown as
fields, with their help; tables are given as JSON) and ``BLANK_TYPES`` (the type of an option
whose default is None: a blank field leaves the default).  A field's text is read as a number
or kept as text, never evaluated; the job checks the values (``checked_options``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from typing import Any

from dash import dcc, html

from workbench.errors import InputError
from workbench.numbers import case_json

#: The pattern-matching id type of the option fields: {"type": FIELD, "kind": ..., "name": ...}.
FIELD = "run-option"
#: An option field's row: name, input, help.
FIELD_STYLE = {
    "display": "grid",
    "gridTemplateColumns": "12rem 14rem 1fr",
    "gap": "0.5rem",
    "alignItems": "center",
    "margin": "0.2rem 0",
}
#: Longest options text read [characters].
MAX_OPTIONS_TEXT = 20_000


@dataclass(frozen=True)
class OptionField:
    """One option of a job as a form field."""

    name: str
    default: Any
    help: str
    choices: tuple[str, ...] = ()
    blank_type: type | None = None

    @property
    def control(self) -> str:
        """ "choice", "bool", "number" or "text"."""
        if self.choices:
            return "choice"
        if isinstance(self.default, bool):
            return "bool"
        number = isinstance(self.default, int | float) or self.blank_type is float
        return "number" if number else "text"


def option_fields(kind: str) -> list[OptionField]:
    """The fields of the ``kind`` job's options (those of its ``OPTION_HELP``, in its order)."""
    from workbench.jobs import job_module

    module = job_module(kind)
    choices = module.option_choices() if hasattr(module, "option_choices") else {}
    blank = getattr(module, "BLANK_TYPES", {})
    return [
        OptionField(name, module.OPTIONS[name], text, choices.get(name, ()), blank.get(name))
        for name, text in getattr(module, "OPTION_HELP", {}).items()
    ]


def _input(kind: str, field: OptionField):
    key = {"type": FIELD, "kind": kind, "name": field.name}
    if field.control == "choice":
        return dcc.Dropdown(
            id=key, options=list(field.choices), value=field.default, clearable=False
        )
    if field.control == "bool":
        return dcc.Checklist(
            id=key, options=[{"label": " yes", "value": "yes"}], value=["yes"] * field.default
        )
    placeholder = "blank: default" if field.default is None else ""
    kind_of_input = "number" if field.control == "number" else "text"
    return dcc.Input(id=key, type=kind_of_input, value=field.default, placeholder=placeholder)


def options_form(kind: str, values: dict[str, Any] | None = None) -> list:
    """The fields of ``kind`` (a value of ``values`` replaces the default shown), or a line
    saying the job takes none or is not available."""
    try:
        fields = option_fields(kind)
    except InputError as error:
        return [html.Div(str(error), className="status-bad")]
    if not fields:
        return [html.Div(f"The {kind} job takes no options.", className="muted")]
    values = values or {}
    rows = []
    for field in fields:
        shown = replace(field, default=values.get(field.name, field.default))
        rows.append(
            html.Div(
                [
                    html.Label(field.name),
                    _input(kind, shown),
                    html.Span(field.help, className="field-help muted"),
                ],
                className="option-field",
                style=FIELD_STYLE,
            )
        )
    return rows


def field_value(field: OptionField, value: Any) -> Any:
    """A field's browser value as the option's value (a checkbox's list as a bool, a blank
    field as the default, a number field's text as a number); InputError when unreadable."""
    if field.control == "bool":
        return bool(value)
    if value is None or isinstance(value, str) and not value.strip():
        return field.default
    if field.control == "number" and isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            raise InputError(
                f"options.{field.name}", f"not a number ({value!r})", "type one"
            ) from None
        if not math.isfinite(number):
            raise InputError(f"options.{field.name}", "must be finite", "type a finite number")
        return int(number) if number.is_integer() and isinstance(field.default, int) else number
    return value.strip() if isinstance(value, str) else value


def parse_options(text: str) -> dict:
    """The advanced box as a JSON object (json.loads; never evaluated), as the jobs check it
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


def job_options(kind: str, fields: dict[str, Any], text: str) -> dict:
    """The options the job gets: the fields that differ from their defaults, then the advanced
    box's keys (which override them)."""
    options = {}
    for field in option_fields(kind):
        if field.name in fields:
            value = field_value(field, fields[field.name])
            if value != field.default:
                options[field.name] = value
    return {**options, **parse_options(text)}
