"""Robustness of a fitted law: seeded Monte-Carlo over the uncertainty set.

A run succeeds when it meets the design requirements its lane summary measures
(:mod:`workbench.spinweb.requirements`): it runs to t_f without reversing the hub, ω ≥ ω_min
throughout (``omega_floor`` overrides), |ω(t_f) − ω_f| / ω_f within the final-rate tolerance,
and at t_f |α| and |α̇| within the straight-arm tolerances (``alpha_tolerance``,
``alpha_rate_tolerance`` override).  The success rate carries a 95 % Wilson interval; the run
passes when its lower bound is ≥ ``target`` (default :data:`TARGET_PROBABILITY`).  A law with
an ω₀ field (Eqs. 4.1, 4.2) uses each sample's own initial rate: the controller reads its
initial state ("0 denotes the initial state").

Margin curves: the success rate with the delay fixed at each value of ``delay_grid``, and with
M̂ scaled by each value of ``scale_grid``, each over the first ``margin_samples`` samples
(common random numbers, so the curves are not noisier than needed).

All runs are lanes of :func:`~workbench.spinweb.design.sampled_batch.run_sampled`, cut into
chunks of ``chunk`` lanes (default: two halves; large chunks keep NumPy's per-step overhead
low) and spread over a process pool.  The chunks do not depend on the number of workers, and a
lane's arithmetic does not depend on its chunk, so results are bit-for-bit the same for any
``workers`` and any seed repeat.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from workbench.errors import InputError
from workbench.laws import FeedbackLaw
from workbench.results import TableResult, Verdict
from workbench.sim.batch import stack_constants
from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state
from workbench.spinweb.parameters import WebParameters
from workbench.spinweb.requirements import Requirements, resolve

from .sampled_batch import Controller, LaneSummary, run_sampled
from .statistics import wilson_interval
from .uncertainty import Samples, UncertaintySet, draw_samples, noise_sequences

#: The success probability a robust law must reach (the 95 % Wilson lower bound of its rate).
TARGET_PROBABILITY = 0.95


class RobustnessOptions(BaseModel):
    """What to sample, what counts as success, the margin grids and how to run."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    samples: int = Field(200, ge=1)
    seed: int = Field(0, ge=0)
    uncertainty: UncertaintySet = UncertaintySet()
    omega_floor: float | None = Field(None, ge=0, description="default: the required ω_min")
    alpha_tolerance: float | None = Field(
        None, gt=0, description="|α(t_f)| bound [rad]; default: the requirement's"
    )
    alpha_rate_tolerance: float | None = Field(
        None, gt=0, description="|α̇(t_f)| bound [rad/s]; default: the requirement's"
    )
    delay_grid: tuple[float, ...] = (0.0, 0.25, 0.5, 1.0, 1.5, 2.0)
    scale_grid: tuple[float, ...] = (0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0, 6.0)
    margin_samples: int = Field(50, ge=1)
    step: float = Field(0.02, gt=0, description="controller and RK4 step [s]")
    workers: int | None = Field(None, ge=1, description="processes; default min(2, CPUs)")
    chunk: int | None = Field(
        None, ge=1, description="lanes per batch; default half the lanes, at most 2048"
    )


@dataclass
class RobustnessReport(TableResult):
    """Success rate with its 95 % CI, hub-reversal rate, margin curves and the per-run table."""

    status: Verdict
    message: str
    law: str
    parameters: dict[str, float]
    success_rate: float
    ci95: tuple[float, float]
    reversal_rate: float
    reversal_ci95: tuple[float, float]
    margins: dict[str, list[dict[str, float]]]
    table: pd.DataFrame = field(repr=False)

    success_status: ClassVar[str] = "pass"

    def summary(self) -> dict:
        return {
            "law": self.law,
            "parameters": self.parameters,
            "success_rate": self.success_rate,
            "ci95": list(self.ci95),
            "reversal_rate": self.reversal_rate,
            "reversal_ci95": list(self.reversal_ci95),
            "margins": self.margins,
        }


@dataclass(frozen=True)
class _Chunk:
    parameters: list[WebParameters]
    law: FeedbackLaw
    scale: np.ndarray
    gain: np.ndarray
    delay: np.ndarray
    noise_sigma: np.ndarray
    sample_ids: np.ndarray
    seed: int
    noise_period: float
    t_end: float
    step: float


def _lane_law(law: FeedbackLaw, chunk: _Chunk) -> FeedbackLaw:
    """The law with per-lane M̂ scale and, where it has one, each lane's own ω₀."""
    fields = {f.name for f in dataclasses.fields(law)}
    values = {"torque_max": law.torque_max * chunk.scale}
    if "omega_0" in fields:
        values["omega_0"] = np.array([p.omega_0 for p in chunk.parameters])
    return dataclasses.replace(law, **values)


def _run_chunk(chunk: _Chunk) -> LaneSummary:
    constants = stack_constants([p.constants() for p in chunk.parameters])
    starts = [hub_coiled_initial_state(p) for p in chunk.parameters]
    length = int(math.ceil(chunk.t_end / chunk.noise_period)) + 1
    controller = Controller(
        _lane_law(chunk.law, chunk),
        chunk.gain,
        chunk.delay,
        chunk.noise_sigma,
        noise_sequences(chunk.seed, chunk.sample_ids, length),
        chunk.noise_period,
    )
    x0 = np.array([x for x, _ in starts])
    return run_sampled(
        HUB_COILED, constants, controller, x0, [r for _, r in starts], chunk.t_end, chunk.step
    )


def _lanes(samples: Samples, options: RobustnessOptions) -> pd.DataFrame:
    """One row per lane: which sample, which curve (main, delay, scale), its delay and scale."""
    n, m = options.samples, min(options.margin_samples, options.samples)
    rows = {"sample": [np.arange(n)], "curve": [np.full(n, "main")]}
    rows["delay"], rows["scale"] = [samples.delay], [np.ones(n)]
    for delay in options.delay_grid:
        rows["sample"].append(np.arange(m))
        rows["curve"].append(np.full(m, "delay"))
        rows["delay"].append(np.full(m, float(delay)))
        rows["scale"].append(np.ones(m))
    for scale in options.scale_grid:
        rows["sample"].append(np.arange(m))
        rows["curve"].append(np.full(m, "scale"))
        rows["delay"].append(samples.delay[:m])
        rows["scale"].append(np.full(m, float(scale)))
    return pd.DataFrame({key: np.concatenate(value) for key, value in rows.items()})


def _check(options: RobustnessOptions) -> None:
    for name in ("delay_grid", "scale_grid"):
        values = getattr(options, name)
        if not all(math.isfinite(v) and v >= 0 for v in values):
            raise InputError(f"robust.{name}", "values must be finite and >= 0")
    if any(v <= 0 for v in options.scale_grid):
        raise InputError("robust.scale_grid", "M̂ scales must be > 0")


def run_robustness(
    law: FeedbackLaw,
    parameters: WebParameters,
    final_time: float,
    options: RobustnessOptions | None = None,
    progress: Callable[[float, str], None] | None = None,
    label: str = "",
    requirements: Requirements | None = None,
    target: float = TARGET_PROBABILITY,
) -> RobustnessReport:
    """Monte-Carlo of ``law`` (MK-family, M̂ = ``torque_max``) on the dispersed web, judged
    with ``requirements`` (default: those of ``parameters`` up to ``final_time``)."""
    options = options or RobustnessOptions()
    if requirements is None:
        requirements = dataclasses.replace(resolve(None, parameters), final_time=float(final_time))
    _check(options)
    samples = draw_samples(parameters, options.uncertainty, options.samples, options.seed)
    lanes = _lanes(samples, options)
    summaries = _map(_chunks(law, samples, lanes, options, final_time), options.workers, progress)
    outcome = _outcomes(summaries, success_limits(requirements, options))
    table = pd.concat([lanes, outcome], axis=1)
    return _report(law, label, table, samples, options, target)


def early_failures(
    law: FeedbackLaw,
    parameters: WebParameters,
    requirements: Requirements,
    options: RobustnessOptions,
    until: float,
) -> np.ndarray:
    """Which samples of :func:`run_robustness` (main curve) already fail by t = ``until``
    (rounded up to a controller step): the hub reversed (a status other than "ok" is final) or
    ω fell below ω_min (the minimum only falls later).  A lane run to ``until`` takes the same
    steps, samples and noise as the first part of its run to t_f, so these samples fail the
    full run too: a cheap screen that can prove a success rate too low."""
    until = math.ceil(until / options.step) * options.step  # on the sample grid
    samples = draw_samples(parameters, options.uncertainty, options.samples, options.seed)
    main = options.model_copy(update={"delay_grid": (), "scale_grid": ()})
    lanes = _lanes(samples, main)
    summaries = _map(_chunks(law, samples, lanes, main, until), main.workers, None)
    floor = success_limits(requirements, options).omega_min
    failed = [~s.capped & ((s.status != "ok") | (s.omega_min < floor)) for s in summaries]
    return np.concatenate(failed)


def _chunks(
    law: FeedbackLaw,
    samples: Samples,
    lanes: pd.DataFrame,
    options: RobustnessOptions,
    t_end: float,
) -> list[_Chunk]:
    """The lanes cut into chunks of ``options.chunk`` (default: two halves, at most 2048)."""
    ids = lanes["sample"].to_numpy()
    size = options.chunk or min(2048, -(-len(lanes) // 2))
    return [
        _Chunk(
            [samples.parameters[i] for i in ids[start : start + size]],
            law,
            lanes["scale"].to_numpy()[start : start + size],
            samples.gain[ids[start : start + size]],
            lanes["delay"].to_numpy()[start : start + size],
            samples.noise_sigma[ids[start : start + size]],
            ids[start : start + size],
            options.seed,
            options.uncertainty.noise_period,
            t_end,
            options.step,
        )
        for start in range(0, len(lanes), size)
    ]


def _map(chunks: Sequence[_Chunk], workers: int | None, progress) -> list[LaneSummary]:
    """The chunks' lanes simulated, in order; ``progress`` told the simulations done / total."""
    workers = workers or min(2, os.cpu_count() or 1)
    results: list[LaneSummary] = []
    total, count = sum(len(chunk.sample_ids) for chunk in chunks), 0

    def done(chunk: _Chunk, result: LaneSummary) -> None:
        nonlocal count
        results.append(result)
        count += len(chunk.sample_ids)
        if progress:
            progress(count / total, f"{count}/{total} simulations done")

    if workers == 1 or len(chunks) == 1:
        for chunk in chunks:
            done(chunk, _run_chunk(chunk))
        return results
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for chunk, result in zip(chunks, pool.map(_run_chunk, chunks), strict=True):
            done(chunk, result)
    return results


def success_limits(requirements: Requirements, options: RobustnessOptions) -> Requirements:
    """The requirements a lane must meet, with the options' overrides applied."""
    overrides = {
        "omega_min": options.omega_floor,
        "final_angle_tolerance": options.alpha_tolerance,
        "final_angle_rate_tolerance": options.alpha_rate_tolerance,
    }
    given = {name: value for name, value in overrides.items() if value is not None}
    return dataclasses.replace(requirements, **given)


def _outcomes(summaries: list[LaneSummary], limits: Requirements) -> pd.DataFrame:
    def joined(name):
        return np.concatenate([getattr(s, name) for s in summaries])

    final = np.concatenate([s.final_state for s in summaries])
    status = joined("status")
    omega_min = joined("omega_min")
    final_error = np.abs(final[:, 0] - limits.omega_f) / limits.omega_f
    success = (
        (status == "ok")
        & (omega_min >= limits.omega_min)
        & (final_error <= limits.final_omega_tolerance)
        & (np.abs(final[:, 1]) <= limits.final_angle_tolerance)
        & (np.abs(final[:, 2]) <= limits.final_angle_rate_tolerance)
    )
    return pd.DataFrame(
        {
            "status": status,
            "omega_min": omega_min,
            "omega_final": final[:, 0],
            "alpha_final": final[:, 1],
            "alpha_dot_final": final[:, 2],
            "straight_time": joined("straight_time"),
            "torque_peak": joined("torque_peak"),
            "reversed": status == "hub_reversed",
            "success": success,
        }
    )


def _rate(flags: np.ndarray) -> tuple[float, tuple[float, float]]:
    count, runs = int(np.count_nonzero(flags)), int(flags.size)
    return (count / runs if runs else math.nan), wilson_interval(count, runs)


def _curve(table: pd.DataFrame, curve: str, column: str) -> list[dict[str, float]]:
    rows = []
    part = table[table["curve"] == curve]
    for value, group in part.groupby(column, sort=True):
        rate, (low, high) = _rate(group["success"].to_numpy())
        reversal, _ = _rate(group["reversed"].to_numpy())
        rows.append(
            {
                column: float(value),
                "success_rate": rate,
                "ci95_low": low,
                "ci95_high": high,
                "reversal_rate": reversal,
                "runs": int(len(group)),
            }
        )
    return rows


def _report(law, label, table, samples: Samples, options, target: float) -> RobustnessReport:
    main = table[table["curve"] == "main"].reset_index(drop=True)
    main = pd.concat([samples.table(), main.drop(columns=["delay"])], axis=1)
    rate, ci = _rate(main["success"].to_numpy())
    reversal, reversal_ci = _rate(main["reversed"].to_numpy())
    margins = {"delay": _curve(table, "delay", "delay"), "scale": _curve(table, "scale", "scale")}
    parameters = {k: float(v) for k, v in law.parameters().items() if isinstance(v, int | float)}
    status = "pass" if ci[0] >= target else "fail"
    compared = "≥" if status == "pass" else "<"
    message = (
        f"{status}: success {rate:.3f} [{ci[0]:.3f}, {ci[1]:.3f}] over {options.samples} "
        f"samples (seed {options.seed}), lower bound {ci[0]:.3f} {compared} target {target:g}, "
        f"hub reversal {reversal:.3f}"
    )
    return RobustnessReport(
        status, message, label or law.name, parameters, rate, ci, reversal, reversal_ci, margins,
        main,
    )  # fmt: skip
