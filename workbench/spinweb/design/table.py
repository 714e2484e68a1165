"""The control-law parameter table: one row per case × law, writers and readers.

Columns: case, law, mode, reference (what was fitted: "optimal" or "simulated"), every law
parameter (fitted and fixed, SI units in the ``<name>_unit`` column next to it), the fitted
names, fit_error and start_cost, the validation metrics (:mod:`.validation`) and the run ids.
CSV, JSON (with ``schema`` and ``schema_version`` for flight-software tooling) and xlsx read back
to the same table; LaTeX is for reports and is write-only.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.spinweb.requirements import REQUIREMENT_NAMES

from .families import UNITS

SCHEMA = "spinweb-workbench/control-law-table"
SCHEMA_VERSION = 2

#: The validation metrics of a fit record, in table order.
VALIDATION_METRICS = (
    "omega_min",
    "hub_reversal",
    "torque_peak",
    "torque_rate_peak",
    "torque_squared_integral",
    "torque_squared_ratio",
    "energy_supplied",
    "straight_time",
    "final_omega_error",
    "final_alpha",
    "final_alpha_dot",
    "omega_rms_error",
    "torque_end_time",
    "residual_alpha_amplitude",
    "residual_decays",
)
TEXT_COLUMNS = (
    "case",
    "law",
    "mode",
    "reference",
    "fitted",
    "verdict",
    "failing",
    "fit_run_id",
    "solve_run_id",
)
PARAMETER_COLUMNS = tuple(c for name in UNITS for c in (name, f"{name}_unit"))
MARGIN_COLUMNS = tuple(f"margin_{name}" for name in REQUIREMENT_NAMES)
COLUMNS = (
    *TEXT_COLUMNS[:5],
    *PARAMETER_COLUMNS,
    "fit_error",
    "start_cost",
    *VALIDATION_METRICS,
    *TEXT_COLUMNS[5:7],
    *MARGIN_COLUMNS,
    *TEXT_COLUMNS[7:],
)
#: The run kinds a table row can come from.
LAW_KINDS = ("fit", "design")
FORMATS = ("csv", "json", "latex", "xlsx")


def _text(name: str) -> bool:
    return name in TEXT_COLUMNS or name.endswith("_unit")


def normalised(frame: pd.DataFrame) -> pd.DataFrame:
    """The table's canonical column order and types (text as str, "" for none; floats)."""
    missing = [c for c in COLUMNS if c not in frame]
    if missing:
        raise InputError("table", f"missing column {missing[0]!r}", "export it again")
    out = {}
    for name in COLUMNS:
        column = frame[name]
        if _text(name):
            out[name] = column.map(lambda v: "" if v is None or v != v else str(v)).astype(str)
        else:
            out[name] = pd.to_numeric(column.replace("", np.nan)).astype(float)
    return pd.DataFrame(out).reset_index(drop=True)


def row_from_record(record: Any) -> dict[str, Any]:
    """The table row of one fit or design RunRecord (payload: law, mode, parameters, fixed,
    units, verdicts...)."""
    if record.kind not in LAW_KINDS:
        raise InputError(
            f"run {record.run_id}", f"is a {record.kind!r} run", "export fit or design runs"
        )
    payload = record.payload
    values = {**payload.get("fixed", {}), **payload["parameters"]}
    row: dict[str, Any] = {
        "case": record.case_name,
        "law": payload["law"],
        "mode": payload["mode"],
        "reference": payload.get("reference", {}).get("source", ""),
        "fitted": ";".join(payload["parameters"]),
    }
    for name, unit in UNITS.items():
        row[name] = values.get(name, math.nan)
        row[f"{name}_unit"] = unit if name in values else ""
    row["fit_error"] = record.metrics.get("fit_error", math.nan)
    row["start_cost"] = payload.get("start_cost", math.nan)
    for name in VALIDATION_METRICS:
        row[name] = record.metrics.get(name, math.nan)
    verdicts = payload.get("verdicts", {})
    row["verdict"] = payload.get("verdict", "")
    row["failing"] = ";".join(
        name for name, v in verdicts.items() if v.get("measured", True) and not v["pass"]
    )
    for name in REQUIREMENT_NAMES:
        row[f"margin_{name}"] = record.metrics.get(f"margin_{name}", math.nan)
    row["fit_run_id"] = record.run_id or ""
    row["solve_run_id"] = record.parent or ""
    return row


def table_from_records(records: Iterable[Any]) -> pd.DataFrame:
    """One row per fit or design record, in the order given."""
    rows = [row_from_record(r) for r in records]
    return normalised(pd.DataFrame(rows, columns=list(COLUMNS)))


def _json_value(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_table(frame: pd.DataFrame, path: str | Path, fmt: str) -> Path:
    """Write the table as csv, json, latex or xlsx."""
    path, frame = Path(path), normalised(frame)
    if fmt == "csv":
        frame.to_csv(path, index=False)
    elif fmt == "json":
        rows = [{k: _json_value(v) for k, v in row.items()} for row in frame.to_dict("records")]
        document = {
            "schema": SCHEMA,
            "schema_version": SCHEMA_VERSION,
            "units": {name: unit for name, unit in UNITS.items()},
            "columns": list(COLUMNS),
            "rows": rows,
        }
        path.write_text(json.dumps(document, indent=1, allow_nan=False))
    elif fmt == "latex":
        path.write_text(latex_table(frame))
    elif fmt == "xlsx":
        with pd.ExcelWriter(path, engine="openpyxl") as writer:
            frame.to_excel(writer, sheet_name="control laws", index=False)
            schema = pd.DataFrame({"schema": [SCHEMA], "schema_version": [SCHEMA_VERSION]})
            schema.to_excel(writer, sheet_name="schema", index=False)
    else:
        raise InputError("--format", f"unknown format {fmt!r}", f"use one of {', '.join(FORMATS)}")
    return path


def read_table(path: str | Path, fmt: str | None = None) -> pd.DataFrame:
    """Read a table written by :func:`write_table` (csv, json or xlsx)."""
    path = Path(path)
    fmt = fmt or path.suffix.lstrip(".")
    if not path.exists():
        raise InputError(str(path), "file not found")
    if fmt == "csv":
        return normalised(pd.read_csv(path, dtype=str, keep_default_na=False))
    if fmt == "json":
        document = json.loads(path.read_text())
        if document.get("schema") != SCHEMA or document.get("schema_version") != SCHEMA_VERSION:
            raise InputError(
                str(path),
                f"not a {SCHEMA} v{SCHEMA_VERSION} document",
                "export it with this workbench version",
            )
        frame = pd.DataFrame(document["rows"], columns=document["columns"])
        return normalised(frame.map(lambda v: math.nan if v is None else v))
    if fmt == "xlsx":
        frame = pd.read_excel(path, sheet_name="control laws", dtype=object)
        return normalised(frame)
    raise InputError(str(path), f"cannot read format {fmt!r}", "read csv, json or xlsx")


def _latex_escape(text: str) -> str:
    for old, new in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("%", r"\%"), ("&", r"\&")):
        text = text.replace(old, new)
    return text


def _latex_unit(unit: str) -> str:
    return "" if unit == "1" else unit


def latex_table(frame: pd.DataFrame) -> str:
    """A LaTeX tabular: case, law, mode, parameters with units, fit error, key metrics."""
    lines = [
        r"\begin{tabular}{llllrrrrl}",
        r"\hline",
        r"case & law & mode & parameters & fit error & $\omega_{\min}$ [rad/s] & "
        r"$\int M^2 / \int M^{*2}$ & residual $|\alpha|$ [rad] & verdict \\",
        r"\hline",
    ]
    for row in frame.to_dict("records"):
        parameters = ", ".join(
            f"{_latex_escape(name)} = {row[name]:.6g} {_latex_unit(row[name + '_unit'])}"
            for name in UNITS
            if row[f"{name}_unit"]
        )
        cells = [_latex_escape(row[c]) for c in ("case", "law", "mode")] + [parameters]
        cells += [
            f"{row[c]:.4g}"
            for c in ("fit_error", "omega_min", "torque_squared_ratio", "residual_alpha_amplitude")
        ]
        failing = f" ({_latex_escape(row['failing'])})" if row["failing"] else ""
        cells.append(_latex_escape(row["verdict"]) + failing)
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\hline", r"\end{tabular}", ""]
    return "\n".join(lines)
