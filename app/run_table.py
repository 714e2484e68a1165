"""The runs table's data: blocks of rows from ``store.query`` / ``store.count`` (the database
pages, sorts and filters; the dashboard never loads the whole table)."""

from __future__ import annotations

import math

import pandas as pd

from .store_access import get_store

PAGE_SIZE = 25
FIXED = ("run_id", "created", "kind", "status", "case_name", "message")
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
SORTABLE = ("created", "kind", "status", "case_name", "run_id")
FILTERABLE = {"kind": "kind", "status": "status", "case_name": "case"}


def _cell(value):
    if isinstance(value, float):
        return None if math.isnan(value) else value
    if isinstance(value, pd.Timestamp):
        return value.strftime("%Y-%m-%d %H:%M:%S")
    return value


def runs_block(request: dict, store=None) -> dict:
    """The rows ``startRow``..``endRow`` of an AG Grid request, sorted and filtered by the store."""
    store = store or get_store()
    sort = (request.get("sortModel") or [{"colId": "created", "sort": "desc"}])[0]
    order = sort["colId"] if sort["colId"] in SORTABLE else "created"
    filters = {"kind": None, "status": None, "case": None}
    for column, spec in (request.get("filterModel") or {}).items():
        if column in FILTERABLE and spec.get("filter"):
            filters[FILTERABLE[column]] = str(spec["filter"])
    start = int(request.get("startRow") or 0)
    size = max(1, int(request.get("endRow") or start + PAGE_SIZE) - start)
    frame = store.query(
        **filters, limit=size, offset=start, order_by=order, descending=sort["sort"] == "desc"
    )
    columns = [name for name in (*FIXED, *METRICS) if name in frame.columns]
    rows = [{key: _cell(row[key]) for key in columns} for row in frame.to_dict("records")]
    return {"rowData": rows, "rowCount": store.count(**filters)}
