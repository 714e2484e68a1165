"""Compare: 2 to 6 runs of compatible kinds (:mod:`app.compare_data`) side by side: their
states and torque overlaid with the optimal solution once and the requirement limits, each
run's difference from a chosen reference run, and one table of parameters, metrics and
verdicts (runs as columns), downloadable as CSV.  The view lives in the address:
``/compare?runs=a,b,c&ref=b`` reopens it."""

from __future__ import annotations

import plotly.graph_objects as go
from dash import Input, Output, State, callback, dcc, html, no_update, register_page

from workbench.errors import InputError

from ..compare_data import (
    DIFFERENCE_QUANTITIES,
    MISSING,
    column_labels,
    comparison_rows,
    compatibility_problem,
    difference_frame,
    difference_title,
    rows_csv,
)
from ..downloads import register_trajectory_download, trajectory_download_controls
from ..figures import (
    COLORS,
    LAYOUT,
    figure_name,
    graph_config,
    hover_template,
    overlay_figure,
    stacked_axes,
)
from ..labels import distinct, run_label
from ..layout import NO_RUNS, URL, run_picker, runs_search, split_ids, table
from ..records import load_records
from ..verdicts import badge

STATES = ("omega", "alpha", "L", "torque")


def layout(runs: str | None = None, ref: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    options, reference, content = comparison_view(chosen, ref)
    return html.Div(
        [
            html.H2("Compare"),
            run_picker(
                "Runs to compare (2 to 6: solve, simulate, fit, design, robust of one model; "
                "fe with fe and simulate)",
                "compare-runs",
                chosen,
                extra=[
                    html.Label("Reference run (the difference plot is each run minus it)"),
                    dcc.Dropdown(
                        id="compare-reference", options=options, value=reference, clearable=False
                    ),
                    html.Div(
                        [
                            html.Button("Download table (CSV)", id="compare-table-button"),
                            dcc.Download(id="compare-table-download"),
                            trajectory_download_controls("compare"),
                        ],
                        className="row",
                    ),
                ],
            ),
            html.Div(content, id="compare-content"),
        ]
    )


register_page(__name__, path="/compare", title="Compare", name="Compare", layout=layout)


def difference_figure(reference, records, name: str) -> dcc.Graph | None:
    """Each run's ω, α, L, M minus the reference's on its time grid (None: nothing in common)."""
    others = [(index, r) for index, r in enumerate(records) if r.run_id != reference.run_id]
    frames = [(index, record, difference_frame(reference, record)) for index, record in others]
    rows = [q for q in DIFFERENCE_QUANTITIES if any(q in frame for _, _, frame in frames)]
    if not rows:
        return None
    labels = distinct([run_label(record) for record in records])
    traces = []
    for index, record, frame in frames:
        for row, quantity in enumerate(rows, start=1):
            if quantity in frame:
                suffix = "" if row == 1 else str(row)
                traces.append(
                    {
                        "type": "scatter",
                        "mode": "lines",
                        "x": frame["t"].to_numpy(),
                        "y": frame[quantity].to_numpy(),
                        "xaxis": f"x{suffix}",
                        "yaxis": f"y{suffix}",
                        "name": labels[index],
                        "hovertemplate": hover_template(difference_title(quantity)),
                        "legendgroup": str(record.run_id),
                        "showlegend": row == 1,
                        "line": {"color": COLORS[index % len(COLORS)]},
                    }
                )
    layout = {
        **stacked_axes([difference_title(quantity) for quantity in rows]),
        "title": {"text": f"Difference from {run_label(reference)} (on its time grid)"},
        "height": max(320, 210 * len(rows)),
        "legend": {"orientation": "h", "y": -0.08},
        **LAYOUT,
    }
    figure = go.Figure({"data": traces, "layout": layout})
    return dcc.Graph(id="compare-difference", figure=figure, config=graph_config(name))


def _verdict_line(records) -> html.Div:
    """Each run's label with its verdict badge."""
    items = [
        html.Span([f"{run_label(record)} ", badge(record)], className="compare-verdict")
        for record in records
    ]
    return html.Div(items, className="row panel", id="compare-verdicts")


def comparison_view(run_ids, reference_id):
    """(reference options, reference id, page content) of the chosen runs: a one-line message
    instead of plots where they cannot be compared."""
    if not run_ids:
        return [], None, html.P(NO_RUNS, className="muted", id="compare-message")
    try:
        records = load_records(run_ids)
    except InputError as error:
        return [], None, html.P(str(error), className="status-bad", id="compare-message")
    labels = distinct([run_label(record) for record in records])
    options = [
        {"label": label, "value": r.run_id} for label, r in zip(labels, records, strict=True)
    ]
    ids = [r.run_id for r in records]
    reference_id = reference_id if reference_id in ids else ids[0]
    problem = compatibility_problem(records)
    if problem:
        return options, reference_id, html.P(problem, className="status-bad", id="compare-message")
    reference = records[ids.index(reference_id)]
    overlay = overlay_figure(records, STATES, limits=True)
    title = "States and torque (the optimal solution once: a solve compared, else black dashed)"
    overlay.update_layout(title={"text": title})
    name = figure_name("compare", records)
    parts = [
        _verdict_line(records),
        dcc.Graph(id="compare-overlay", figure=overlay, config=graph_config(f"{name}_states")),
    ]
    difference = difference_figure(reference, records, f"{name}_difference")
    if difference is None:
        difference = html.P("The runs share no quantity to subtract.", className="muted")
    parts.append(difference)
    parts.append(
        html.Div(
            [
                html.H3("Parameters, metrics and verdicts (runs as columns)"),
                html.P(f"{MISSING}: the run has no such value.", className="muted"),
                table(comparison_rows(records, column_labels(records)), "compare-table"),
            ],
            className="panel",
        )
    )
    return options, reference_id, parts


@callback(
    Output("compare-reference", "options"),
    Output("compare-reference", "value"),
    Output("compare-content", "children"),
    Output(URL, "search", allow_duplicate=True),
    Input("compare-runs", "value"),
    Input("compare-reference", "value"),
    prevent_initial_call=True,
)
def show_comparison(run_ids, reference_id):
    options, reference_id, content = comparison_view(run_ids or [], reference_id)
    return options, reference_id, content, runs_search(run_ids, ref=reference_id)


@callback(
    Output("compare-table-download", "data"),
    Input("compare-table-button", "n_clicks"),
    State("compare-runs", "value"),
    prevent_initial_call=True,
)
def download_table(_clicks, run_ids):
    try:
        records = load_records(run_ids or [])
    except InputError:
        return no_update
    if compatibility_problem(records):
        return no_update
    rows = comparison_rows(records, column_labels(records))
    return dcc.send_string(rows_csv(rows), f"{figure_name('compare', records)}_table.csv")


register_trajectory_download("compare", "compare-runs")
