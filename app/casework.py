"""Case files for the dashboard: the catalogue, the editable fields (each with its schema unit,
help and choices, :mod:`app.case_schema`), server-side validation and the case as TOML.

Validation goes through the CLI's front door (:func:`workbench.spinweb.case.load_case`), in a
child process within a time and memory budget (:mod:`app.validation`), refusing a case that
names a server-side file: :func:`validate_case` returns its one-line
:class:`~workbench.errors.InputError`, and :func:`field_for_error` finds the form field the error
names.  User text is only ever parsed as a TOML value (:func:`workbench.spinweb.cases.parse_value`),
never evaluated; the session keeps the case as :func:`workbench.numbers.case_json` data (a NaN
rejected, ±inf as "inf"/"-inf"), so what is launched is what was validated.
"""

from __future__ import annotations

import base64
import binascii
import copy
import re
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w

from workbench.errors import InputError
from workbench.numbers import case_json
from workbench.spinweb import case as front_door
from workbench.spinweb.cases import parse_value
from workbench.tomlfile import parse_toml, read_toml

from .case_schema import SECTIONS, FieldDoc, doc_of

ROOT = Path(__file__).resolve().parent.parent
CASE_FOLDERS = (ROOT / "problems" / "cases", ROOT / "problems" / "benchmarks")
#: Largest accepted upload (bytes of TOML); case files are a few kB.
MAX_UPLOAD_BYTES = 64 * 1024
SOURCE = "case"

#: Sections whose numeric schema fields are offered in the form even when the file leaves them
#: at their default (bounds and cost weights of the web problems).
SCHEMA_EXTRAS = ("parameters", "ocp")

#: Kind of case -> the run kinds that fit it (first one is the default).  Robust samples an
#: MK-family law on the hub-coiled model, so a spool case has none.
RUN_KINDS_FOR = {
    "web-ocp": ("solve", "fit", "design", "robust"),
    "spool-ocp": ("solve", "fit", "design"),
    "ocp": ("solve",),
    "fe": ("fe", "simulate"),
    "physics": ("simulate", "robust"),
}
#: A physics case of the spool-coiled model: simulated, or its run is the reference that the
#: spool law is fitted or designed to (the fit and design jobs' spool physics case).
SPOOL_PHYSICS_KINDS = ("simulate", "fit", "design")


def run_kinds(current: dict[str, Any] | None) -> tuple[str, ...]:
    """The kinds of run the session's current case fits (none without a case)."""
    if not current:
        return ()
    model = (current.get("data") or {}).get("model") or {}
    if current.get("kind") == "physics" and model.get("kind") == "spool-coiled":
        return SPOOL_PHYSICS_KINDS
    return RUN_KINDS_FOR.get(current.get("kind"), ())


def case_kind(data: dict[str, Any]) -> str:
    """The case's kind (:func:`workbench.spinweb.case.case_kind`); "unknown" for an unknown
    ``[case] kind``, which :func:`validate_case` reports."""
    try:
        return front_door.case_kind(data)
    except InputError:
        return "unknown"


def case_name(data: dict[str, Any]) -> str:
    """The case's name (``[case].name`` or the benchmark's top-level ``name``)."""
    meta = data.get("case", {})
    return str(meta.get("name") or data.get("name") or "unnamed")


def validate_case(data: dict[str, Any]) -> InputError | None:
    """The CLI loader's error for this case, or None when it is valid (off the request thread,
    bounded: :func:`app.validation.validate_bounded`)."""
    from .validation import validate_bounded

    try:
        data = case_json(data, SOURCE)
    except InputError as error:
        return error
    return validate_bounded(data, SOURCE, CASE_FOLDERS[0])


def catalogue() -> dict[str, Path]:
    """Case files shipped with the workbench: "folder/name.toml" -> path."""
    files = {}
    for folder in CASE_FOLDERS:
        for path in sorted(folder.glob("*.toml")):
            files[f"{folder.name}/{path.name}"] = path
    return files


def read_catalogue_case(label: str) -> dict[str, Any]:
    """Parse a catalogued case file (InputError for an unknown label)."""
    files = catalogue()
    if label not in files:
        raise InputError("case file", f"unknown case {label!r}", "choose one from the list")
    return read_toml(files[label])


def parse_upload(contents: str, filename: str) -> dict[str, Any]:
    """A dcc.Upload data URL as a parsed TOML case (size-limited; InputError when bad)."""
    _, _, encoded = (contents or "").partition(",")
    if len(encoded) > MAX_UPLOAD_BYTES * 4 // 3 + 4:
        raise InputError(filename, f"larger than {MAX_UPLOAD_BYTES // 1024} kB", "upload a case")
    try:
        raw = base64.b64decode(encoded, validate=True)
    except binascii.Error:
        raise InputError(filename, "not a UTF-8 text file", "upload a TOML case file") from None
    return parse_toml(raw, filename)


# --- the editable fields ------------------------------------------------------------------------


@dataclass(frozen=True)
class Field:
    """One editable scalar of a case: its path in the TOML data, its current text and what the
    schema says of it (unit, help, closed set of choices)."""

    path: str  # "parameters/web_mass/value", "phase/0/states/x/initial"
    label: str
    text: str
    is_text: bool  # the value is a string (expressions, names): kept as typed
    doc: FieldDoc
    placeholder: str = ""

    @property
    def section(self) -> str:
        return self.path.split("/")[0]


def as_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _walk(node: Any, path: list[str]) -> list[tuple[list[str], Any]]:
    if isinstance(node, dict):
        items = []
        for key, value in node.items():
            items += _walk(value, [*path, str(key)])
        return items
    if isinstance(node, list) and node and all(isinstance(item, dict) for item in node):
        items = []
        for index, value in enumerate(node):
            items += _walk(value, [*path, str(index)])
        return items
    return [(path, node)]


def _label(path: list[str]) -> str:
    parts = path[:-1] if path[-1] == "value" else path
    return ".".join(parts[1:]) or parts[0]


def leaves(data: dict[str, Any]) -> dict[str, Any]:
    """Every value of a case by its path ("parameters/omega_min": an inline table's ``value``
    under the entry's own path), ``source``/``note`` annotations left out."""
    values = {}
    for path, value in _walk(data, []):
        if path[-1] in {"source", "note"}:
            continue
        parts = path[:-1] if path[-1] == "value" and len(path) > 2 else path
        values["/".join(parts)] = value
    return values


def _numeric(annotation: Any) -> bool:
    """A number field (``float``, ``int``, optionally None), not a bool or a table."""
    kinds = set(typing.get_args(annotation)) - {type(None)} or {annotation}
    return bool(kinds) and kinds <= {float, int}


def editable_fields(data: dict[str, Any]) -> list[Field]:
    """Every scalar of the case (``source``/``note`` annotations excepted), plus the numeric
    schema fields of :data:`SCHEMA_EXTRAS` the file leaves at their default."""
    kind = case_kind(data)
    fields = []
    for path, value in _walk(data, []):
        if len(path) < 2 or path[-1] in {"source", "note"} or isinstance(value, list | dict):
            continue
        text, is_text = as_text(value), isinstance(value, str)
        path_text = "/".join(path)
        fields.append(Field(path_text, _label(path), text, is_text, doc_of(kind, path_text)))
    present = {tuple(field.path.split("/")[:2]) for field in fields}
    for section in SCHEMA_EXTRAS:
        schema = SECTIONS.get(kind, {}).get(section)
        if section not in data or not isinstance(schema, type):
            continue
        for name, info in schema.model_fields.items():
            if (section, name) not in present and _numeric(info.annotation):
                default = "" if info.default is None else as_text(info.default)
                path_text = f"{section}/{name}"
                fields.append(Field(path_text, name, "", False, doc_of(kind, path_text), default))
    return fields


def case_toml(data: dict[str, Any]) -> str:
    """The case as a TOML file (what "Download TOML" writes; :func:`read_toml` reads it back
    to the same data)."""
    return tomli_w.dumps(data)


def _split(path: str) -> list[str | int]:
    return [int(part) if part.isdigit() else part for part in path.split("/")]


def apply_edits(data: dict[str, Any], edits: dict[str, tuple[str, bool]]) -> dict[str, Any]:
    """A copy of ``data`` with each path set from its text (blank text: the schema default).

    Text of a string field stays text; anything else is read as a TOML value (number, bool,
    array); text that is not one stays text, so the validator names the field.
    """
    out = copy.deepcopy(data)
    for path, (text, is_text) in edits.items():
        parts = _split(path)
        text = (text or "").strip()
        if not text and parts[-1] == "value" and len(parts) > 2:
            parts = parts[:-1]  # a blank { value = ... } entry: drop the whole entry
        parent: Any = out
        for part in parts[:-1]:
            parent = parent.setdefault(part, {}) if isinstance(parent, dict) else parent[part]
        if text:
            parent[parts[-1]] = text if is_text else parse_value(text)
        elif isinstance(parent, dict):
            parent.pop(parts[-1], None)
    return out


_TOKEN = re.compile(r"[A-Za-z_][A-Za-z_0-9]*|\d+")


def field_for_error(error: InputError, fields: list[Field]) -> str | None:
    """The path of the field an error names (longest matching prefix), None if none does."""
    where = error.where.removeprefix(f"{SOURCE}: ")
    for field in fields:  # "phase NAME.x" -> "phase[i].x"
        parts = field.path.split("/")
        if len(parts) == 3 and parts[0] == "phase" and parts[2] == "name":
            where = where.replace(f"phase {field.text}.", f"phase[{parts[1]}].")
    tokens = _TOKEN.findall(where.removeprefix("--set "))
    best, best_length = None, 1
    for field in fields:
        parts = field.path.split("/")
        if parts[-1] == "value":
            parts = parts[:-1]
        length = 0
        for mine, theirs in zip(parts, tokens, strict=False):
            if mine != theirs:
                break
            length += 1
        if length > best_length:
            best, best_length = field.path, length
    return best
