"""The Laws page's view of judged laws (fit and design runs): a panel per law (its name,
verdict badge and table, parameters, validation metrics, peaks) and their comparison (a table
of the laws, their closed loops against the optimal solution with the requirement limits,
the trade-off front of design runs: workbench/spinweb/design/designer.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd
from dash import dcc, html

from .figures import (
    LAYOUT,
    column,
    figure_name,
    graph_config,
    overlay_figure,
    short_id,
)
from .labels import run_label, run_title
from .layout import table
from .verdicts import badge, verdict_rows

#: Runs whose closed loop is drawn against the optimal solution and judged.
JUDGED_KINDS = ("fit", "design")


def _parameter_rows(payload: Mapping[str, Any]) -> list[dict[str, Any]]:
    units = payload.get("units", {}) or {}
    sensitivity = payload.get("sensitivity", {}) or {}
    rows = []
    for name, value in (payload.get("parameters", {}) or {}).items():
        row = {"parameter": name, "value": value, "unit": units.get(name, "")}
        entry = sensitivity.get(name) if isinstance(sensitivity, Mapping) else None
        if isinstance(entry, Mapping):  # cost profile of workbench.spinweb.design.sensitivity
            row["d²J/d(ln θ)²"] = entry.get("d2_cost_d_log2")
            row["dJ/d(ln θ)"] = entry.get("d_cost_d_log")
        elif entry is not None:
            row["sensitivity"] = entry
        rows.append(row)
    return rows


def law_panel(record) -> html.Div:
    """A fit or design run: its law's name, verdict badge and table, parameters, metrics."""
    payload = record.payload
    validation = payload.get("validation", {}) or {}
    metrics = [
        {"metric": k, "value": v}
        for k, v in {**validation, **record.metrics}.items()
        if not isinstance(v, Mapping | Sequence) or isinstance(v, str)
    ]
    verdicts = verdict_rows(record)
    judged = [html.H4("Verdicts"), table(verdicts, f"verdicts-{record.run_id}")]
    return html.Div(
        [
            html.H3([f"{run_label(record)} ", badge(record)]),
            html.P(f"{record.case_name} · {record.status}: {record.message}", className="muted"),
            *(judged if verdicts else []),
            html.Div(
                [
                    html.Div(
                        [html.H4("Parameters"), table(_parameter_rows(payload))], className="column"
                    ),
                    html.Div([html.H4("Validation"), table(metrics)], className="column"),
                ],
                className="row",
            ),
            html.P(_peaks(record), className="muted"),
        ],
        className=f"panel law-panel {record.kind}-panel",
    )


def _law_rows(records) -> list[dict[str, Any]]:
    """One row per law: its name, run, case, verdict and the design measures it has."""
    rows = []
    for record in records:
        row = {"law": run_title(record), "run": short_id(record), "case": record.case_name}
        for name in ("effort_ratio", "closeness", "fit_error"):
            if name in record.metrics:
                row[name] = record.metrics[name]
        row["verdict"] = badge(record).children
        rows.append(row)
    return rows


def front_frame(records) -> pd.DataFrame:
    """The trade-off fronts of the runs (their "front" trajectory, else payload rows), each
    row's law named by its run's title."""
    frames = []
    for record in records:
        frame = record.trajectories.get("front")
        if frame is None and record.payload.get("front"):
            frame = pd.DataFrame(record.payload["front"])
        if frame is not None and not frame.empty:
            frames.append(frame.assign(law=run_label(record)))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def laws_comparison(records) -> list:
    """The laws' table, their closed loops with the optimum once and the limits, the front."""
    if not records:
        return []
    from workbench.spinweb.design.front import front_figure

    figure = overlay_figure(records, ("omega", "torque", "power"), limits=True)
    figure.update_layout(title={"text": "Closed loops against the optimal solution (dashed)"})
    parts = [
        html.H3("Laws"),
        table(_law_rows(records), "laws-table"),
        dcc.Graph(
            id="laws-figure", figure=figure, config=graph_config(figure_name("laws", records))
        ),
    ]
    front = front_frame(records)
    if not front.empty:
        fig = front_figure(front).update_layout(height=380, **LAYOUT)
        config = graph_config(figure_name("front", records))
        parts.append(dcc.Graph(id="laws-front", figure=fig, config=config))
    return [html.Div(parts, className="panel laws-comparison")]


def _peaks(record) -> str:
    parts = []
    for name, frame in record.trajectories.items():
        torque, power = column(frame, "torque"), column(frame, "power")
        if torque is not None and power is not None and len(frame):
            parts.append(
                f"{name}: peak torque {torque.abs().max():.4g} N m, "
                f"peak power {power.abs().max():.4g} W"
            )
    return "; ".join(parts)
