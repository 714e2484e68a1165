"""The runs table's data: blocks of rows from ``store.query`` / ``store.count`` (the database
pages, sorts and filters; the dashboard never loads the whole table), each row with its label,
law and verdict (:func:`app.labels.labelled_rows`: the JSON fields of the block's runs only)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from .labels import labelled_rows
from .store_access import get_store
from .verdicts import NOT_JUDGED

PAGE_SIZE = 25
FIXED = ("label", "law", "verdict", "kind", "status", "run_id", "case_name", "created", "message")
METRICS = (
    "objective",
    "omega_min",
    "omega_final",
    "torque_peak",
    "switch_time",
    "max_defect",
    "fit_error",
    "success_rate",
)
#: Columns the database sorts by (``Store.query``'s ``order_by``; a label sorts by its case,
#: law and kind).
SORTABLE = ("label", "law", "verdict", "created", "kind", "status", "case_name", "run_id")
#: Grid column -> ``Store.query`` filter (exact values).
FILTERABLE = {
    "law": "law",
    "verdict": "verdict",
    "kind": "kind",
    "status": "status",
    "case_name": "case",
}
#: Requirements that are met or not (no distance to a limit): named only when they fail.
GATES = ("reaches_final_time",)


def _cell(value):
    if isinstance(value, float):
        return None if math.isnan(value) else value
    if isinstance(value, pd.Timestamp):
        return value.strftime("%Y-%m-%d %H:%M:%S")
    return value


def _tightest(entry: Mapping) -> float:
    """A requirement's margin as a share of its limit (the margin itself at a zero limit)."""
    margin, limit = entry.get("margin"), entry.get("limit")
    if not isinstance(margin, int | float) or not math.isfinite(margin):
        return math.inf
    return margin / abs(limit) if isinstance(limit, int | float) and limit else margin


def verdict_text(verdict: str | None, verdicts: Mapping | None, status: str) -> str:
    """The badge word and the smallest margin: "pass · omega_min +0.0123 rad/s" ("not judged"
    without verdicts; the margin relative to each limit picks the tightest measured
    requirement, a met gate (``GATES``) left out; a unit "1" is left out)."""
    if not isinstance(verdicts, Mapping):
        return NOT_JUDGED
    word = verdict or status
    judged = {
        name: entry
        for name, entry in verdicts.items()
        if isinstance(entry, Mapping)
        and entry.get("measured") is not False
        and not (name in GATES and entry.get("pass"))
    }
    if not judged or min(map(_tightest, judged.values())) == math.inf:
        return word
    name = min(judged, key=lambda key: _tightest(judged[key]))
    entry = judged[name]
    unit = str(entry.get("unit") or "")
    unit = "" if unit in ("1", "-") else f" {unit}"
    return f"{word} · {name} {entry['margin']:+.3g}{unit}"


def request_state(request: Mapping) -> dict[str, str]:
    """The address keys of an AG Grid request's sort ("sort", "order") and exact-value
    filters (``FILTERABLE``'s store names), for the Runs page's URL."""
    state = {}
    sort = (request.get("sortModel") or [None])[0]
    if sort and sort.get("colId") in SORTABLE and sort.get("sort") in ("asc", "desc"):
        state.update(sort=sort["colId"], order=sort["sort"])
    for column, spec in (request.get("filterModel") or {}).items():
        if column in FILTERABLE and spec.get("filter"):
            state[FILTERABLE[column]] = str(spec["filter"])
    return state


def grid_state(query: Mapping[str, str]) -> tuple[dict[str, str], dict[str, dict]]:
    """The inverse of :func:`request_state`: from address keys, the sort ({column: "asc"|
    "desc"}; empty for the default, newest first) and the AG Grid filter model."""
    column, order = query.get("sort"), query.get("order", "asc")
    sort = {column: order} if column in SORTABLE and order in ("asc", "desc") else {}
    model = {
        column: {"filterType": "text", "type": "equals", "filter": str(query[key])}
        for column, key in FILTERABLE.items()
        if query.get(key)
    }
    return sort, model


def runs_block(request: dict, store=None) -> dict:
    """The rows ``startRow``..``endRow`` of an AG Grid request, sorted and filtered by the store."""
    store = store or get_store()
    state = request_state(request)
    order = state.pop("sort", "created")
    descending = state.pop("order", "desc") == "desc"
    filters = {key: state.get(key) for key in FILTERABLE.values()}
    start = int(request.get("startRow") or 0)
    size = max(1, int(request.get("endRow") or start + PAGE_SIZE) - start)
    frame = store.query(**filters, limit=size, offset=start, order_by=order, descending=descending)
    frame = labelled_rows(frame, store)
    frame["verdict"] = [
        verdict_text(row.verdict, row.verdicts, row.status) for row in frame.itertuples()
    ]
    columns = [name for name in (*FIXED, *METRICS) if name in frame.columns]
    rows = [{key: _cell(row[key]) for key in columns} for row in frame.to_dict("records")]
    return {"rowData": rows, "rowCount": store.count(**filters)}
