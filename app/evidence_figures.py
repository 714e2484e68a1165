"""Optimality evidence of a stored solve: costates, Hamiltonian, switching function against the
active control bounds, mesh convergence and the final mesh, each from the stored record.

A solve stores one frame per phase (columns t, the states, the controls, ``costate_<state>``,
``hamiltonian``, ``hamiltonian_terms`` and ``switching_<control>``, see
:meth:`workbench.ps.solution.PhaseSolution.dataframe`) and its summary (payload "summary": the
mesh passes in "mesh_history", per phase the segment "boundaries", "degrees" and
"control_bounds").  Each function returns a figure, or None where the record lacks what it needs.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from workbench.ps.solution import hamiltonian_spread

from .figures import COLORS, LAYOUT, axis_title, series_of, stacked_axes
from .labels import run_label

#: A control within this fraction of its bound range (or of the bound's size where the other
#: bound is infinite) sits on the bound.
ON_BOUND = 1e-5
#: Shading of the nodes where a control sits on its lower / upper bound.
BOUND_SHADE = {"lower": "rgba(31, 119, 180, 0.15)", "upper": "rgba(214, 39, 40, 0.15)"}
#: The dashed line at a corner of the control on the Hamiltonian's plot.
CORNER_LINE = {"color": "darkorange", "dash": "dash", "width": 1}
#: The sign of ∂H/∂u that the minimum principle asks at each bound (H minimised pointwise).
PRINCIPLE = {"lower": "∂H/∂u ≥ 0", "upper": "∂H/∂u ≤ 0"}


def phase_frames(record) -> list[tuple[str, pd.DataFrame]]:
    """(phase name, node frame) of a solve in time order (the store keeps them by name)."""
    frames = [(name, frame) for name, frame in series_of(record) if len(frame)]
    return sorted(frames, key=lambda item: float(item[1]["t"].iloc[0]))


def has_costates(record) -> bool:
    return any(
        any(name.startswith("costate_") for name in frame) for _, frame in phase_frames(record)
    )


def state_names(record) -> list[str]:
    """The states that have stored costates (``costate_<state>`` columns), first phase first."""
    names: list[str] = []
    for _, frame in phase_frames(record):
        names += [c[len("costate_") :] for c in frame if c.startswith("costate_")]
    return list(dict.fromkeys(names))


def _boundary_shapes(record) -> list[dict]:
    """A dotted vertical line at each boundary between two phases."""
    ends = [float(frame["t"].iloc[-1]) for _, frame in phase_frames(record)[:-1]]
    line = {"color": "grey", "dash": "dot", "width": 1}
    return [
        {"type": "line", "xref": "x", "yref": "paper", "x0": t, "x1": t, "y0": 0, "y1": 1}
        | {"line": line}
        for t in ends
    ]


def _axis(row: int) -> dict:
    suffix = "" if row == 1 else str(row)
    return {"xaxis": f"x{suffix}", "yaxis": f"y{suffix}"}


def costate_figure(record) -> go.Figure | None:
    """λ of each state against time, one row per state, one colour per phase."""
    states = state_names(record)
    if not states:
        return None
    traces = []
    for number, (phase, frame) in enumerate(phase_frames(record)):
        for row, state in enumerate(states, start=1):
            if f"costate_{state}" not in frame:
                continue
            traces.append(
                {
                    "type": "scatter",
                    "mode": "lines+markers",
                    "marker": {"size": 3},
                    "x": frame["t"].to_numpy(),
                    "y": frame[f"costate_{state}"].to_numpy(),
                    "line": {"color": COLORS[number % len(COLORS)]},
                    "name": phase,
                    "legendgroup": phase,
                    "showlegend": row == 1,
                    **_axis(row),
                }
            )
    layout = {
        **stacked_axes([f"λ_{state}" for state in states], gap=0.06),
        "shapes": _boundary_shapes(record),
        "height": max(340, 240 * len(states)),
        "title": {"text": f"Costates of {run_label(record)} (dotted: phase boundary)"},
        **LAYOUT,
    }
    return go.Figure({"data": traces, "layout": layout})


def hamiltonian_rows(record) -> list[dict]:
    """Per phase: the spread of H, the largest term it sums and their ratio (the variation),
    from the stored columns, so that the page's number can be checked by hand."""
    rows = []
    for phase, frame in phase_frames(record):
        if "hamiltonian" in frame and "hamiltonian_terms" in frame:
            h, terms = frame["hamiltonian"], frame["hamiltonian_terms"]
            rows.append(
                {
                    "phase": phase,
                    "max H − min H": float(h.max() - h.min()),
                    "largest term |L| + Σ|λᵢfᵢ|": float(terms.max()),
                    "variation": hamiltonian_spread(h, terms),
                }
            )
    return rows


def hamiltonian_variation(record) -> float | None:
    """The largest per-phase spread (what the solve stores as the metric
    ``hamiltonian_variation``), None when the terms H sums were not stored."""
    rows = hamiltonian_rows(record)
    return max([0.0, *(row["variation"] for row in rows)]) if rows else None


def hamiltonian_figure(record) -> go.Figure | None:
    """H at the nodes of each phase, one colour per phase, the recomputed variation in the title,
    the control's corners (where it reaches or leaves a bound) dashed orange."""
    frames = [(phase, frame) for phase, frame in phase_frames(record) if "hamiltonian" in frame]
    if not frames:
        return None
    figure = go.Figure()
    for number, (phase, frame) in enumerate(frames):
        figure.add_scatter(
            x=frame["t"],
            y=frame["hamiltonian"],
            mode="lines+markers",
            marker={"size": 4},
            line={"color": COLORS[number % len(COLORS)]},
            name=phase,
        )
    if control_corners(record):  # a legend entry for the dashed corner lines
        figure.add_scatter(
            x=[None], y=[None], mode="lines", line=CORNER_LINE, name="control corner"
        )
    variation = hamiltonian_variation(record)
    shown = "terms not stored" if variation is None else f"{variation:.3g}"
    figure.update_layout(
        title=f"Hamiltonian H = L + λᵀf (variation {shown})",
        xaxis_title="t [s]",
        yaxis_title="H [cost per second, case units]",
        shapes=_boundary_shapes(record) + _corner_shapes(record),
        height=380,
        **LAYOUT,
    )
    return figure


def control_bounds(record) -> dict[str, dict[str, tuple[float, float]]]:
    """{phase: {control: (lower, upper)}} from the summary (None there = unbounded = ±inf)."""
    phases = (record.payload or {}).get("summary", {}).get("phases") or []
    out = {}
    for entry in phases:
        bounds = entry.get("control_bounds")
        if bounds is not None:
            out[entry["name"]] = {
                name: (
                    -math.inf if pair[0] is None else float(pair[0]),
                    math.inf if pair[1] is None else float(pair[1]),
                )
                for name, pair in bounds.items()
            }
    return out


def bound_side(values: np.ndarray, lower: float, upper: float) -> np.ndarray:
    """Per node "lower", "upper" or "" (inside), within ON_BOUND of the bound's scale."""
    finite = [b for b in (lower, upper) if math.isfinite(b)]
    if len(finite) == 2:
        scale = upper - lower
    else:
        scale = max([abs(b) for b in finite] + [float(np.max(np.abs(values), initial=0.0)), 1.0])
    side = np.full(len(values), "", dtype=object)
    side[values <= lower + ON_BOUND * scale] = "lower"
    side[values >= upper - ON_BOUND * scale] = "upper"
    return side


def bound_arcs(record) -> list[dict]:
    """Every maximal run of nodes where a control with a stored switching function sits on one
    bound: phase, control, bound, start and end time, nodes, and the fraction of those nodes
    where ∂H/∂u has the sign the minimum principle asks (≥ 0 at a lower, ≤ 0 at an upper
    bound)."""
    bounds = control_bounds(record)
    arcs = []
    for phase, frame in phase_frames(record):
        for control, (lower, upper) in bounds.get(phase, {}).items():
            if f"switching_{control}" not in frame or control not in frame:
                continue
            side = bound_side(frame[control].to_numpy(), lower, upper)
            switching = frame[f"switching_{control}"].to_numpy()
            t = frame["t"].to_numpy()
            start = 0
            for end in range(1, len(side) + 1):
                if end < len(side) and side[end] == side[start]:
                    continue
                if side[start]:
                    signs = switching[start:end] * (1.0 if side[start] == "lower" else -1.0)
                    arcs.append(
                        {
                            "phase": phase,
                            "control": control,
                            "bound": side[start],
                            "t_start [s]": float(t[start]),
                            "t_end [s]": float(t[end - 1]),
                            "nodes": end - start,
                            "rule": PRINCIPLE[side[start]],
                            "fraction obeying": float(np.mean(signs >= 0.0)),
                        }
                    )
                start = end
    return arcs


def control_corners(record) -> list[float]:
    """Times where a control reaches or leaves a bound inside its phase (the bound arcs' ends
    that are no phase end): the corners of the control."""
    ends = {
        phase: (frame["t"].iloc[0], frame["t"].iloc[-1]) for phase, frame in phase_frames(record)
    }
    corners = []
    for arc in bound_arcs(record):
        t0, tf = ends[arc["phase"]]
        corners += [t for t in (arc["t_start [s]"], arc["t_end [s]"]) if t0 < t < tf]
    return sorted(corners)


def _corner_shapes(record) -> list[dict]:
    return [
        {"type": "line", "xref": "x", "yref": "paper", "x0": t, "x1": t, "y0": 0, "y1": 1}
        | {"line": CORNER_LINE}
        for t in control_corners(record)
    ]


def switching_controls(record) -> list[str]:
    """Controls with a stored switching function (``switching_<control>``)."""
    names: list[str] = []
    for _, frame in phase_frames(record):
        names += [c[len("switching_") :] for c in frame if c.startswith("switching_")]
    return list(dict.fromkeys(names))


def switching_figure(record) -> go.Figure | None:
    """Per control, ∂H/∂u (upper row) over the control itself (lower row, its bounds dashed),
    the nodes on the lower / upper bound shaded across both rows."""
    controls = switching_controls(record)
    if not controls:
        return None
    bounds = control_bounds(record)
    titles = [t for c in controls for t in (f"∂H/∂{c} (switching)", axis_title(c))]
    traces, shapes = [], _boundary_shapes(record)
    for number, (phase, frame) in enumerate(phase_frames(record)):
        color = COLORS[number % len(COLORS)]
        t = frame["t"].to_numpy()
        for index, control in enumerate(controls):
            if f"switching_{control}" not in frame:
                continue
            for offset, column in enumerate((f"switching_{control}", control)):
                traces.append(
                    {
                        "type": "scatter",
                        "mode": "lines+markers",
                        "marker": {"size": 3},
                        "x": t,
                        "y": frame[column].to_numpy(),
                        "line": {"color": color},
                        "name": phase,
                        "legendgroup": phase,
                        "showlegend": index == 0 and offset == 0,
                        **_axis(2 * index + offset + 1),
                    }
                )
            lower, upper = bounds.get(phase, {}).get(control, (-math.inf, math.inf))
            row = _axis(2 * index + 2)
            for value in (lower, upper):
                if math.isfinite(value):
                    traces.append(
                        {
                            "type": "scatter",
                            "mode": "lines",
                            "x": [t[0], t[-1]],
                            "y": [value, value],
                            "line": {"color": "grey", "dash": "dash", "width": 1},
                            "name": "control bound",
                            "showlegend": False,
                            "hoverinfo": "skip",
                            **row,
                        }
                    )
    for arc in bound_arcs(record):
        shapes.append(
            {
                "type": "rect",
                "xref": "x",
                "yref": "paper",
                "x0": arc["t_start [s]"],
                "x1": arc["t_end [s]"],
                "y0": 0,
                "y1": 1,
                "fillcolor": BOUND_SHADE[arc["bound"]],
                "line": {"width": 0},
                "layer": "below",
            }
        )
    layout = {
        **stacked_axes(titles, gap=0.06),
        "shapes": shapes,
        "height": max(480, 260 * len(titles)),
        "title": {
            "text": "Switching function and control (shaded: blue on the lower bound, "
            "red on the upper)"
        },
        **LAYOUT,
    }
    return go.Figure({"data": traces, "layout": layout})


def mesh_history(record) -> list[dict]:
    """The stored mesh passes (nodes, segments, objective, max_error, ...), oldest first."""
    return list((record.payload or {}).get("summary", {}).get("mesh_history") or [])


def convergence_figure(record) -> go.Figure | None:
    """Objective (upper row) and the error estimate (lower row, log axis) against the total
    nodes of each mesh pass; the hover text gives the pass, its segments and 10 digits."""
    passes = mesh_history(record)
    if not passes:
        return None
    nodes = [item["nodes"] for item in passes]
    label = [f"pass {item['iteration']}: {item['segments']} segments" for item in passes]
    rows = (("objective", "objective J"), ("max_error", "max_error (mesh error estimate)"))
    traces = [
        {
            "type": "scatter",
            "mode": "lines+markers",
            "x": nodes,
            "y": [item[key] for item in passes],
            "text": label,
            "hovertemplate": "%{text}<br>%{x} nodes: %{y:.10g}",
            "name": name,
            **_axis(row),
        }
        for row, (key, name) in enumerate(rows, start=1)
    ]
    layout = stacked_axes(["objective J [case units]", "max_error [relative]"], gap=0.06)
    layout["yaxis2"].update(type="log", exponentformat="power")
    layout["xaxis2"]["title"] = "total nodes of the mesh pass"
    layout.update(
        height=460, title={"text": "Mesh convergence: one point per refinement pass"}, **LAYOUT
    )
    return go.Figure({"data": traces, "layout": layout})


def stored_meshes(record) -> list[dict]:
    """The summary's phases that store their mesh (name, t0, tf, nodes, boundaries, degrees)."""
    phases = (record.payload or {}).get("summary", {}).get("phases") or []
    return [entry for entry in phases if "boundaries" in entry and "degrees" in entry]


def mesh_figure(record) -> go.Figure | None:
    """The final mesh on the time axis: one bar per segment (its width the segment, its height
    the LGL degree), one colour per phase."""
    meshes = stored_meshes(record)
    if not meshes:
        return None
    figure = go.Figure()
    for number, entry in enumerate(meshes):
        edges = np.asarray(entry["boundaries"], float)
        figure.add_bar(
            x=(edges[:-1] + edges[1:]) / 2,
            y=entry["degrees"],
            width=np.diff(edges),
            marker={"color": COLORS[number % len(COLORS)], "line": {"color": "white", "width": 1}},
            name=f"{entry['name']}: {len(entry['degrees'])} segments, {entry['nodes']} nodes",
            customdata=np.stack([edges[:-1], edges[1:]], axis=1),
            hovertemplate="segment %{customdata[0]:.4g} to %{customdata[1]:.4g} s"
            "<br>degree %{y}<extra></extra>",
        )
    figure.update_layout(
        title="Final mesh: segments on the time axis, bar height = polynomial degree",
        xaxis_title="t [s]",
        yaxis_title="LGL degree",
        bargap=0,
        height=320,
        **LAYOUT,
    )
    return figure
