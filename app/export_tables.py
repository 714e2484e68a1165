"""Control-law parameter tables of fit runs, written as CSV, JSON, LaTeX or XLSX bytes.

One row per fitted parameter of each fit run (run, case, law, parameter, value, unit), read from
the record's payload (``parameters``, ``units``) as contracts.md fixes it.
"""

from __future__ import annotations

import io
import json
from collections.abc import Sequence

import pandas as pd

FORMATS = {"csv": "text/csv", "json": "application/json", "tex": "application/x-tex",
           "xlsx": "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"}  # fmt: skip
COLUMNS = ["run_id", "case_name", "law", "parameter", "value", "unit"]


def parameter_table(records: Sequence) -> pd.DataFrame:
    """The fitted parameters of the fit runs among ``records``."""
    rows = []
    for record in records:
        if record.kind != "fit":
            continue
        units = record.payload.get("units", {}) or {}
        for name, value in (record.payload.get("parameters", {}) or {}).items():
            rows.append({"run_id": record.run_id, "case_name": record.case_name,
                         "law": record.payload.get("law", ""), "parameter": name,
                         "value": float(value), "unit": units.get(name, "")})  # fmt: skip
    return pd.DataFrame(rows, columns=COLUMNS)


def table_bytes(table: pd.DataFrame, fmt: str) -> bytes:
    """The table in one of :data:`FORMATS` (values at full double precision)."""
    if fmt == "csv":
        return table.to_csv(index=False, float_format="%.17g").encode()
    if fmt == "json":
        return json.dumps(table.to_dict("records"), indent=1).encode()
    if fmt == "tex":
        latex = table.assign(unit=table["unit"].map(lambda u: rf"\si{{{u}}}" if u else ""))
        return latex.to_latex(index=False, float_format="%.6g", escape=False).encode()
    if fmt == "xlsx":
        buffer = io.BytesIO()
        table.to_excel(buffer, index=False, sheet_name="law parameters")
        return buffer.getvalue()
    raise ValueError(f"unknown format {fmt!r}; use {', '.join(FORMATS)}")
