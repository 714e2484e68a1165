"""Export: download the control-law parameter tables of the chosen fit runs (CSV, JSON, LaTeX,
XLSX)."""

from __future__ import annotations

import dash
from dash import Input, Output, State, callback, dcc, html

from workbench.errors import InputError

from ..export_tables import FORMATS, parameter_table, table_bytes
from ..layout import run_options, split_ids, table
from ..records import load_records, recent_runs


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    return html.Div(
        [
            html.H2("Export"),
            html.Div(
                [
                    html.Label("Fit runs"),
                    dcc.Dropdown(
                        id="export-runs",
                        options=run_options(recent_runs(chosen, ("fit",))),
                        value=chosen,
                        multi=True,
                    ),
                    html.Label("Format"),
                    dcc.RadioItems(
                        id="export-format", options=list(FORMATS), value="csv", inline=True
                    ),  # fmt: skip
                    html.Button("Download", id="export-download-button", n_clicks=0),
                    dcc.Download(id="export-download"),
                ],
                className="panel",
            ),
            html.Div(id="export-preview", className="panel"),
        ]
    )


dash.register_page(__name__, path="/export", title="Export", name="Export", layout=layout)


@callback(Output("export-preview", "children"), Input("export-runs", "value"))
def preview(run_ids):
    try:
        frame = parameter_table(load_records(run_ids or []))
    except InputError as error:
        return html.Span(str(error), className="status-bad")
    if frame.empty:
        return html.P("Choose fit runs above.", className="muted")
    return table(frame.assign(run_id=frame["run_id"].str[:8]).to_dict("records"), "export-table")


@callback(
    Output("export-download", "data"),
    Input("export-download-button", "n_clicks"),
    State("export-runs", "value"),
    State("export-format", "value"),
    prevent_initial_call=True,
)
def download(_clicks, run_ids, fmt):
    frame = parameter_table(load_records(run_ids or []))
    content = table_bytes(frame, fmt)
    return dcc.send_bytes(content, f"law-parameters.{fmt}", type=FORMATS[fmt])
