"""Trajectories (the run view): ω, α, α̇, L, M, power and tension of the chosen runs overlaid,
phase switch and events marked; a solve's convergence table and Hamiltonian."""

from __future__ import annotations

import dash
from dash import Input, Output, callback, dcc, html

from workbench.errors import InputError

from ..downloads import register_trajectory_download, trajectory_download_controls
from ..figures import figure_name, graph_config, hamiltonian_figure, overlay_figure, series_of
from ..layout import (
    NO_RUNS,
    NOTHING_TO_DRAW,
    keep_choice_in_url,
    notice,
    run_picker,
    split_ids,
    table,
)
from ..records import load_records


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)
    summary, plot, solves = trajectories_content(chosen)
    return html.Div(
        [
            html.H2("Trajectories"),
            run_picker(
                "Runs to overlay",
                "trajectory-runs",
                chosen,
                extra=[trajectory_download_controls("trajectory")],
            ),
            html.Div(summary, id="trajectory-summary", className="panel"),
            html.Div(plot, id="trajectory-plot"),
            html.Div(solves, id="trajectory-solve"),
        ]
    )


dash.register_page(
    __name__, path="/trajectories", title="Trajectories", name="Trajectories", layout=layout
)


#: Metrics shown in the run summary (when a run has them).
SUMMARY_METRICS = (
    "objective",
    "switch_time",
    "torque_peak",
    "power_peak",
    "omega_min",
    "omega_final",
    "max_defect",
    "hamiltonian_variation",
    "fit_error",
)


def _summary(records) -> list:
    rows = []
    for record in records:
        row = {
            "run": str(record.run_id)[:8],
            "case": record.case_name,
            "kind": record.kind,
            "status": record.status,
        }
        row.update(
            {name: record.metrics[name] for name in SUMMARY_METRICS if name in record.metrics}
        )
        row["message"] = record.message
        rows.append(row)
    return [table(rows, "trajectory-table")] if rows else [notice(NO_RUNS)]


def _solve_details(record) -> list:
    convergence = record.payload.get("convergence") or []
    parts = [html.H3(f"Solve {str(record.run_id)[:8]}: convergence and Hamiltonian")]
    parts.append(
        dcc.Link("Evidence (costates, switching, mesh)", href=f"/evidence?runs={record.run_id}")
    )
    if convergence:
        parts.append(table(convergence))
    if any("hamiltonian" in frame for frame in record.trajectories.values()):
        name = figure_name("hamiltonian", [record])
        parts.append(dcc.Graph(figure=hamiltonian_figure(record), config=graph_config(name)))
    parts.append(dcc.Link("Fit or design a law to this solve", href=f"/run?solve={record.run_id}"))
    return [html.Div(parts, className="panel")]


def overlay_plot(records):
    """The overlay of the runs' histories, or the what-to-do line where none has any."""
    if not records:
        return None
    if not any(series_of(record) for record in records):
        return notice(NOTHING_TO_DRAW, "trajectory-notice")
    config = graph_config(figure_name("trajectories", records))
    return dcc.Graph(id="trajectory-figure", figure=overlay_figure(records), config=config)


def trajectories_content(run_ids):
    """(summary, overlay plot, solve details) of the chosen runs (rendered with the page, and
    again when the choice changes)."""
    try:
        records = load_records(run_ids or [])
    except InputError as error:
        return html.Span(str(error), className="status-bad"), None, []
    solves = [part for r in records if r.kind == "solve" for part in _solve_details(r)]
    return _summary(records), overlay_plot(records), solves


@callback(
    Output("trajectory-summary", "children"),
    Output("trajectory-plot", "children"),
    Output("trajectory-solve", "children"),
    Input("trajectory-runs", "value"),
    prevent_initial_call=True,
)
def show_runs(run_ids):
    return trajectories_content(run_ids)


register_trajectory_download("trajectory", "trajectory-runs")
keep_choice_in_url("trajectory-runs")
