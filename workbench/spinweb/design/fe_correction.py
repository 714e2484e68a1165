"""A design checked on the FE web and corrected there (thesis §3.4, §5: "M̂ raised if needed").

The designed law drives the FE web of an FE case (its folded web and mesh, the law replaced)
to the requirements' t_f, and the FE history is judged against the same requirements (the arm
angle is not in the FE history: those requirements stay with the analytical run).  Where the FE
run fails, the design is redone on the analytical model aimed at a corrected final rate: x, the
analytical closed loop's ω(t_f), is moved so that y(x), the FE web's, reaches ω_f, at the root of
the least-squares line through the (x, y) pairs measured so far (slope 1 from the first pair, or
where they give no rising slope; at most :data:`MAX_TARGET_STEP` ω_f from the pair whose y came
closest, whose design the redesigns start from: :func:`correction_targets`).  Each correction
round designs ``parallel`` candidates whose targets straddle that root by half the case's band
each way, each redesigned and run on the FE web in its own thread (the FE time loop releases
the GIL).  The redesigns' band is a quarter of the case's, so that x lands near its target, and
their ω_min is raised by the FE's extra dip below the analytical one
(:func:`corrected_requirements`).  Rounds go on until an FE run passes (the passing candidate
with the least ∫M² is kept, as the last run) or ``max_runs`` FE runs are spent.
The FE final rate is not monotone in x (the FE arms' swing is chaotic: web case 1's modified law
on ``fe-arms.toml`` measured y = 0.861, 0.917, 0.903, 0.958, 0.970, 0.942 rad/s one run at a
time), hence several candidates per round and :data:`MAX_FE_RUNS` runs in all.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from workbench.sim.result import SimulationResult
from workbench.spinweb.case import case_data, load_case
from workbench.spinweb.fe.run import run_case
from workbench.spinweb.requirements import (
    Judged,
    Requirements,
    Verdicts,
    evaluate,
    trajectory_of_fe,
)

from .designer import DesignResult, make_designer, tell
from .families import family
from .reference import ReferenceTrajectory

Progress = Callable[[float, str], None] | None


@dataclass
class FERun:
    """One FE run of a law: its parameters, FE verdicts and final and lowest FE rates."""

    parameters: dict[str, float]
    verdicts: Verdicts
    omega_final: float
    omega_min: float
    status: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "parameters": self.parameters,
            "verdict": self.verdicts.status,
            "verdicts": self.verdicts.summary(),
            "omega_final": self.omega_final,
            "omega_min": self.omega_min,
            "status": self.status,
        }


@dataclass
class FECorrection(Judged):
    """The analytical design, the FE-corrected one, and every FE run between them."""

    analytical: DesignResult
    corrected: DesignResult
    runs: list[FERun] = field(default_factory=list)

    @property
    def final_verdicts(self) -> Verdicts:
        """The verdicts of the last FE run (what the FE web says of the corrected law)."""
        return self.runs[-1].verdicts

    @property
    def judged(self) -> Verdicts:
        """Status and success are the last FE run's verdict."""
        return self.final_verdicts

    @property
    def message(self) -> str:
        count = len(self.runs)
        head = "passes" if self.passed else "fails"
        return (
            f"{head} after {count} FE run{'s' if count > 1 else ''}: {self.final_verdicts.message}"
        )

    def summary(self) -> dict[str, Any]:
        """Analytical and FE-corrected parameters side by side, with both verdicts."""
        return {
            "message": self.message,
            "verdict": self.final_verdicts.status,
            "analytical_parameters": self.analytical.parameters,
            "corrected_parameters": self.corrected.parameters,
            "analytical_verdict": self.analytical.status,
            "corrected_analytical_verdict": self.corrected.status,
            "corrected_analytical_verdicts": self.corrected.verdicts.summary(),
            "runs": [run.to_dict() for run in self.runs],
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per FE run: parameters, FE verdict, final and lowest FE rate."""
        rows = [
            {
                **run.parameters,
                "fe_verdict": run.verdicts.status,
                "omega_final": run.omega_final,
                "omega_min": run.omega_min,
            }
            for run in self.runs
        ]
        return pd.DataFrame(rows)


def law_table(result: DesignResult) -> dict[str, Any]:
    """The ``[law]`` table of a designed law."""
    return {"name": family(result.law).law_name, **result.fixed, **result.parameters}


def fe_case_dict(fe_case: str | Path | Mapping[str, Any]) -> dict[str, Any]:
    """An FE case as a dict: read from its file, or given as one."""
    return dict(fe_case) if isinstance(fe_case, Mapping) else case_data(Path(fe_case), as_fe=True)


def fe_run(fe_case: Mapping[str, Any], result: DesignResult, req: Requirements) -> FERun:
    """The FE case under the designed law, run to t_f and judged against ``req``."""
    data = {**fe_case, "law": law_table(result)}
    case = load_case(data, base=Path.cwd())
    run = run_case(case, t_end=req.final_time)
    history = run.to_dataframe()
    verdicts = evaluate(trajectory_of_fe(history), req)
    omega = history["omega"].to_numpy()
    return FERun(result.parameters, verdicts, float(omega[-1]), float(omega.min()), run.status)


#: Band of the redesign's final rate, as a share of the case's: narrow, so that the analytical
#: final rate lands close to its target.
REDESIGN_BAND = 0.25
#: Largest move of the target final rate in one correction, as a share of ω_f.
MAX_TARGET_STEP = 0.2


def final_rate(run: SimulationResult, final_time: float) -> float:
    """ω(t_f) of an analytical closed-loop run."""
    keep = run.t <= final_time
    return float(np.interp(final_time, run.t[keep], run.omega[keep]))


def correction_targets(
    omega_f: float, band: float, pairs: list[tuple[float, float]], count: int
) -> tuple[int, list[float]]:
    """The analytical final rates x whose FE final rates y(x) should reach ``omega_f``, and the
    index of the pair whose design the next ones start from (the latest of those closest to
    ``omega_f``).

    ``pairs``: (x, y) of the FE runs so far; ``band``: the case's final-rate tolerance (relative).
    The least-squares line through the pairs is solved for y = ω_f (with one pair, or where the
    pairs give no rising slope, a law that saturates: slope 1 from the closest pair); the step
    from the closest pair is at most :data:`MAX_TARGET_STEP` ω_f.  ``count`` targets spread
    evenly over ± half the band around that root (one target: the root).  The line, not the
    closest pair, sets the root because the FE final rate scatters about its trend.
    """
    xs, ys = np.array(pairs).T
    best = len(pairs) - 1 - int(np.argmin(np.abs(ys - omega_f)[::-1]))
    slope, root = 1.0, xs[best] + (omega_f - ys[best])
    if len(pairs) > 1 and np.ptp(xs) > 1e-9 * omega_f:
        fitted, intercept = (float(c) for c in np.polyfit(xs, ys, 1))
        if fitted > 0.1:
            slope, root = fitted, (omega_f - intercept) / fitted
    limit = MAX_TARGET_STEP * omega_f
    root = float(np.clip(root, xs[best] - limit, xs[best] + limit))
    offsets = np.linspace(-0.5, 0.5, count) if count > 1 else np.zeros(1)
    return best, [root + float(offset) * band * omega_f / slope for offset in offsets]


def corrected_requirements(
    req: Requirements, analytical: DesignResult, measured: FERun, target: float
) -> Requirements:
    """The analytical requirements for the next design: final rate ``target`` within a
    quarter of the case's band, ω_min raised by the FE's extra dip min ω_an − min ω_FE."""
    run = analytical.run
    keep = run.t <= req.final_time
    extra_dip = max(0.0, float(run.omega[keep].min()) - measured.omega_min)
    return dataclasses.replace(
        req,
        omega_f=target,
        omega_min=req.omega_min + extra_dip,
        final_omega_tolerance=REDESIGN_BAND * req.final_omega_tolerance,
    )


#: FE runs the correction may spend (the first design's check, then rounds of ``parallel``).
MAX_FE_RUNS = 9
#: Candidates designed and run on the FE web at once in each correction round (fixed, so that
#: the correction does not depend on the machine; they take one thread per core available).
PARALLEL_CANDIDATES = 2


def in_threads(work: Callable[[Any], Any], items: list, serial: bool) -> list:
    """``work`` of each item, one thread each (the compiled FE loop releases the GIL, and so,
    in part, do the redesigns); one after the other for a single item or with ``serial``.
    Results in the items' order."""
    if len(items) == 1 or serial:
        return [work(item) for item in items]
    with ThreadPoolExecutor(min(len(items), os.cpu_count() or 1)) as pool:
        return list(pool.map(work, items))


def correct_on_fe(
    design: DesignResult,
    reference: ReferenceTrajectory,
    fe_case: str | Path | Mapping[str, Any],
    progress: Progress = None,
    max_runs: int = MAX_FE_RUNS,
    parallel: int = PARALLEL_CANDIDATES,
) -> FECorrection:
    """Check ``design`` (made on ``reference``) on the FE web of ``fe_case`` and correct it
    there, ``parallel`` candidates per round, each redesigned and run in its own thread
    (module doc)."""
    req = design.verdicts.requirements
    fe_case = fe_case_dict(fe_case)
    # a parallel force pass ([fe] threads > 1) runs alone: numba's pool takes one region at a time
    serial = fe_case.get("fe", {}).get("threads", 1) > 1
    correction = FECorrection(design, design)
    tell(progress, 0.0, f"FE run 1 of at most {max_runs}")
    round_ = [(design, fe_run(fe_case, design, req))]
    tried: list[tuple[DesignResult, FERun]] = []
    while True:
        tried.extend(round_)
        passing = [pair for pair in round_ if pair[1].verdicts.passed]
        if passing:
            kept = min(passing, key=lambda pair: pair[0].effort_ratio)
            correction.runs.extend([run for _, run in round_ if run is not kept[1]] + [kept[1]])
            correction.corrected = kept[0]
            break
        correction.runs.extend(run for _, run in round_)
        correction.corrected = round_[-1][0]
        left = max_runs - len(correction.runs)
        if left <= 0:
            break
        pairs = [(final_rate(d.run, req.final_time), run.omega_final) for d, run in tried]
        best, targets = correction_targets(
            req.omega_f, req.final_omega_tolerance, pairs, min(parallel, left)
        )
        base, base_run = tried[best]
        done = len(correction.runs)
        tell(progress, done / max_runs, f"FE runs {done + 1}–{done + len(targets)} of {max_runs}")

        def candidate(target: float, base=base, base_run=base_run):
            moved = corrected_requirements(req, base, base_run, target)
            designer = make_designer(base.law, reference, moved)
            redesigned = designer.design(previous=base.solution).judged_against(req)
            return redesigned, fe_run(fe_case, redesigned, req)

        round_ = in_threads(candidate, targets, serial)
    return correction
