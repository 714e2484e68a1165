"""The fit pipeline: reference trajectory from a case or a stored run, fit, validate, record.

``reference_from_case`` solves a web or spool OCP case (problems/cases/spool-case.toml), or
simulates a spool physics case (the law is then fitted to its own simulated trajectory);
``fit_law`` runs mode (a) and, for mode "closed-loop", mode (b) from it, then the validation;
``fit_record`` turns the outcome into a :class:`~workbench.store.RunRecord` of kind "fit",
whose status is the validation's verdict ("pass"/"fail"; "failed" when the fit found no finite
parameters).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import pandas as pd

from workbench.errors import InputError
from workbench.laws import innermost
from workbench.results import FitOutcomeStatus, StatusResult
from workbench.spinweb.laws import SpoolHedgepethLaw
from workbench.spinweb.requirements import Requirements
from workbench.store import RunRecord, to_record

from .closed_loop import ClosedLoopOptions, fit_closed_loop
from .curve_fit import fit_curve
from .families import family
from .reference import ReferenceTrajectory, from_simulation, from_solution
from .result import FitResult
from .validation import ValidationReport, validate

MODES = ("curve", "closed-loop")
Progress = Callable[[float, str], None] | None


def _tell(progress: Progress, fraction: float, text: str) -> None:
    if progress is not None:
        progress(fraction, text)


def reference_from_case(
    case: Mapping[str, Any],
    source: str = "case",
    timings: dict | None = None,
    progress: Progress = None,
) -> ReferenceTrajectory:
    """Solve a web or spool OCP case (``progress`` told each mesh pass), or simulate a spool
    physics case, as the reference."""
    from workbench.ps.mesh_solve import SolveOptions
    from workbench.ps.refine import mesh_progress
    from workbench.spinweb.case import WEB_OCP_KINDS, case_kind, load_case

    started = time.perf_counter()
    name = case.get("case", {}).get("name", "")
    if case_kind(case) in WEB_OCP_KINDS:
        web_case = load_case(case, source)
        options = SolveOptions(**{**web_case.solver.options(), "verbose": False})
        passes = options.max_mesh_iterations
        solution = web_case.solve(options, progress and mesh_progress(progress, passes))
        if not solution.success:
            raise InputError(
                source, f"the OCP was not solved ({solution.status}: {solution.message})"
            )
        reference = from_solution(solution, web_case.parameters, name)
    else:
        physics = load_case(case, source, kinds=("physics",))
        law = innermost(physics.law)
        if physics.model.kind != "spool-coiled" or not isinstance(law, SpoolHedgepethLaw):
            raise InputError(
                f"{source}: [ocp]",
                "not a web OCP case, nor a spool physics case with a spool-hedgepeth law",
                "give a web OCP case file (problems/cases/web-case1.toml)",
            )
        fixed = {k: getattr(law, k) for k in ("slow_rate", "fast_rate", "rate_gain")}
        reference = from_simulation(physics.run(), physics.parameters, name, fixed)
    if timings is not None:
        timings["reference"] = time.perf_counter() - started
    return reference


def nominal_reference(law, parameters, case_name: str = "") -> ReferenceTrajectory:
    """The law's own closed loop on the nominal hub-coiled web (0 to t_f) as a reference."""
    from workbench.sim.options import SimulationOptions
    from workbench.sim.simulate import simulate
    from workbench.spinweb.models import HUB_COILED, hub_coiled_initial_state

    x0, regime = hub_coiled_initial_state(parameters)
    options = SimulationOptions(t_end=parameters.final_time, max_step=parameters.final_time / 500)
    run = simulate(HUB_COILED, parameters.constants(), law, x0, regime, options)
    return from_simulation(run, parameters, case_name)


@dataclass
class FitOutcome(StatusResult):
    """Mode-(a) fit, the final fit (the same for mode "curve") and its validation."""

    curve: FitResult
    final: FitResult
    validation: ValidationReport
    reference: ReferenceTrajectory

    success_status: ClassVar[str] = "pass"

    @property
    def law(self):
        return family(self.final.law).build(list(self.final.parameters.values()), self.reference)

    @property
    def status(self) -> FitOutcomeStatus:
        """The validation verdict ("pass"/"fail"); "failed" when no finite parameters came out."""
        values = self.final.parameters.values()
        if not self.final.success or not all(math.isfinite(v) for v in values):
            return "failed"
        return self.validation.status

    @property
    def message(self) -> str:
        return f"{self.final.message}; validation {self.validation.status}: " + (
            self.validation.message
        )

    def to_dataframe(self) -> pd.DataFrame:
        """The final fit's parameter table (:meth:`FitResult.to_dataframe`)."""
        return self.final.to_dataframe()

    def summary(self) -> dict[str, Any]:
        """What ``workbench fit --json`` prints."""
        return {
            "law": self.final.law,
            "mode": self.final.mode,
            "status": self.status,
            "fit_status": self.final.status,
            "message": self.message,
            "parameters": self.final.parameters,
            "fixed": self.final.fixed,
            "units": self.final.units,
            "fit_error": self.final.fit_error,
            "curve_fit_error": self.curve.fit_error,
            "start_cost": self.final.start_cost,
            "cost": self.final.cost,
            "sensitivity": self.final.sensitivity,
            "validation": self.validation.metrics,
            "validation_status": self.validation.status,
            "verdict": self.validation.status,
            "verdicts": self.validation.verdicts.summary(),
            "reference": {
                "source": self.reference.source,
                "run_id": self.reference.run_id,
                "objective": self.reference.objective,
            },
        }


def fit_law(
    reference: ReferenceTrajectory,
    law: str,
    mode: str = "closed-loop",
    options: ClosedLoopOptions | None = None,
    progress: Progress = None,
    timings: dict | None = None,
    requirements: Requirements | None = None,
) -> FitOutcome:
    """Fit the family ``law`` to ``reference`` in ``mode`` and validate the result against
    ``requirements`` (default: those of the reference's web)."""
    chosen = family(law)
    if mode not in MODES:
        raise InputError("--mode", f"unknown mode {mode!r}", f"use one of {', '.join(MODES)}")
    if chosen.model != reference.model:
        raise InputError(
            "--law",
            f"law {law!r} runs on the {chosen.model} model, the reference is {reference.model}",
            "pick a law of the reference's model",
        )
    timings = {} if timings is None else timings
    started = time.perf_counter()
    _tell(progress, 0.1, f"curve fit of {law}")
    curve = fit_curve(chosen, reference)
    final = curve
    if mode == "closed-loop":
        _tell(progress, 0.3, f"closed-loop fit of {law}")
        final = fit_closed_loop(chosen, reference, list(curve.parameters.values()), options)
    timings["fit"] = time.perf_counter() - started
    _tell(progress, 0.9, "validation")
    started = time.perf_counter()
    law_object = chosen.build(list(final.parameters.values()), reference)
    report = validate(law_object, reference, requirements)
    timings["validate"] = time.perf_counter() - started
    _tell(progress, 1.0, "done")
    return FitOutcome(curve, final, report, reference)


def fit_record(
    outcome: FitOutcome, case: Mapping[str, Any], options: Mapping[str, Any], timings: dict
) -> RunRecord:
    """The "fit" RunRecord (trajectories "closed_loop" and "optimal")."""
    summary = outcome.summary()
    metrics = {k: float(v) for k, v in outcome.validation.metrics.items()}
    metrics.update(fit_error=outcome.final.fit_error, curve_fit_error=outcome.curve.fit_error)
    margins = outcome.validation.verdicts.margins()
    metrics.update({k: float(v) for k, v in margins.items() if math.isfinite(v)})
    payload = {
        key: summary[key]
        for key in ("law", "mode", "parameters", "fixed", "units", "sensitivity", "validation")
    }
    payload.update(
        start=outcome.final.start,
        cost=outcome.final.cost,
        start_cost=outcome.final.start_cost,
        curve={"parameters": outcome.curve.parameters, "fit_error": outcome.curve.fit_error},
        reference=summary["reference"],
        validation_status=outcome.validation.status,
        verdict=outcome.validation.status,
        verdicts=summary["verdicts"],
        requirements=outcome.validation.verdicts.requirements.to_dict(),
    )
    return to_record(
        outcome,
        "fit",
        outcome.reference.case_name,
        dict(case),
        dict(options),
        metrics=metrics,
        payload=payload,
        trajectories={
            "closed_loop": outcome.validation.run.to_dataframe(),
            "optimal": outcome.reference.dataframe(),
        },
        timings=dict(timings),
        parent=outcome.reference.run_id,
    )
