"""A design checked on the FE web and corrected there (thesis §3.4, §5: "M̂ raised if needed").

The designed law drives the FE web of an FE case (its folded web and mesh, the law replaced)
to the requirements' t_f, and the FE history is judged against the same requirements (the arm
angle is not in the FE history: those requirements stay with the analytical run).  Where the FE
run fails, the design is redone on the analytical model aimed at a corrected final rate: a
secant on x ↦ y(x), x the analytical closed loop's ω(t_f) and y the FE web's, solved for
y = ω_f (the first step assumes slope 1, i.e. moves the target by the FE's shortfall).  The
redesign's band is a quarter of the case's, so that x lands near its target, and its ω_min is
raised by the FE's extra dip below the analytical one (:func:`corrected_requirements`).  The
redesign runs on the FE web again, until the FE run passes or ``max_runs`` FE runs are spent.
The FE final rate is not monotone in x (the FE arms' swing is chaotic: web case 1's modified law
on ``fe-arms.toml`` measured y = 0.861, 0.917, 0.903, 0.958, 0.970, 0.942 rad/s), so the secant
is given :data:`MAX_FE_RUNS` runs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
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

from .designer import DesignResult, make_designer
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
#: final rate lands close to the secant's target.
REDESIGN_BAND = 0.25
#: Largest move of the target final rate in one correction, as a share of ω_f.
MAX_TARGET_STEP = 0.2


def final_rate(run: SimulationResult, final_time: float) -> float:
    """ω(t_f) of an analytical closed-loop run."""
    keep = run.t <= final_time
    return float(np.interp(final_time, run.t[keep], run.omega[keep]))


def secant_target(omega_f: float, pairs: list[tuple[float, float]]) -> float:
    """The analytical final rate x whose FE final rate y(x) should be ``omega_f``.

    ``pairs``: (x, y) of the FE runs so far.  The secant through the last two; slope 1 for the
    first step, or where the last two give no rising slope (a law that saturates).
    """
    x, y = pairs[-1]
    slope = 1.0
    if len(pairs) > 1:
        x_before, y_before = pairs[-2]
        if abs(x - x_before) > 1e-9 * omega_f and (y - y_before) / (x - x_before) > 0.1:
            slope = (y - y_before) / (x - x_before)
    step = np.clip((omega_f - y) / slope, -MAX_TARGET_STEP * omega_f, MAX_TARGET_STEP * omega_f)
    return float(x + step)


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


#: FE runs the correction may spend (web case 1's modified law on fe-arms.toml passes in the 6th).
MAX_FE_RUNS = 6


def correct_on_fe(
    design: DesignResult,
    reference: ReferenceTrajectory,
    fe_case: str | Path | Mapping[str, Any],
    progress: Progress = None,
    max_runs: int = MAX_FE_RUNS,
) -> FECorrection:
    """Check ``design`` (made on ``reference``) on the FE web of ``fe_case`` and correct it
    there (module doc)."""
    req = design.verdicts.requirements
    fe_case = fe_case_dict(fe_case)
    current = design
    correction = FECorrection(design, design)
    pairs: list[tuple[float, float]] = []
    for index in range(max_runs):
        if progress is not None:
            progress(index / max_runs, f"FE run {index + 1} of at most {max_runs}")
        measured = fe_run(fe_case, current, req)
        correction.runs.append(measured)
        correction.corrected = current
        if measured.verdicts.passed or index == max_runs - 1:
            break
        pairs.append((final_rate(current.run, req.final_time), measured.omega_final))
        target = secant_target(req.omega_f, pairs)
        moved = corrected_requirements(req, current, measured, target)
        designer = make_designer(current.law, reference, moved)
        redesigned = designer.design(previous=current.solution)
        current = redesigned.judged_against(req)
    return correction
