"""The fit job: fit an MK-family (or spool) law to an optimal solution and validate it.

Case: a web OCP case (solved here), or a spool physics case (simulated: its trajectory is the
reference).  Options: ``law`` (mk, mk-power, mk-modified, spool), ``mode`` ("curve" or
"closed-loop"), ``solve_run_id`` (fit to that stored solve run instead of solving; the store is
the ``store_url`` argument, never an option), and the closed-loop cost settings of
:class:`~workbench.spinweb.design.closed_loop.ClosedLoopOptions`.  The law is judged against the
case's ``[requirements]`` over the reference's span
(:func:`~workbench.spinweb.design.validation.requirements_until`); the record's status is that
verdict, "pass" or "fail".  ``execute`` also takes
``reference=`` (a :class:`~workbench.spinweb.design.reference.ReferenceTrajectory` already loaded).
"""

from __future__ import annotations

from typing import Any

from workbench.errors import InputError, input_error_from
from workbench.store import RunRecord

from .common import checked_options, stages

OPTIONS = {
    "law": "mk-power",
    "mode": "closed-loop",
    "solve_run_id": None,
    "closed_loop": {},
}
#: One line of help per option (units in brackets), as the dashboard's Run page shows it;
#: ``closed_loop`` (a table) is given as JSON.
OPTION_HELP = {
    "law": "law family to fit (the law registry)",
    "mode": "curve: fit the torque history; closed-loop: fit the closed-loop trajectory",
    "solve_run_id": "stored solve run to fit to (id or prefix); blank: solve the case",
}
#: The value type of an option whose default is None (a blank form field leaves the default).
BLANK_TYPES = {"solve_run_id": str}
#: ``execute`` takes ``store_url=`` (the store that holds ``solve_run_id``).
READS_STORE = True


def option_choices() -> dict[str, tuple[str, ...]]:
    """The options with a closed set of values: the law registry's families, the fit modes."""
    from workbench.spinweb.design.families import FAMILIES
    from workbench.spinweb.design.pipeline import MODES

    return {"law": tuple(FAMILIES), "mode": MODES}


def _check_model(case: dict, law: str) -> None:
    """Fail before solving when the law cannot run on the case's model."""
    from workbench.spinweb.design.families import family

    model = case.get("model", {}).get("kind", "hub-coiled")
    if family(law).model != model:
        raise InputError(
            "--law",
            f"law {law!r} runs on the {family(law).model} model, the case is {model}",
            "pick a law of the case's model",
        )


def load_reference(
    case: dict,
    source: str,
    settings: dict,
    timings: dict,
    store_url: str | None = None,
    progress=None,
):
    """The reference trajectory: the stored solve ``solve_run_id`` (in the store at
    ``store_url``), else the case solved (``progress`` told each mesh pass)."""
    from workbench.spinweb.design.pipeline import reference_from_case
    from workbench.spinweb.design.reference import from_record

    if settings["solve_run_id"]:
        from workbench.store import open_store

        store = open_store(store_url)
        try:
            return from_record(store.load(settings["solve_run_id"]))
        finally:
            store.close()
    _check_model(case, settings["law"])
    return reference_from_case(case, source, timings, progress)


def reference_steps(progress, job: str, reference, settings: dict) -> tuple:
    """(progress of the reference solve, progress of the rest) of a fit or design job: the
    solve takes the first half when the job solves the case (no ``reference`` given, no
    ``solve_run_id``), else the rest takes it all."""
    if reference is None and not settings["solve_run_id"]:
        return tuple(stages(progress, [f"{job}: solve · ", f"{job}: "]))
    return None, stages(progress, [f"{job}: "])[0]


def execute(
    case: dict, source: str, options: dict, progress=None, reference=None, store_url=None
) -> tuple[RunRecord, dict[str, Any]]:
    """Fit, validate and build the "fit" record (``design.pipeline.fit_record``)."""
    from pydantic import ValidationError

    from workbench.spinweb.design.closed_loop import ClosedLoopOptions
    from workbench.spinweb.design.pipeline import fit_law, fit_record
    from workbench.spinweb.design.validation import requirements_until

    settings = checked_options(options, OPTIONS, "fit")
    try:
        closed_loop = ClosedLoopOptions(**settings["closed_loop"])
    except ValidationError as error:
        raise input_error_from(error, "fit options.closed_loop") from None
    timings: dict[str, float] = {}
    solving, fitting = reference_steps(progress, "fit", reference, settings)
    if reference is None:
        reference = load_reference(case, source, settings, timings, store_url, solving)
    requirements = requirements_until(case, reference.final_time)
    outcome = fit_law(
        reference, settings["law"], settings["mode"], closed_loop, fitting, timings, requirements
    )
    record = fit_record(outcome, case, options, timings)
    return record, {"outcome": outcome}


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
