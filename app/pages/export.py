"""Export: download the control-law parameter tables of the chosen fit runs (CSV, JSON, LaTeX,
XLSX), written by the design package's table writers (``workbench.spinweb.design.table``), the same
files ``workbench export`` writes."""

from __future__ import annotations

import tempfile
from pathlib import Path

import dash
from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError
from workbench.spinweb.design.table import FORMATS, table_from_records, write_table

from ..layout import keep_choice_in_url, notice, run_picker, split_ids, table
from ..records import load_records

SUFFIX = {"csv": "csv", "json": "json", "latex": "tex", "xlsx": "xlsx"}
PREVIEW = ("case", "law", "mode", "fitted", "fit_error", "omega_min", "fit_run_id")
NO_FITS = (
    "no fit runs chosen: pick fit runs above, tick them on the Runs page, or fit a law on the "
    "Run page"
)


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    return html.Div(
        [
            html.H2("Export"),
            run_picker(
                "Fit runs",
                "export-runs",
                chosen,
                ("fit",),
                extra=[
                    html.Label("Format"),
                    dcc.RadioItems(
                        id="export-format", options=list(FORMATS), value="csv", inline=True
                    ),
                    html.Button("Download", id="export-download-button", n_clicks=0),
                    html.Span(id="export-message", className="status-bad"),
                    dcc.Download(id="export-download"),
                ],
            ),
            html.Div(preview_content(chosen), id="export-preview", className="panel"),
        ]
    )


dash.register_page(__name__, path="/export", title="Export", name="Export", layout=layout)


def law_table(run_ids):
    """The control-law table of the chosen runs (InputError for a run that is not a fit)."""
    return table_from_records(load_records(run_ids or []))


def table_file(frame, fmt: str) -> bytes:
    """The table written by ``write_table`` in ``fmt``, as bytes."""
    with tempfile.TemporaryDirectory() as folder:
        path = write_table(frame, Path(folder) / f"control-laws.{SUFFIX[fmt]}", fmt)
        return path.read_bytes()


def preview_content(run_ids):
    """The law table of the chosen runs (rendered with the page, and again on a new choice)."""
    if not run_ids:
        return notice(NO_FITS)
    try:
        frame = law_table(run_ids)
    except InputError as error:
        return html.Span(str(error), className="status-bad")
    parameters = [
        name for name in frame.columns if f"{name}_unit" in frame and frame[f"{name}_unit"].any()
    ]
    rows = frame[[*PREVIEW[:4], *parameters, *PREVIEW[4:]]].to_dict("records")
    return table(rows, "export-table")


@callback(
    Output("export-preview", "children"), Input("export-runs", "value"), prevent_initial_call=True
)
def preview(run_ids):
    return preview_content(run_ids)


@callback(
    Output("export-download", "data"),
    Output("export-message", "children"),
    Input("export-download-button", "n_clicks"),
    State("export-runs", "value"),
    State("export-format", "value"),
    prevent_initial_call=True,
)
def download(_clicks, run_ids, fmt):
    try:
        content = table_file(law_table(run_ids), fmt)
    except InputError as error:
        return no_update, str(error)
    return dcc.send_bytes(content, f"control-laws.{SUFFIX[fmt]}"), ""


keep_choice_in_url("export-runs")
