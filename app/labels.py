"""The human label of a run: its case, the values edited away from the case's shipped file, and
what the run is, e.g. "web-case1 · ω_min = 0.2 rad/s · mk-power design".

The edits compare the run's case with the catalogued file of the same case name (a case saved
under a new name has no file: no edits shown); symbols and units come from the schema
(:func:`app.case_schema.doc_of`).  The run id is never part of a label: pages show it as a
detail.  Labels of a page of store rows come from :meth:`Store.run_details` (law, case hash)
and the case definitions, each case's edits computed once (:data:`_EDITS`).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import pandas as pd

from workbench.numbers import case_json
from workbench.store.keys import content_hash, json_safe
from workbench.tomlfile import read_toml

from . import casework
from .case_schema import FREE_UNIT, doc_of

#: Edits named in a label; further ones are counted ("+2 more edits").
MAX_EDITS = 3
#: Run kinds whose label names their law.
LAW_KINDS = ("fit", "design", "robust")
#: Longest text value shown in a label (longer ones end in "…").
MAX_TEXT = 16
#: Case hash -> the case's edits (cases never change once stored).
_EDITS: dict[str, tuple[str, ...]] = {}


@lru_cache(maxsize=1)
def shipped_cases() -> dict[str, dict[str, Any]]:
    """Case name -> the values (:func:`app.casework.leaves`) of the catalogued file of that
    name (the first file of a name, in catalogue order)."""
    files: dict[str, dict[str, Any]] = {}
    for label, path in casework.catalogue().items():
        data = case_json(read_toml(path), label)
        files.setdefault(casework.case_name(data), casework.leaves(data))
    return files


def _value_text(value: Any) -> str:
    if value is None:
        return "default"
    if isinstance(value, float):
        return f"{value:.6g}"
    text = casework.as_text(value)
    return text if len(text) <= MAX_TEXT else text[: MAX_TEXT - 1] + "…"


def _edit_text(kind: str, path: str, value: Any) -> str:
    doc = doc_of(kind, path)
    unit = "" if value is None or doc.unit in ("-", FREE_UNIT) else f" {doc.unit}"
    return f"{doc.symbol} = {_value_text(value)}{unit}"


def edits_of(case: dict[str, Any]) -> tuple[str, ...]:
    """Each value of ``case`` that differs from its shipped file, as "symbol = value unit" (a
    value the edit removed reads "= default"); none for a case without a file."""
    base = shipped_cases().get(casework.case_name(case))
    if base is None:
        return ()
    mine = casework.leaves(case_json(case))
    kind = casework.case_kind(case)
    paths = [*mine, *(path for path in base if path not in mine)]
    return tuple(
        _edit_text(kind, path, mine.get(path)) for path in paths if mine.get(path) != base.get(path)
    )


def _cached_edits(case_hash: str, case: dict[str, Any]) -> tuple[str, ...]:
    if case_hash not in _EDITS:
        _EDITS[case_hash] = edits_of(case)
    return _EDITS[case_hash]


def what_of(kind: str, law: str | None) -> str:
    """What the run is: "mk-power design", "mk fit", "solve", "simulate"."""
    return f"{law} {kind}" if law and kind in LAW_KINDS else kind


def compose(case_name: str, edits: Sequence[str], what: str) -> str:
    """The label from its parts: "case · edit · edit · edit · +N more edits · what"."""
    shown = list(edits[:MAX_EDITS])
    if len(edits) > MAX_EDITS:
        more = len(edits) - MAX_EDITS
        shown.append(f"+{more} more edit{'s' if more > 1 else ''}")
    return " · ".join([case_name or "unnamed", *shown, what])


def record_law(record) -> str | None:
    """The law a run names: its payload's, else its options' (a robust run's law key)."""
    law = (record.payload or {}).get("law") or (record.options or {}).get("law")
    return str(law) if isinstance(law, str) else None


def record_edits(record) -> tuple[str, ...]:
    case = record.case or {}
    return _cached_edits(content_hash(json_safe(case)), case)


def run_label(record) -> str:
    """A stored run's label (legends, headings, pickers)."""
    what = what_of(record.kind, record_law(record))
    return compose(record.case_name, record_edits(record), what)


def run_title(record) -> str:
    """The label without its case name: the edits and what the run is."""
    return " · ".join([*record_edits(record)[:MAX_EDITS], what_of(record.kind, record_law(record))])


def distinct(labels: Sequence[str]) -> list[str]:
    """The labels with repeats numbered ("… #2", "… #3"), never told apart by run id."""
    seen: dict[str, int] = {}
    out = []
    for label in labels:
        seen[label] = seen.get(label, 0) + 1
        out.append(label if seen[label] == 1 else f"{label} #{seen[label]}")
    return out


def labelled_rows(frame: pd.DataFrame, store) -> pd.DataFrame:
    """A ``store.query`` frame with "label", "law", "verdict" and "verdicts" columns (from
    :meth:`Store.run_details`; the case definitions read only for cases not seen before)."""
    if frame.empty:
        return frame.assign(label=[], law=[], verdict=[], verdicts=[])
    details = store.run_details(list(frame["run_id"])).set_index("run_id")
    details = details.astype(object).where(details.notna(), None)
    hashes = [h for h in dict.fromkeys(details["case_hash"]) if h not in _EDITS]
    for case_hash, case in store.case_definitions(hashes).items():
        _cached_edits(case_hash, case or {})
    rows = frame.join(details, on="run_id")
    labels = [
        compose(row.case_name, _EDITS.get(row.case_hash, ()), what_of(row.kind, row.law))
        for row in rows.itertuples()
    ]
    return rows.assign(label=labels)
