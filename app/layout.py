"""The frame shared by every page: top bar, the current case, navigation and small widgets."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import dash
from dash import dcc, html

from .labels import distinct, labelled_rows
from .records import recent_runs
from .store_access import get_store

#: (path, title) of the pages in the order of the top bar.
PAGES = (
    ("/", "Cases"),
    ("/run", "Run"),
    ("/runs", "Runs"),
    ("/trajectories", "Trajectories"),
    ("/evidence", "Evidence"),
    ("/laws", "Laws"),
    ("/web", "Web"),
    ("/export", "Export"),
)


def frame() -> html.Div:
    """The app layout: the bar, the session's current case and selection, the page."""
    links = [dcc.Link(title, href=path, id=f"nav-{title.lower()}") for path, title in PAGES]
    return html.Div(
        [
            html.Div(
                [html.Span("Spin-web workbench", className="brand"), *links], className="topbar"
            ),
            dcc.Store(id="current-case", storage_type="session"),
            html.Div(dash.page_container, className="page"),
        ]
    )


def table(rows: Sequence[Mapping[str, Any]], table_id: str | None = None) -> html.Table:
    """A small static HTML table (numbers to 6 significant digits)."""
    rows = list(rows)
    columns = list(dict.fromkeys(key for row in rows for key in row))

    def cell(value: Any) -> str:
        if isinstance(value, float):
            return f"{value:.6g}"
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
