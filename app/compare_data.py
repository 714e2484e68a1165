"""The Compare page's data: which runs may be compared, each run's time history, differences
against a reference run on its time grid, and one table of parameters, metrics and verdicts.

Compatible runs: solve, simulate, fit, design and robust runs of one model (the case's
``[model].kind``; a problem without a model, such as a benchmark OCP, only with runs of the
same case), or fe runs with fe and simulate runs of one model (an FE run has ω and M only).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from workbench.spinweb.design.families import UNITS as LAW_UNITS

from .figures import OPTIMAL, QUANTITIES, column, series_of
from .labels import distinct, run_label
from .verdicts import verdict_of

MIN_RUNS, MAX_RUNS = 2, 6
#: Kinds compared with each other when their model is the same.
MODEL_KINDS = ("solve", "simulate", "fit", "design", "robust")
#: Kinds compared with FE runs.
FE_KINDS = ("fe", "simulate")
#: The quantities of the difference plot (keys of app.figures.QUANTITIES).
DIFFERENCE_QUANTITIES = ("omega", "alpha", "L", "torque")
#: What a cell shows for a value a run does not have (a parameter its law lacks, NaN).
MISSING = "—"


def model_of(record) -> str:
    """The model a run simulates: its case's [model].kind, else "problem <case name>"."""
    model = (record.case or {}).get("model")
    if isinstance(model, Mapping) and model.get("kind"):
        return str(model["kind"])
    return f"problem {record.case_name}"


def compatibility_problem(records: Sequence) -> str | None:
    """One line saying why the runs cannot be compared (count, kind or model), None if they can."""
    if len(records) < MIN_RUNS:
        return f"choose {MIN_RUNS} to {MAX_RUNS} runs to compare ({len(records)} chosen)"
    if len(records) > MAX_RUNS:
        return f"{len(records)} runs chosen: compare at most {MAX_RUNS}; remove some in the picker"
    has_fe = any(record.kind == "fe" for record in records)
    allowed = FE_KINDS if has_fe else MODEL_KINDS
    first = records[0]
    for record in records:
        if record.kind not in allowed:
            why = "FE runs compare with fe and simulate runs only" if has_fe else "not comparable"
            return f"{run_label(record)} is a {record.kind} run: {why}"
        if model_of(record) != model_of(first):
            return (
                f"{run_label(record)} is of model {model_of(record)}, {run_label(first)} of "
                f"{model_of(first)}: compare runs of one model"
            )
    return None


def run_history(record) -> pd.DataFrame:
    """The run's own time histories (a solve's phases, a simulation, a fit's closed loop, an FE
    history; not the optimal solution it was fitted to) as one frame in time order."""
    frames = [frame for name, frame in series_of(record) if name != OPTIMAL]
    if not frames:
        return pd.DataFrame({"t": []})
    joined = pd.concat(frames, ignore_index=True).sort_values("t", kind="stable")
    return joined.drop_duplicates("t", keep="last").reset_index(drop=True)


def difference_frame(reference, other) -> pd.DataFrame:
    """``other`` minus ``reference`` for ω, α, L, M (those both have) on the reference's time
    grid within the common time span (``numpy.interp`` of the other run): columns t and the
    quantities."""
    base, moved = run_history(reference), run_history(other)
    if base.empty or moved.empty:
        return pd.DataFrame({"t": []})
    low, high = (
        max(base["t"].iloc[0], moved["t"].iloc[0]),
        min(base["t"].iloc[-1], moved["t"].iloc[-1]),
    )
    grid = base[(base["t"] >= low) & (base["t"] <= high)]
    result = {"t": grid["t"].to_numpy()}
    for quantity in DIFFERENCE_QUANTITIES:
        mine, theirs = column(grid, quantity), column(moved, quantity)
        if mine is not None and theirs is not None:
            shifted = np.interp(grid["t"], moved["t"], theirs.to_numpy(dtype=float))
            result[quantity] = shifted - mine.to_numpy(dtype=float)
    return pd.DataFrame(result)


def difference_title(quantity: str) -> str:
    """The difference axis title: "Δω [rad/s]" from "ω [rad/s]"."""
    return f"Δ{QUANTITIES[quantity][1]}"


#: Units of metrics by exact name, then by name ending (checked in order); the rest are
#: ratios, counts or flags [-].
METRIC_UNITS = {
    "objective": "case units",
    "torque_squared_integral": "N² m² s",
    "energy_supplied": "J",
    "torque_rate_peak": "N m/s",
    "t_end": "s",
    "dt": "s",
    "max_tension": "N",
    "tip_radius_final": "m",
    "residual_alpha_amplitude": "rad",
    "curve_fit_error": "-",
    "fit_error": "-",
}
METRIC_SUFFIX_UNITS = (
    ("_seconds", "s"),
    ("_time", "s"),
    ("alpha_dot", "rad/s"),
    ("alpha", "rad"),
    ("omega_error", "rad/s"),
    ("omega_rms_error", "rad/s"),
    ("angular_momentum_final", "kg m²/s"),
    ("torque_peak", "N m"),
    ("torque_max", "N m"),
    ("torque_max_recommended", "N m"),
    ("power_peak", "W"),
    ("omega_min", "rad/s"),
    ("omega_final", "rad/s"),
    ("hub_reversal", "-"),
    ("tension_min", "N"),
)


def metric_unit(name: str) -> str:
    if name in METRIC_UNITS:
        return METRIC_UNITS[name]
    return next((unit for ending, unit in METRIC_SUFFIX_UNITS if name.endswith(ending)), "-")


def _verdict_entries(record) -> Mapping[str, Mapping[str, Any]]:
    verdicts = (record.payload or {}).get("verdicts")
    if not isinstance(verdicts, Mapping):
        return {}
    return {name: entry for name, entry in verdicts.items() if isinstance(entry, Mapping)}


def _passed(entry: Mapping[str, Any]) -> str:
    if entry.get("measured") is False:
        return "not measured"
    return "pass" if entry.get("pass") else "fail"


def _cell(value: Any) -> Any:
    """A table cell: MISSING for an absent or NaN value, else the value."""
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return MISSING
    return value


def column_labels(records: Sequence) -> list[str]:
    """Each run's label as a table column title (repeats numbered: :func:`app.labels.distinct`)."""
    return distinct([run_label(record) for record in records])


def comparison_rows(records: Sequence, labels: Sequence[str]) -> list[dict[str, Any]]:
    """The comparison table, runs as columns (headed by ``labels``), one row per item:
    "section" (run, parameter, metric, requirement), "item", "unit", then each run's value
    (MISSING where a run has none).  Parameters are the laws' (payload "parameters"),
    metrics every stored metric but the margin_* copies of the requirement rows, and each
    requirement two rows: its margin (positive inside the limit) and pass/fail."""
    rows: list[dict[str, Any]] = []

    def add(section: str, item: str, unit: str, values: Sequence[Any]) -> None:
        row = {"section": section, "item": item, "unit": unit}
        row.update({label: _cell(value) for label, value in zip(labels, values, strict=True)})
        rows.append(row)

    payloads = [record.payload or {} for record in records]
    add("run", "run id", "", [str(record.run_id) for record in records])
    add("run", "case", "", [record.case_name for record in records])
    add("run", "kind", "", [record.kind for record in records])
    add("run", "law", "", [payload.get("law") for payload in payloads])
    add("run", "status", "", [record.status for record in records])
    add("run", "verdict", "", [verdict_of(record) for record in records])
    parameters = [payload.get("parameters") or {} for payload in payloads]
    units = {}
    for payload in payloads:
        units.update({k: v for k, v in (payload.get("units") or {}).items() if k not in units})
    for name in dict.fromkeys(name for values in parameters for name in values):
        unit = units.get(name) or LAW_UNITS.get(name, "-")
        add("parameter", name, unit, [values.get(name) for values in parameters])
    metrics = [record.metrics for record in records]
    names = dict.fromkeys(n for values in metrics for n in values if not n.startswith("margin_"))
    for name in names:
        add("metric", name, metric_unit(name), [values.get(name) for values in metrics])
    verdicts = [_verdict_entries(record) for record in records]
    for name in dict.fromkeys(name for entries in verdicts for name in entries):
        entries = [entries.get(name) or {} for entries in verdicts]
        unit = next((entry.get("unit") for entry in entries if entry.get("unit")), "-")
        description = next((e.get("description") for e in entries if e.get("description")), name)
        add(
            "requirement",
            f"{name} margin ({description})",
            unit,
            [e.get("margin") for e in entries],
        )
        add("requirement", f"{name} verdict", "", [_passed(e) if e else None for e in entries])
    return rows


def rows_csv(rows: Sequence[Mapping[str, Any]]) -> str:
    """The table as CSV (numbers in full precision, the columns of the first row)."""
    return pd.DataFrame(list(rows)).to_csv(index=False)
