"""Runs: the stored runs in an AG Grid whose rows come one block at a time from ``store.query``
and ``store.count`` (paging, sorting and filtering happen in the database, never a full table
dump), each named by its label with its law and verdict, the run id a detail column; tick runs
to compare them, read their laws or export them."""

from __future__ import annotations

from urllib.parse import urlencode

import dash
import dash_ag_grid as dag
from dash import Input, Output, callback, dcc, html, no_update

from ..run_table import FILTERABLE, FIXED, METRICS, PAGE_SIZE, SORTABLE, runs_block

NUMBER = {"function": "params.value == null ? '' : d3.format('.6~g')(params.value)"}
WIDTHS = {
    "label": 380,
    "law": 120,
    "verdict": 230,
    "run_id": 150,
    "created": 175,
    "kind": 115,
    "status": 135,
    "case_name": 150,
}
#: Columns whose whole text shows as a tooltip (cells cut long text short).
TOOLTIPS = ("label", "verdict", "message")


def _column(name: str) -> dict:
    column = {"field": name, "headerName": name.replace("_", " "), "sortable": name in SORTABLE}
    column["width"] = WIDTHS.get(name, 130)
    if name in FILTERABLE:
        column["filter"] = "agTextColumnFilter"
        column["filterParams"] = {"filterOptions": ["equals"], "maxNumConditions": 1}
    if name in METRICS:
        column["valueFormatter"] = NUMBER
    if name == "message":
        column["width"] = 260
    if name in TOOLTIPS:
        column["tooltipField"] = name
    return column


def layout(**_query) -> html.Div:
    return html.Div(
        [
            html.H2("Runs"),
            html.P(
                "Sort by a column header; filter kind, status or case by an exact value (header "
                "menu); tick runs to compare them.",
                className="muted",
            ),
            html.Div(id="runs-count", className="muted"),
            dag.AgGrid(
                id="runs-grid",
                columnDefs=[_column(name) for name in (*FIXED, *METRICS)],
                rowModelType="infinite",
                getRowId="params.data.run_id",
                dashGridOptions={
                    "pagination": True,
                    "paginationPageSize": PAGE_SIZE,
                    "paginationPageSizeSelector": False,
                    "cacheBlockSize": PAGE_SIZE,
                    "maxBlocksInCache": 4,
                    "rowSelection": {"mode": "multiRow", "headerCheckbox": False},
                },
                style={"height": "760px"},
            ),
            html.Div(
                [
                    dcc.Link("Compare selected runs", id="runs-compare", href="/compare"),
                    dcc.Link("Laws of the selected runs", id="runs-laws", href="/laws"),
                    dcc.Link("Export the selected runs", id="runs-export", href="/export"),
                ],
                className="row panel",
            ),
        ]
    )


dash.register_page(__name__, path="/runs", title="Runs", name="Runs", layout=layout)


@callback(
    Output("runs-grid", "getRowsResponse"),
    Output("runs-count", "children"),
    Input("runs-grid", "getRowsRequest"),
)
def serve_rows(request):
    if not request:
        return no_update, no_update
    block = runs_block(request)
    return block, f"{block['rowCount']} runs"


@callback(
    Output("runs-compare", "href"),
    Output("runs-laws", "href"),
    Output("runs-export", "href"),
    Input("runs-grid", "selectedRows"),
)
def selection_links(selected):
    ids = [row["run_id"] for row in selected or [] if row]
    query = "?" + urlencode({"runs": ",".join(ids)}) if ids else ""
    return f"/compare{query}", f"/laws{query}", f"/export{query}"
