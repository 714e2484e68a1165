"""Plotly figures of stored runs: time histories overlaid, events marked, units on every axis.

A run's trajectories come from its :class:`~workbench.store.RunRecord`: a solve has one frame
per phase (columns t, omega, alpha, alpha_dot, M, hamiltonian, ...), a simulation one
"simulation" frame (t, omega, alpha, alpha_dot, torque, L, tension, power, regime), a fit or a
design its "closed_loop" and "optimal" frames, an FE run its history (t, omega, torque, ...).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd
import plotly.graph_objects as go
import plotly.io as pio
from plotly.colors import qualitative

from .labels import distinct, run_label, run_title
from .requirement_lines import requirement_traces

#: Quantity -> (column names it may have, axis title with unit).
QUANTITIES = {
    "omega": (("omega",), "ω [rad/s]"),
    "alpha": (("alpha", "phi"), "α [rad]"),
    "alpha_dot": (("alpha_dot", "phi_dot"), "α̇ [rad/s]"),
    "L": (("L", "length"), "L [m]"),
    "torque": (("torque", "M"), "M [N m]"),
    "power": (("power",), "P = Mω [W]"),
    "tension": (("tension", "max_tension"), "nN [N]"),
}
COLORS = qualitative.Plotly
#: plotly_white's layout (backgrounds, grid lines, fonts) without its per-trace-type defaults for
#: some 25 trace types (heatmap colour scales, 3-D scenes, ...): the pages draw scatter traces
#: only, and each figure carries its template (4.4 of 7.2 kB, and its validation, saved).
TEMPLATE = go.layout.Template(layout=pio.templates["plotly_white"].layout)
#: Titles sit just above the plot area, below the plot toolbar (which takes the figure's top
#: 30 px, right-aligned), so that the toolbar never covers a title.
TEMPLATE.layout.title.update(y=1, yref="paper", yanchor="bottom", pad={"b": 10})
LAYOUT = {"template": TEMPLATE, "font": {"size": 13}, "margin": {"l": 70, "r": 20, "t": 60}}


def file_stem(text: str) -> str:
    """A file name part from a label: lower-case letters, digits, dots and dashes only."""
    return re.sub(r"[^a-z0-9.]+", "-", text.lower()).strip("-.") or "figure"


def graph_config(name: str) -> dict:
    """dcc.Graph's ``config``: the toolbar's image download saves "NAME.png" (NAME made a file
    name part by part: "web-case1_mk-power-design_omega"), a second toolbar button (added to
    every plot by assets/svg_download.js) saves "NAME.svg"; no plotly logo."""
    filename = "_".join(file_stem(part) for part in name.split("_"))
    return {"displaylogo": False, "toImageButtonOptions": {"filename": filename, "format": "png"}}


def figure_name(what: str, records: Sequence) -> str:
    """A figure's file name: the view, then the runs' case and title ("compare_web-case1_
    mk-power-designed-for-effort_..."; at most three runs named, then "and-N-more")."""
    named = [f"{record.case_name}-{run_title(record)}" for record in records[:3]]
    more = [f"and-{len(records) - 3}-more"] if len(records) > 3 else []
    return "_".join(file_stem(part) for part in [what, *named, *more])


def column(frame: pd.DataFrame, quantity: str) -> pd.Series | None:
    """The frame's column for a quantity (power derived as M ω when absent), None if missing."""
    if quantity not in QUANTITIES:
        return frame[quantity] if quantity in frame else None
    for name in QUANTITIES[quantity][0]:
        if name in frame:
            return frame[name]
    if quantity == "power":
        torque, omega = column(frame, "torque"), column(frame, "omega")
        if torque is not None and omega is not None:
            return torque * omega
    return None


def series_of(record) -> list[tuple[str, pd.DataFrame]]:
    """(label, frame) of each time history of a run that has a time column ``t``."""
    return [(name, frame) for name, frame in record.trajectories.items() if "t" in frame]


def event_times(record) -> list[tuple[float, str]]:
    """(t, label) of the phase switch and the events of a run."""
    events: list[tuple[float, str]] = []
    switch = record.metrics.get("switch_time")
    if switch is not None and np.isfinite(switch):
        events.append((float(switch), "phase switch"))
    listed = record.payload.get("events") or record.payload.get("summary", {}).get("events") or []
    for event in listed:
        if isinstance(event, dict) and "t" in event:
            text = event.get("regime") if event.get("kind") == "regime" else event.get("kind")
            events.append((float(event["t"]), str(text or "event")))
    if not events:
        for _, frame in series_of(record):
            if "regime" in frame and len(frame) > 1:
                regime = frame["regime"].astype(str).to_numpy()
                changes = np.flatnonzero(regime[1:] != regime[:-1]) + 1
                events += [(float(frame["t"].iloc[i]), f"→ {regime[i]}") for i in changes]
    return events


def other_columns(records: Sequence) -> list[str]:
    """States and controls of problems that are not the spin web (benchmark OCPs)."""
    names: list[str] = []
    for record in records:
        for _, frame in series_of(record):
            for name in frame.columns:
                skip = name == "t" or name.startswith(("costate_", "switching_", "hamiltonian"))
                if not skip and name not in names and pd.api.types.is_numeric_dtype(frame[name]):
                    names.append(name)
    return names


def axis_title(quantity: str) -> str:
    return QUANTITIES[quantity][1] if quantity in QUANTITIES else f"{quantity} [case units]"


def hover_template(title: str) -> str:
    """Hover text with units from an axis title: "t = 12.5 s, ω = 0.93 rad/s" from
    "ω [rad/s]" (the run's label as the hover box's name)."""
    symbol, _, unit = title.partition(" [")
    unit = unit.rstrip("]")
    unit = "" if unit in ("", "-") else f" {unit}"
    return f"t = %{{x:.5g}} s, {symbol} = %{{y:.6g}}{unit}<extra>%{{fullData.name}}</extra>"


def short_id(record) -> str:
    return str(record.run_id)[:8]


#: The histories of fits and designs that are the OCP's optimal solution (drawn once per
#: distinct solution, black dashed, whatever the number of laws fitted or designed to it).
OPTIMAL = "optimal"
OPTIMAL_LINE = {"color": "black", "dash": "dash"}


def _optimal_key(frame: pd.DataFrame) -> int:
    """Identity of an optimal solution (its distinct t and ω samples, in any row order), so
    that copies draw once: a solve's phases (their junction sample twice) are the optimal
    history of a law fitted or designed to it (the junction once)."""
    samples = frame[[name for name in ("t", "omega") if name in frame]].drop_duplicates()
    return int(pd.util.hash_pandas_object(samples, index=False).sum())


def _drawn_solves(records: Sequence) -> set[int]:
    """The optimal solutions among the runs themselves (solves, drawn in their colour)."""
    solves = [[frame for _, frame in series_of(r)] for r in records if r.kind == "solve"]
    return {_optimal_key(pd.concat(frames)) for frames in solves if frames}


def overlay_histories(records: Sequence) -> list[dict]:
    """(name, frame, line, group) of each history to draw: every run's own histories in the
    run's colour (solid, dash, ... per history), each distinct optimal solution once (none
    where it is a solve among the runs)."""
    dashes = ("solid", "dash", "dot", "dashdot")
    histories, seen = [], _drawn_solves(records)
    labels = distinct([run_label(record) for record in records])
    for index, record in enumerate(records):
        color = COLORS[index % len(COLORS)]
        own = [(name, frame) for name, frame in series_of(record) if name != OPTIMAL]
        for number, (name, frame) in enumerate(own):
            line = {"color": color, "dash": dashes[number % len(dashes)]}
            histories.append(
                {
                    "name": f"{labels[index]} · {name}",
                    "frame": frame,
                    "line": line,
                    "group": f"{record.run_id}-{name}",
                }
            )
        frame = record.trajectories.get(OPTIMAL)
        if record.kind in ("fit", "design") and frame is not None and "t" in frame:
            key = _optimal_key(frame)
            if key not in seen:
                seen.add(key)
                histories.append(
                    {
                        "name": f"optimal solution · {record.case_name}",
                        "frame": frame,
                        "line": OPTIMAL_LINE,
                        "group": f"optimal-{key}",
                    }
                )
    return histories


def stacked_axes(titles: Sequence[str], gap: float = 0.03) -> dict:
    """Layout axes titled ``titles`` stacked top to bottom on one shared time axis."""
    height = (1 - gap * (len(titles) - 1)) / len(titles)
    layout = {}
    for number, title in enumerate(titles, start=1):
        top = 1 - (number - 1) * (height + gap)
        suffix = "" if number == 1 else str(number)
        layout[f"yaxis{suffix}"] = {
            "domain": [max(top - height, 0.0), top],  # rounding may dip below 0
            "title": title,
            "anchor": f"x{suffix}",
        }
        layout[f"xaxis{suffix}"] = {"anchor": f"y{suffix}", "showticklabels": number == len(titles)}
        if number > 1:
            layout[f"xaxis{suffix}"]["matches"] = "x"
    layout[f"xaxis{'' if len(titles) == 1 else len(titles)}"]["title"] = "t [s]"
    return layout


#: Most points sent to the browser per trace (an even stride through the samples, last kept):
#: enough for a readable curve, and it keeps page renders short with long simulations.
MAX_POINTS_PER_TRACE = 2000


def thinned(values: np.ndarray) -> np.ndarray:
    """Every k-th sample (and the last) so that at most MAX_POINTS_PER_TRACE remain."""
    if len(values) <= MAX_POINTS_PER_TRACE:
        return values
    stride = -(-len(values) // MAX_POINTS_PER_TRACE)
    picked = values[::stride]
    return picked if (len(values) - 1) % stride == 0 else np.append(picked, values[-1:])


def overlay_figure(
    records: Sequence, quantities: Iterable[str] | None = None, limits: bool = False
) -> go.Figure:
    """The chosen quantities against time, one row each, every run and history overlaid;
    dotted vertical lines mark each run's phase switch and events; with ``limits``, the
    requirement limits of fits and designs (:func:`app.requirement_lines.requirement_traces`)."""
    wanted = list(quantities or QUANTITIES)
    present = [
        q
        for q in wanted
        if any(column(frame, q) is not None for r in records for _, frame in series_of(r))
    ]
    rows = present or other_columns(records) or ["omega"]
    traces, shapes, notes = [], [], []
    for history in overlay_histories(records):
        frame, shown = history["frame"], False
        for row, quantity in enumerate(rows, start=1):
            values = column(frame, quantity)
            if values is None:
                continue
            suffix = "" if row == 1 else str(row)
            traces.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": thinned(frame["t"].to_numpy()),
                    "y": thinned(values.to_numpy()),
                    "xaxis": f"x{suffix}",
                    "yaxis": f"y{suffix}",
                    "line": history["line"],
                    "name": history["name"],
                    "hovertemplate": hover_template(axis_title(quantity)),
                    "legendgroup": history["group"],
                    "showlegend": not shown,
                }
            )
            shown = True
    if limits:
        traces += requirement_traces(records, rows)
    for index, record in enumerate(records):
        color = COLORS[index % len(COLORS)]
        for t, text in event_times(record):
            shapes.append(
                {
                    "type": "line",
                    "xref": "x",
                    "yref": "paper",
                    "x0": t,
                    "x1": t,
                    "y0": 0,
                    "y1": 1,
                    "line": {"color": color, "dash": "dot", "width": 1},
                }
            )
            notes.append(
                {
                    "x": t,
                    "xref": "x",
                    "y": 1.0,
                    "yref": "paper",
                    "text": text,
                    "showarrow": False,
                    "textangle": -90,
                    "xanchor": "right",
                    "yanchor": "top",
                    "font": {"size": 10, "color": color},
                }
            )
    layout = {
        **stacked_axes([axis_title(quantity) for quantity in rows]),
        "shapes": shapes,
        "annotations": notes,
        "height": max(320, 210 * len(rows)),
        "title": {"text": "Time histories (dotted lines: phase switch and events)"},
        "legend": {"orientation": "h", "y": -0.08},
        **LAYOUT,
    }
    return go.Figure({"data": traces, "layout": layout})


def hamiltonian_figure(record) -> go.Figure:
    """H(t) of a solve per phase (constant for an autonomous problem with free switch)."""
    fig = go.Figure()
    for name, frame in series_of(record):
        if "hamiltonian" in frame:
            fig.add_scatter(x=frame["t"], y=frame["hamiltonian"], mode="lines+markers", name=name)
    fig.update_layout(
        title=f"Hamiltonian of {run_label(record)}",
        xaxis_title="t [s]",
        yaxis_title="H [cost per second, case units]",
        height=320,
        **LAYOUT,
    )
    return fig
