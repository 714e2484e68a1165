"""The requirement limits of fit and design runs as lines on the overlay's ω and torque rows:
ω ≥ ω_min, the final rate's band ω_f (1 ± tolerance) and M ≤ M_max (the limits a run was
judged against, its payload's "requirements"; see workbench/spinweb/requirements.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

LIMIT_LINE = {"color": "#7a7a7a", "dash": "dot", "width": 1.5}
BAND_FILL = "rgba(122, 122, 122, 0.15)"


def _limits(records: Sequence) -> list[tuple[Mapping[str, Any], str]]:
    """(requirements, case name) of each distinct set of limits among the runs."""
    found: list[tuple[Mapping[str, Any], str]] = []
    for record in records:
        limits = (record.payload or {}).get("requirements")
        if isinstance(limits, Mapping) and all(limits != known for known, _ in found):
            found.append((limits, record.case_name))
    return found


def _span(limits: Mapping[str, Any], records: Sequence) -> list[float]:
    """[0, t_f] of the limits (t_f: their final_time, else the runs' last sample)."""
    final = limits.get("final_time")
    if final is None:
        ends = [float(f["t"].max()) for r in records for f in r.trajectories.values() if "t" in f]
        final = max(ends, default=1.0)
    return [0.0, float(final)]


def _line(x: list[float], y: float, row: int, name: str, **extra: Any) -> dict[str, Any]:
    suffix = "" if row == 1 else str(row)
    return {
        "type": "scatter",
        "mode": "lines",
        "x": x,
        "y": [y, y],
        "xaxis": f"x{suffix}",
        "yaxis": f"y{suffix}",
        "line": LIMIT_LINE,
        "name": name,
        "legendgroup": name,
        "hoverinfo": "name+y",
        **extra,
    }


def requirement_traces(records: Sequence, rows: Sequence[str]) -> list[dict[str, Any]]:
    """Scatter traces of the limits on the rows "omega" and "torque" (1-based row numbers as in
    :func:`app.figures.overlay_figure`); named "ω_min", "ω_f ± tolerance", "M_max", with the
    case name when the runs were judged against more than one set of limits."""
    found = _limits(records)
    traces: list[dict[str, Any]] = []
    for limits, case_name in found:
        x = _span(limits, records)
        tag = f" · {case_name}" if len(found) > 1 else ""
        if "omega" in rows:
            row = rows.index("omega") + 1
            if limits.get("omega_min") is not None:
                traces.append(_line(x, limits["omega_min"], row, f"ω_min (required){tag}"))
            target, tolerance = limits.get("omega_f"), limits.get("final_omega_tolerance")
            if target is not None and tolerance is not None:
                name = f"ω_f ± tolerance (required at t_f){tag}"
                traces.append(_line(x, target * (1 - tolerance), row, name, showlegend=False))
                traces.append(
                    _line(
                        x, target * (1 + tolerance), row, name, fill="tonexty", fillcolor=BAND_FILL
                    )
                )
        if "torque" in rows and limits.get("torque_max") is not None:
            row = rows.index("torque") + 1
            traces.append(_line(x, limits["torque_max"], row, f"M_max (required){tag}"))
    return traces
