"""The fe job: the finite-element web of an FE case (a physics case plus an ``[fe]`` table)."""

from __future__ import annotations

import time
from typing import Any

from workbench.fe.case import FECase, fe_case_from_dict
from workbench.store import RunRecord
from workbench.store.keys import json_safe

from . import simulate
from .common import case_folder, checked_options, scalar_metrics

OPTIONS = {"compare": False}


def normalise(case: dict, source: str) -> dict:
    physics = simulate.normalise({k: v for k, v in case.items() if k != "fe"}, source)
    return {**physics, "fe": case.get("fe", {})} if "fe" in case else physics


def load(case: dict, source: str) -> FECase:
    """The FE case from its dict (paths relative to the case file's folder)."""
    return fe_case_from_dict(case, case_folder(source))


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
