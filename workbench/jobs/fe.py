"""The fe job: the finite-element web of an FE case (a physics case plus an ``[fe]`` table).

Besides the histories the record keeps the deployment itself, thinned to ``DEPLOYMENT_FRAMES``
node snapshots (trajectories "deployment": frame_time, node, x, y, z; "web_bars": node_a,
node_b; payload "deployment": hub radius and tip nodes), so the dashboard animates a stored run
without replaying it; :func:`stored_deployment` reads them back.

The FE history is judged with the case's ``[requirements]`` up to the FE run's own end
(:func:`~workbench.spinweb.design.validation.requirements_until`; the FE history has no arm
angle, so the angle requirements are not measured): a finished run's status is the verdict,
"pass" or "fail"; a run that did not finish keeps its own status ("diverged").
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from workbench.spinweb.case import case_data, load_case
from workbench.spinweb.design.validation import requirements_until
from workbench.spinweb.fe.case import FECase
from workbench.spinweb.requirements import Verdicts, evaluate, trajectory_of_fe
from workbench.store import RunRecord, to_record
from workbench.store.keys import json_safe

from . import simulate
from .common import case_folder, checked_options, scalar_metrics

OPTIONS = {"compare": False}
#: One line of help per option, as the dashboard's Run page shows it.
OPTION_HELP = {"compare": "also run the analytical model and compare it with the FE web"}
#: Node snapshots stored per FE run (evenly spaced over the run, first and last kept): the
#: animation's frame count (workbench.spinweb.fe.animation.animation_figure, max_frames).
DEPLOYMENT_FRAMES = 60


@dataclass(frozen=True)
class StoredWeb:
    """The parts of an :class:`~workbench.spinweb.fe.model.FEModel` the animation draws."""

    bars: np.ndarray  # (b, 2) node indices
    tip_nodes: np.ndarray
    hub_radius: float


@dataclass(frozen=True)
class StoredSnapshots:
    """The parts of an :class:`~workbench.spinweb.fe.simulate.FEResult` the animation draws."""

    snapshots: np.ndarray  # (frames, n_nodes, 3) float32
    snapshot_times: np.ndarray


def deployment_frames(model, result) -> tuple[dict[str, pd.DataFrame], dict[str, Any]]:
    """The run's snapshots thinned to ``DEPLOYMENT_FRAMES`` as (trajectories, payload entry)."""
    count = len(result.snapshots)
    picks = np.unique(np.linspace(0, count - 1, min(count, DEPLOYMENT_FRAMES)).astype(int))
    positions = np.asarray(result.snapshots[picks], dtype=np.float32)
    frames, nodes = positions.shape[:2]
    deployment = pd.DataFrame(
        {
            "frame_time": np.repeat(np.asarray(result.snapshot_times)[picks], nodes),
            "node": np.tile(np.arange(nodes, dtype=np.int32), frames),
            "x": positions[..., 0].ravel(),
            "y": positions[..., 1].ravel(),
            "z": positions[..., 2].ravel(),
        }
    )
    bars = np.asarray(model.bars, dtype=np.int32)
    web_bars = pd.DataFrame({"node_a": bars[:, 0], "node_b": bars[:, 1]})
    entry = {
        "hub_radius": float(model.hub_radius),
        "tip_nodes": [int(node) for node in model.tip_nodes],
        "frames": int(frames),
        "nodes": int(nodes),
    }
    return {"deployment": deployment, "web_bars": web_bars}, entry


def stored_deployment(record: RunRecord) -> tuple[StoredWeb, StoredSnapshots] | None:
    """The web and snapshots stored with an FE run; None for runs stored without them."""
    entry = record.payload.get("deployment")
    frame, bars = record.trajectories.get("deployment"), record.trajectories.get("web_bars")
    if not entry or frame is None or bars is None:
        return None
    frames, nodes = int(entry["frames"]), int(entry["nodes"])
    positions = frame[["x", "y", "z"]].to_numpy(dtype=np.float32).reshape(frames, nodes, 3)
    times = frame["frame_time"].to_numpy()[::nodes]
    web = StoredWeb(
        bars=bars[["node_a", "node_b"]].to_numpy(dtype=np.int64),
        tip_nodes=np.asarray(entry["tip_nodes"], dtype=np.int64),
        hub_radius=float(entry["hub_radius"]),
    )
    return web, StoredSnapshots(snapshots=positions, snapshot_times=times)


def normalise(case: dict, source: str) -> dict:
    physics = simulate.normalise({k: v for k, v in case.items() if k != "fe"}, source)
    return {**physics, "fe": case.get("fe", {})} if "fe" in case else physics


def load(case: dict, source: str) -> FECase:
    """The FE case from its dict (paths relative to the case file's folder)."""
    return load_case(case_data(case, as_fe=True), source, case_folder(source))


def fe_verdicts(case: dict, fe_case: FECase, history: pd.DataFrame, finished: bool) -> Verdicts:
    """The FE history judged up to the FE run's own end (see the module doc): its last
    history sample when it finished (the history is thinned), else the case's ``t_end``."""
    end = float(history["t"].iloc[-1]) if finished else fe_case.fe.t_end
    return evaluate(trajectory_of_fe(history), requirements_until(case, end))


def execute(
    case: dict, source: str, options: dict, progress=None, show_progress: bool = False
) -> tuple[RunRecord, dict[str, Any]]:
    """Run the FE web; with ``compare`` also the analytical model and the difference figures.

    Metrics: the FE summary figures (and, with ``compare``, the comparison's figures,
    :meth:`~workbench.spinweb.fe.compare.Comparison.figures`); trajectories: "history" (the FE
    histories), the deployment (:func:`deployment_frames`) and, with ``compare``, "analytical".
    """
    from workbench.spinweb.fe.run import run_case

    settings = checked_options(options, OPTIONS, "fe")
    loaded = load(case, source)
    model = loaded.model()
    start = time.perf_counter()
    if progress is not None:
        progress(
            0.0,
            f"FE web: {model.n_nodes} nodes, {model.n_bars} bars, law {loaded.physics.law.name!r}",
        )

    def steps(done: int, total: int) -> None:
        progress(done / total, f"fe: step {done} of {total}")

    result = run_case(loaded, progress=show_progress, report=steps if progress else None)
    timings = {"fe": time.perf_counter() - start}
    summary = result.summary()
    frames, deployment = deployment_frames(model, result)
    history = result.to_dataframe()
    finished = result.success
    verdicts = fe_verdicts(case, loaded, history, finished)
    trajectories = {"history": history, **frames}
    objects: dict[str, Any] = {"case": loaded, "model": model, "result": result}
    if settings["compare"]:
        from workbench.spinweb.fe.compare import compare

        start = time.perf_counter()
        analytical = loaded.physics.run()
        p = loaded.physics.parameters
        comparison = compare(analytical, result, p.hub_radius, p.omega_0)
        timings["analytical"] = time.perf_counter() - start
        summary.update(comparison.figures())
        summary["comparison"] = comparison.message
        trajectories["analytical"] = analytical.to_dataframe()
        objects["comparison"] = comparison
    summary = json_safe(summary)
    margins = {k: v for k, v in verdicts.margins().items() if np.isfinite(v)}
    judged = verdicts if finished else result  # an unfinished run keeps its own status
    record = to_record(
        judged,
        "fe",
        loaded.name,
        case,
        options,
        message=f"{result.message}; {verdicts.message}",
        metrics={**scalar_metrics(summary), **margins},
        payload={
            "summary": summary,
            "verdict": verdicts.status if finished else "fail",
            "verdicts": json_safe(verdicts.summary()),
            "unmeasured": verdicts.unmeasured,
            "dt": result.dt,
            "steps": result.steps,
            "deployment": deployment,
        },
        trajectories=trajectories,
        timings=timings,
    )
    return record, objects


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
