"""Runs: the stored runs, one page of rows at a time from ``store.query``/``store.count`` (paging,
sorting and filtering happen in the database, never a full table dump); pick runs to compare."""

from __future__ import annotations

import math
from urllib.parse import urlencode

import dash
import pandas as pd
from dash import Input, Output, callback, dash_table, dcc, html

from workbench.store import RUN_KINDS

from ..store_access import get_store

PAGE_SIZE = 25
FIXED = ("run_id", "created", "kind", "status", "case_name", "message")
SORTABLE = ("created", "kind", "status", "case_name", "run_id")
STATUSES = ("ok", "optimal", "infeasible", "not_converged", "diverged", "hub_reversed", "recoiled",
            "error", "timeout")  # fmt: skip
CELL_STYLE = {
    "fontFamily": "DejaVu Sans Mono, monospace",
    "fontSize": 13,
    "maxWidth": "22rem",
    "overflow": "hidden",
    "textOverflow": "ellipsis",
}


def layout(**_query) -> html.Div:
    return html.Div(
        [
            html.H2("Runs"),
            html.Div(
                [
                    dcc.Dropdown(
                        id="runs-kind",
                        options=list(RUN_KINDS),
                        placeholder="kind",
                        style={"width": "12rem"},
                    ),
                    dcc.Dropdown(
                        id="runs-status",
                        options=list(STATUSES),
                        placeholder="status",
                        style={"width": "12rem"},
                    ),
                    dcc.Input(id="runs-case", placeholder="case name", debounce=True, type="text"),
                    html.Span(id="runs-count", className="muted"),
                ],
                className="row panel",
            ),
            dash_table.DataTable(
                id="runs-table",
                page_current=0,
                page_size=PAGE_SIZE,
                page_action="custom",
                sort_action="custom",
                sort_mode="single",
                sort_by=[{"column_id": "created", "direction": "desc"}],
                row_selectable="multi",
                selected_row_ids=[],
                style_table={"overflowX": "auto"},
                style_cell=CELL_STYLE,
            ),
            html.Div(
                [
                    dcc.Link("Compare selected runs", id="runs-compare", href="/trajectories"),
                    dcc.Link("Laws of the selected runs", id="runs-laws", href="/laws"),
                    dcc.Link("Export the selected runs", id="runs-export", href="/export"),
                ],
                className="row panel",
            ),
        ]
    )


dash.register_page(__name__, path="/runs", title="Runs", name="Runs", layout=layout)


def _cell(value):
    if isinstance(value, float):
        return None if math.isnan(value) else float(f"{value:.6g}")
    if isinstance(value, pd.Timestamp):
        return value.strftime("%Y-%m-%d %H:%M:%S")
    return value


def runs_page(page: int, size: int, sort_by, kind, status, case):
    """(rows, columns, page count, total) of one page, computed in the store."""
    store = get_store()
    sort = (sort_by or [{"column_id": "created", "direction": "desc"}])[0]
    order = sort["column_id"] if sort["column_id"] in SORTABLE else "created"
    filters = {"kind": kind or None, "status": status or None, "case": case or None}
    total = store.count(**filters)
    frame = store.query(
        **filters,
        limit=size,
        offset=page * size,
        order_by=order,
        descending=sort["direction"] == "desc",
    )
    metrics = [name for name in frame.columns if name not in (*FIXED, "parent", "key")]
    columns = [
        {"name": name, "id": name, "sortable": name in SORTABLE} for name in (*FIXED, *metrics)
    ]
    rows = [{key: _cell(value) for key, value in row.items()} for row in frame.to_dict("records")]
    for row in rows:
        row["id"] = row["run_id"]
    return rows, columns, max(1, math.ceil(total / size)), total


@callback(
    Output("runs-table", "data"),
    Output("runs-table", "columns"),
    Output("runs-table", "page_count"),
    Output("runs-count", "children"),
    Input("runs-table", "page_current"),
    Input("runs-table", "page_size"),
    Input("runs-table", "sort_by"),
    Input("runs-kind", "value"),
    Input("runs-status", "value"),
    Input("runs-case", "value"),
)
def show_page(page, size, sort_by, kind, status, case):
    rows, columns, pages, total = runs_page(page or 0, size, sort_by, kind, status, case)
    return rows, columns, pages, f"{total} runs"


@callback(
    Output("runs-compare", "href"),
    Output("runs-laws", "href"),
    Output("runs-export", "href"),
    Input("runs-table", "selected_row_ids"),
)
def selection_links(selected):
    query = "?" + urlencode({"runs": ",".join(selected or [])}) if selected else ""
    return f"/trajectories{query}", f"/laws{query}", f"/export{query}"
