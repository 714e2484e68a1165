"""The fe job: the finite-element web of an FE case (a physics case plus an ``[fe]`` table)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from problems.spinweb.cases import apply_overrides, case_from_dict, read_case_file
from workbench.fe.case import FECase, fe_section
from workbench.store import RunRecord
from workbench.store.keys import json_safe

from . import simulate
from .common import case_folder, checked_options, scalar_metrics

OPTIONS = {"compare": False}


def fe_case_data(path: str | Path, law_name: str | None = None, settings=None) -> dict:
    """An FE case file as a dict with ``--law`` and ``--set`` applied (``fe.*`` keys edit
    ``[fe]``, the others the physics tables), as :func:`workbench.fe.case.load_fe_case` reads it."""
    data = dict(read_case_file(path))
    fe_table = dict(data.pop("fe", {}))
    physics_settings = {}
    for key, value in (settings or {}).items():
        if key.startswith("fe."):
            fe_table[key.removeprefix("fe.")] = value
        else:
            physics_settings[key] = value
    return {**apply_overrides(data, law_name, physics_settings), "fe": fe_table}


def normalise(case: dict, source: str) -> dict:
    physics = simulate.normalise({k: v for k, v in case.items() if k != "fe"}, source)
    return {**physics, "fe": case.get("fe", {})} if "fe" in case else physics


def load(case: dict, source: str) -> FECase:
    """The FE case from its dict (``load_fe_case`` reads the same tables from a file)."""
    physics = case_from_dict({k: v for k, v in case.items() if k != "fe"}, case_folder(source))
    return FECase(name=physics.name, physics=physics, fe=fe_section(case.get("fe", {})))


def execute(
    case: dict, source: str, options: dict, progress=None, show_progress: bool = False
) -> tuple[RunRecord, dict[str, Any]]:
    """Run the FE web; with ``compare`` also the analytical model and the difference figures.

    Metrics: the FE summary figures (and omega_difference, tip_radius_difference); trajectories:
    "history" (the FE histories) and, with ``compare``, "analytical".
    """
    from workbench.fe.run import run_case

    settings = checked_options(options, OPTIONS, "fe")
    loaded = load(case, source)
    model = loaded.model()
    start = time.perf_counter()
    if progress is not None:
        progress(
            0.0,
            f"FE web: {model.n_nodes} nodes, {model.n_bars} bars, law {loaded.physics.law.name!r}",
        )
    result = run_case(loaded, progress=show_progress)
    timings = {"fe": time.perf_counter() - start}
    summary = dict(result.summary)
    trajectories = {"history": result.to_dataframe()}
    objects: dict[str, Any] = {"case": loaded, "model": model, "result": result}
    if settings["compare"]:
        from workbench.fe.compare import compare

        start = time.perf_counter()
        analytical = loaded.physics.run()
        p = loaded.physics.parameters
        comparison = compare(analytical, result, p.hub_radius, p.omega_0)
        timings["analytical"] = time.perf_counter() - start
        summary["omega_difference"] = comparison.max_omega_difference
        summary["tip_radius_difference"] = comparison.max_tip_radius_difference
        summary["comparison"] = comparison.message
        trajectories["analytical"] = analytical.to_dataframe()
        objects["comparison"] = comparison
    summary = json_safe(summary)
    record = RunRecord(
        kind="fe",
        case_name=loaded.name,
        case=case,
        options=options,
        status=result.status,
        message=result.message,
        metrics=scalar_metrics(summary),
        payload={"summary": summary, "dt": result.dt, "steps": result.steps},
        trajectories=trajectories,
        timings=timings,
    )
    return record, objects


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
