"""The simulate job: a physics case (``workbench/spinweb/cases.py``) under its feedback law."""

from __future__ import annotations

import time
from typing import Any

from workbench.sim.result import SimulationResult
from workbench.spinweb.case import load_case
from workbench.spinweb.cases import PhysicsCase, _read_tabulated
from workbench.store import RunRecord, record_builder, to_record
from workbench.store.keys import json_safe

from .common import case_folder, checked_options, scalar_metrics


def normalise(case: dict, source: str) -> dict:
    """Read a tabulated law's ``file`` into its ``times``/``torques`` so the case stands alone."""
    if "file" not in case.get("law", {}):
        return case
    table = dict(case["law"])
    _read_tabulated(table, case_folder(source))
    return {**case, "law": table}


def load(case: dict, source: str) -> PhysicsCase:
    """The physics case, paths relative to the case file."""
    return load_case(case, source, case_folder(source), kinds=("physics",))


@record_builder(SimulationResult)
def simulation_fields(result: SimulationResult) -> dict[str, Any]:
    """Metrics: the scalar summary figures; payload: the whole CLI summary; the histories."""
    summary = json_safe(result.summary())
    return {
        "metrics": scalar_metrics(summary),
        "payload": {"summary": summary},
        "trajectories": {"simulation": result.to_dataframe()},
    }


def execute(
    case: dict, source: str, options: dict, progress=None
) -> tuple[RunRecord, dict[str, Any]]:
    """Simulate and store the run (:func:`simulation_fields`)."""
    checked_options(options, {}, "simulate")
    physics = load(case, source)
    start = time.perf_counter()
    if progress is not None:
        progress(0.0, f"simulating with law {physics.law.name!r}")
    result = physics.run()
    timings = {"simulate": time.perf_counter() - start}
    if progress is not None:
        progress(1.0, f"simulated: {result.status}")
    record = to_record(result, "simulate", physics.name, case, options, timings=timings)
    return record, {"result": result, "case": physics}


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
