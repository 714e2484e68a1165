"""Runs: the stored runs in an AG Grid whose rows come one block at a time from ``store.query``
and ``store.count`` (paging, sorting and filtering happen in the database, never a full table
dump), each named by its label with its law and verdict, the run id a detail column; tick runs
to compare them, read their laws or export them.  The sort, the filters and the ticked runs
live in the address (``/runs?sort=law&order=asc&kind=fit&runs=a,b``; :func:`grid_state`), so
that a copied address reopens the same view; ticks are restored for the runs the grid shows
(``assets/runs_grid.js``)."""

from __future__ import annotations

import re
from urllib.parse import parse_qsl, urlencode

import dash
import dash_ag_grid as dag
from dash import Input, Output, State, callback, dcc, html, no_update

from ..layout import NO_MATCH, NO_RUNS_STORED, URL, notice, runs_search, split_ids
from ..run_table import (
    FILTERABLE,
    FIXED,
    METRICS,
    PAGE_SIZE,
    SORTABLE,
    grid_state,
    request_state,
    runs_block,
)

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
#: A run id (hex; a prefix too): the only text from the address that goes into the grid's
#: tick function's call.
RUN_ID = re.compile(r"[0-9a-f]{1,32}")


def _column(name: str, sort: dict[str, str]) -> dict:
    column = {"field": name, "headerName": name.replace("_", " "), "sortable": name in SORTABLE}
    if name in sort:
        column["sort"] = sort[name]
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


def layout(**query) -> html.Div:
    sort, filters = grid_state(query)
    chosen = split_ids(query.get("runs"))
    ticked = runs_search(chosen)
    ids_text = ",".join(run_id for run_id in chosen if RUN_ID.fullmatch(run_id))
    return html.Div(
        [
            html.H2("Runs"),
            html.P(
                "Sort by a column header; filter law, verdict, kind, status or case by an exact "
                "value (header menu); tick runs to compare them. The address keeps the view.",
                className="muted",
            ),
            html.Div(id="runs-count", className="muted"),
            dag.AgGrid(
                id="runs-grid",
                columnDefs=[_column(name, sort) for name in (*FIXED, *METRICS)],
                filterModel=filters,
                eventListeners={"modelUpdated": [f"tickRunsFromAddress(params, '{ids_text}')"]},
                rowModelType="infinite",
                getRowId="params.data.run_id",
                dashGridOptions={
                    "pagination": True,
                    "paginationPageSize": PAGE_SIZE,
                    "paginationPageSizeSelector": False,
                    "cacheBlockSize": PAGE_SIZE,
                    "maxBlocksInCache": 4,
                    "rowSelection": {"mode": "multiRow", "headerCheckbox": False},
                    "localeText": {"noRowsToShow": "no runs to show: the line above says why"},
                },
                style={"height": "760px"},
            ),
            html.Div(
                [
                    dcc.Link("Compare selected runs", id="runs-compare", href=f"/compare{ticked}"),
                    dcc.Link("Laws of the selected runs", id="runs-laws", href=f"/laws{ticked}"),
                    dcc.Link("Export the selected runs", id="runs-export", href=f"/export{ticked}"),
                ],
                className="row panel",
            ),
        ]
    )


dash.register_page(__name__, path="/runs", title="Runs", name="Runs", layout=layout)


#: The address keys the grid's sort and filters own (the rest, ``runs``, is the selection's).
GRID_KEYS = ("sort", "order", *FILTERABLE.values())


def _search(current: str | None, state: dict[str, str], owned: tuple[str, ...]) -> str:
    """The address's search with its ``owned`` keys replaced by ``state``, the rest kept."""
    kept = {key: value for key, value in parse_qsl((current or "").lstrip("?")) if key not in owned}
    merged = {**kept, **state}
    return "?" + urlencode(merged, safe=",") if merged else ""


@callback(
    Output("runs-grid", "getRowsResponse"),
    Output("runs-count", "children"),
    Output(URL, "search", allow_duplicate=True),
    Input("runs-grid", "getRowsRequest"),
    State(URL, "search"),
    prevent_initial_call=True,
)
def serve_rows(request, search):
    """A block of rows, the count (or what to do when there are none) and the address."""
    if not request:
        return no_update, no_update, no_update
    block = runs_block(request)
    state = request_state(request)
    filters = {key: value for key, value in state.items() if key not in ("sort", "order")}
    if block["rowCount"]:
        count = f"{block['rowCount']} runs"
    elif filters:
        shown = ", ".join(f"{key} = {value}" for key, value in filters.items())
        count = notice(NO_MATCH.format(shown), "runs-notice")
    else:
        count = notice(NO_RUNS_STORED, "runs-notice")
    return block, count, _search(search, state, GRID_KEYS)


@callback(
    Output("runs-compare", "href"),
    Output("runs-laws", "href"),
    Output("runs-export", "href"),
    Output(URL, "search", allow_duplicate=True),
    Input("runs-grid", "selectedRows"),
    State(URL, "search"),
    prevent_initial_call=True,
)
def selection_links(selected, search):
    """The ticked runs in the links and the address (``?runs=``)."""
    ids = [row["run_id"] for row in selected or [] if row]
    query = runs_search(ids)
    state = {"runs": ",".join(ids)} if ids else {}
    return f"/compare{query}", f"/laws{query}", f"/export{query}", _search(search, state, ("runs",))
