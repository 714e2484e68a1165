"""The stored "design" run: a designed law, its verdicts, front and FE correction."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from workbench.store import RunRecord

from .designer import DesignResult
from .families import family
from .reference import ReferenceTrajectory
from .validation import validate


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def design_record(
    result: DesignResult,
    reference: ReferenceTrajectory,
    case: Mapping[str, Any],
    options: Mapping[str, Any],
    objects: Mapping[str, Any],
    timings: Mapping[str, float],
) -> RunRecord:
    """The RunRecord of kind "design" (see :mod:`workbench.jobs.design`)."""
    law = family(result.law).build(list(result.parameters.values()), reference)
    validation = validate(law, reference)
    fe = objects.get("fe")
    verdicts = result.verdicts if fe is None else fe.final_verdicts
    metrics = {k: float(v) for k, v in validation.metrics.items()}
    metrics.update(effort_ratio=result.effort_ratio, closeness=result.closeness)
    metrics.update({k: float(v) for k, v in result.verdicts.margins().items()})
    payload: dict[str, Any] = {
        "law": result.law,
        "mode": "design",
        "objective": result.objective,
        "parameters": result.parameters,
        "fixed": result.fixed,
        "units": result.units,
        "verdicts": result.verdicts.summary(),
        "verdict": result.status,
        "requirements": result.verdicts.requirements.to_dict(),
        "bindings": [b.to_dict() for b in result.bindings],
        "backoff": result.backoff,
        "ocp_status": result.ocp_status,
        "validation": validation.metrics,
        "reference": {
            "source": reference.source,
            "run_id": reference.run_id,
            "objective": reference.objective,
        },
    }
    trajectories = {
        "closed_loop": result.run.to_dataframe(),
        "optimal": reference.dataframe(),
    }
    if "front" in objects:
        payload["front"] = objects["front"].to_dict(orient="records")
        trajectories["front"] = objects["front"]
    message = result.message
    status = verdicts.status
    robust = objects.get("robust")
    if robust is not None:
        payload["robust"] = robust.summary()
        trajectories["robust_steps"] = robust.to_dataframe()
        status = "pass" if robust.success and verdicts.passed else "fail"
        payload["verdict"] = status
        message += f"; robust: {robust.message}"
    if fe is not None:
        payload["fe"] = fe.summary()
        payload["verdict"] = status
        message += f"; FE web: {fe.message}"
    return RunRecord(
        kind="design",
        case_name=reference.case_name,
        case=dict(case),
        options=dict(options),
        status=status,
        message=message,
        metrics={k: v for k, v in metrics.items() if _finite(v) is not None},
        payload=payload,
        trajectories=trajectories,
        timings=dict(timings) | result.timings,
        parent=reference.run_id,
    )
