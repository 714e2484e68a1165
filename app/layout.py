"""The frame shared by every page: top bar, the current case, navigation and small widgets."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any
from urllib.parse import parse_qs, urlencode

import dash
from dash import Input, Output, callback, dcc, html

from .labels import distinct, labelled_rows
from .records import recent_runs
from .store_access import get_store

#: (path, title) of the pages in the order of the top bar.
PAGES = (
    ("/", "Cases"),
    ("/run", "Run"),
    ("/runs", "Runs"),
    ("/trajectories", "Trajectories"),
    ("/compare", "Compare"),
    ("/evidence", "Evidence"),
    ("/laws", "Laws"),
    ("/web", "Web"),
    ("/export", "Export"),
)


#: Pages that do not read ``?runs=``: their top-bar links never carry it.
WITHOUT_RUNS = ("/", "/run", "/runs")
#: The frame's view of the address bar: pages write their state into its search string
#: (refresh=False: the address changes, the page is not rendered again).
URL = "frame-url"


def frame() -> html.Div:
    """The app layout: the bar, the session's current case and selection, the page."""
    links = [dcc.Link(title, href=path, id=f"nav-{title.lower()}") for path, title in PAGES]
    return html.Div(
        [
            html.Div(
                [html.Span("Spin-web workbench", className="brand"), *links], className="topbar"
            ),
            dcc.Location(id=URL, refresh=False),
            dcc.Store(id="current-case", storage_type="session"),
            html.Div(dash.page_container, className="page"),
        ]
    )


#: What an empty page says (instead of blank axes).
NO_RUNS = "no runs chosen: tick runs on the Runs page, or solve a case on the Run page"
#: The Runs grid without rows: with filters, and without; the Cases list on an empty store.
NO_MATCH = "no runs match the filters ({}): clear them in the column menus"
NO_RUNS_STORED = (
    "no runs stored yet: solve, fit or design a case on the Run page (or run `make demo`)"
)
NO_STORED_CASES = (
    "no saved or stored cases yet: the list holds the shipped case files; edit one and "
    "save it as a new case, or run it on the Run page"
)
NOTHING_TO_DRAW = (
    "nothing to draw: the chosen runs store no time histories (a robustness study's results "
    "are on the Laws page)"
)


def notice(text: str, element_id: str = "page-notice") -> html.P:
    """A page's what-to-do line where it has nothing to show (class "notice")."""
    return html.P(text, id=element_id, className="notice muted")


def table(rows: Sequence[Mapping[str, Any]], table_id: str | None = None) -> html.Table:
    """A small static HTML table (numbers to 6 significant digits)."""
    rows = list(rows)
    columns = list(dict.fromkeys(key for row in rows for key in row))

    def cell(value: Any) -> str:
        if isinstance(value, float):
            return f"{value:.6g}" if value == value else "—"  # NaN: the row has no such value
        return "" if value is None else str(value)

    head = html.Tr([html.Th(column) for column in columns])
    body = [html.Tr([html.Td(cell(row.get(column))) for column in columns]) for row in rows]
    props = {"id": table_id} if table_id else {}
    return html.Table([html.Thead(head), html.Tbody(body)], className="simple", **props)


def run_options(frame_rows) -> list[dict[str, str]]:
    """Dropdown options "label · status" (:mod:`app.labels`; repeats numbered) from a
    store.query DataFrame, the run id as the option's tooltip."""
    rows = labelled_rows(frame_rows, get_store())
    return [
        {"label": f"{label} · {row.status}", "value": row.run_id, "title": f"run {row.run_id}"}
        for label, row in zip(distinct(list(rows["label"])), rows.itertuples(), strict=True)
    ]


def run_picker(
    label: str,
    picker_id: str,
    chosen: Sequence[str],
    kinds: Sequence[str] | None = None,
    extra: Sequence[Any] = (),
    multi: bool = True,
) -> html.Div:
    """A page's run choice: a panel with a labelled dropdown of the chosen and recent runs (of
    ``kinds``), the chosen ones selected (the first only where ``multi`` is off), then ``extra``."""
    value = list(chosen) if multi else (chosen[0] if chosen else None)
    dropdown = dcc.Dropdown(
        id=picker_id, options=run_options(recent_runs(chosen, kinds)), value=value, multi=multi
    )
    return html.Div([html.Label(label), dropdown, *extra], className="panel")


def split_ids(text: str | None) -> list[str]:
    """Run ids from a ``?runs=a,b`` query value."""
    return [part for part in (text or "").split(",") if part]


def runs_search(run_ids: Sequence[str] | str | None, **more: str | None) -> str:
    """The search string "?runs=a,b" (and ``more`` keys that have a value; "" for none)."""
    ids = [run_ids] if isinstance(run_ids, str) else list(run_ids or [])
    query = {"runs": ",".join(ids), **more}
    kept = {key: value for key, value in query.items() if value}
    return "?" + urlencode(kept, safe=",") if kept else ""


@callback(
    [Output(f"nav-{title.lower()}", "href") for _, title in PAGES],
    Input(URL, "search"),
)
def keep_runs_in_links(search):
    """Top-bar links to the pages that read runs carry the current address's ``?runs=``."""
    runs = parse_qs((search or "").lstrip("?")).get("runs", [""])[0]
    query = runs_search(split_ids(runs))
    return [path if path in WITHOUT_RUNS else path + query for path, _ in PAGES]


def keep_choice_in_url(picker_id: str) -> None:
    """Write the runs chosen in ``picker_id`` into the address bar (``?runs=``), so that the
    address of a view reproduces it and the top-bar links carry the choice."""

    @callback(
        Output(URL, "search", allow_duplicate=True),
        Input(picker_id, "value"),
        prevent_initial_call=True,
    )
    def choice_to_url(run_ids):
        return runs_search(run_ids)
