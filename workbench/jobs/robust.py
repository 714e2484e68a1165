"""The robust job: Monte-Carlo robustness of an MK-family law and the design aid.

Which law: ``parameters`` (free parameters by name) if given; else a stored fit run
(``fit_run_id``, in the store at the ``store_url`` argument); else the case's own [law] when it
is a physics case with that law; else the web OCP case is solved and the law fitted
(``mode``).  Options also take ``samples`` (at most :data:`~workbench.limits.MAX_SAMPLES`),
``seed`` and every field of :class:`~workbench.spinweb.design.robustness.RobustnessOptions`,
plus ``target`` and ``safety_margin`` of the design aid.  The lanes are judged with the case's
``[requirements]`` up to the reference's t_f; the status is "pass" when the 95 % Wilson lower
bound of the success rate is ≥ ``target`` (default
:data:`~workbench.spinweb.design.robustness.TARGET_PROBABILITY`, also the design aid's
robust-scale threshold), else "fail".  Payload: law, parameters, success_rate, ci95,
reversal_rate, margins {"delay", "scale"}, design (the recommended M̂), uncertainty, verdict,
verdicts (one requirement, ``success_probability``, as the other judged runs carry theirs),
target, criteria.
"""

from __future__ import annotations

import time
from typing import Any

from workbench.errors import InputError, input_error_from
from workbench.limits import MAX_SAMPLES
from workbench.spinweb.design.robustness import TARGET_PROBABILITY, RobustnessReport
from workbench.spinweb.requirements import RequirementVerdict
from workbench.store import RunRecord, to_record

from .common import case_folder, checked_options, stages

OPTIONS = {
    "law": "mk-power",
    "samples": 200,
    "seed": 0,
    "parameters": None,
    "fit_run_id": None,
    "mode": "closed-loop",
    "target": None,
    "safety_margin": 0.25,
    "robustness": {},
}
#: One line of help per option (units in brackets), as the dashboard's Run page shows it;
#: ``parameters`` and ``robustness`` (tables) are given as JSON.
OPTION_HELP = {
    "law": "law family (the hub-coiled laws of the law registry)",
    "samples": f"Monte-Carlo samples [1 to {MAX_SAMPLES}]",
    "seed": "random seed of the samples",
    "fit_run_id": "stored fit run whose law is sampled (id or prefix); blank: fit the case",
    "mode": "how the law is fitted when no fit run is given",
    "target": f"least success probability, 95 % lower bound [0 to 1]; blank: {TARGET_PROBABILITY}",
    "safety_margin": "share added to the robust torque bound M̂ [fraction]",
}
#: The value type of an option whose default is None (a blank form field leaves the default).
BLANK_TYPES = {"fit_run_id": str, "target": float}
#: ``execute`` takes ``store_url=`` (the store that holds ``fit_run_id``).
READS_STORE = True


def option_choices() -> dict[str, tuple[str, ...]]:
    """The options with a closed set of values: the hub-coiled laws, the fit modes."""
    from workbench.spinweb.design.families import FAMILIES
    from workbench.spinweb.design.pipeline import MODES

    laws = tuple(key for key, family in FAMILIES.items() if family.model == "hub-coiled")
    return {"law": laws, "mode": MODES}


def _from_fit_record(run_id: str, store_url: str | None, key: str):
    from workbench.spinweb.cases import case_parameters
    from workbench.spinweb.design.families import family
    from workbench.spinweb.design.reference import from_frames
    from workbench.store import open_store

    store = open_store(store_url)
    try:
        record = store.load(run_id)
    finally:
        store.close()
    if record.kind != "fit" or record.payload.get("law") != key:
        raise InputError("--law", f"run {run_id} is not a fit of law {key!r}")
    frame = record.trajectories["optimal"]
    reference = from_frames([frame], case_parameters(record.case), case_name=record.case_name)
    theta = list(record.payload["parameters"].values())
    return family(key).build(theta, reference), reference


def fits_a_law(case: dict, settings: dict) -> bool:
    """Whether the job solves the case and fits the law (no parameters, no fit run given)."""
    from workbench.spinweb.case import WEB_OCP_KINDS, case_kind

    given = settings["fit_run_id"] or settings["parameters"] is not None
    return not given and case_kind(case) in WEB_OCP_KINDS


def _law_and_reference(
    case: dict,
    source: str,
    settings: dict,
    timings: dict,
    store_url: str | None = None,
    steps: tuple = (None, None),
):
    """The law and its reference (see the module doc); ``steps``: the progress of the case's
    solve and of the fit, when :func:`fits_a_law`."""
    from workbench.spinweb.case import WEB_OCP_KINDS, case_kind
    from workbench.spinweb.cases import case_parameters
    from workbench.spinweb.design.families import family
    from workbench.spinweb.design.pipeline import fit_law, nominal_reference, reference_from_case

    key = settings["law"]
    chosen = family(key)
    if chosen.model != "hub-coiled":
        raise InputError("--law", f"robustness runs cover the hub-coiled laws, not {key!r}")
    if (case.get("model") or {}).get("kind") == "spool-coiled":  # refused before any solve
        raise InputError(
            "case", "robustness runs cover hub-coiled webs, not a spool case", "choose a web case"
        )
    if settings["fit_run_id"]:
        return _from_fit_record(settings["fit_run_id"], store_url, key)
    parameters = case_parameters(case, case_folder(source))
    name = case.get("case", {}).get("name", "")
    given = settings["parameters"]
    if given is None and case_kind(case) not in WEB_OCP_KINDS:
        table = dict(case.get("law", {}))
        if table.get("name") != chosen.law_name:
            raise InputError(
                "--law",
                f"the case's law is {table.get('name')!r}, not {chosen.law_name!r}",
                "give --set parameters or a web OCP case to fit",
            )
        given = {n: table[n] for n in chosen.names if n in table}
    if given is not None:
        missing = [n for n in chosen.names if n not in given]
        if missing:
            raise InputError(f"parameters.{missing[0]}", f"law {key!r} needs {missing[0]}")
        law = chosen.law_for([given[n] for n in chosen.names], parameters)
        return law, nominal_reference(law, parameters, name)
    solving, fitting = steps
    reference = reference_from_case(case, source, timings, solving)
    outcome = fit_law(reference, key, settings["mode"], progress=fitting, timings=timings)
    return outcome.law, reference


def execute(
    case: dict, source: str, options: dict, progress=None, store_url=None
) -> tuple[RunRecord, dict[str, Any]]:
    """Run the Monte-Carlo and the design aid; build the "robust" record."""
    from pydantic import ValidationError

    from workbench.spinweb.design.design_aid import recommend_torque
    from workbench.spinweb.design.robustness import (
        RobustnessOptions,
        run_robustness,
        success_limits,
    )
    from workbench.spinweb.design.validation import requirements_until

    settings = checked_options(options, OPTIONS, "robust")
    if not 1 <= settings["samples"] <= MAX_SAMPLES:
        raise InputError(
            "robust options.samples",
            f"must be from 1 to {MAX_SAMPLES} (got {settings['samples']})",
            "give fewer samples",
        )
    try:
        robust_options = RobustnessOptions(
            samples=settings["samples"], seed=settings["seed"], **settings["robustness"]
        )
    except ValidationError as error:
        raise input_error_from(error, "robust options") from None
    timings: dict[str, float] = {}
    target = TARGET_PROBABILITY if settings["target"] is None else float(settings["target"])
    if not 0 < target <= 1:
        raise InputError("robust options.target", f"must be in (0, 1] (got {target:g})")
    prefixes = ["robust: solve · ", "robust: fit · "] if fits_a_law(case, settings) else []
    *steps, sampling = stages(progress, [*prefixes, "robust: "])
    law, reference = _law_and_reference(
        case, source, settings, timings, store_url, tuple(steps) or (None, None)
    )
    requirements = requirements_until(case, reference.final_time)
    started = time.perf_counter()
    report = run_robustness(
        law,
        reference.parameters,
        reference.final_time,
        robust_options,
        sampling,
        settings["law"],
        requirements,
        target,
    )
    timings["monte_carlo"] = time.perf_counter() - started
    started = time.perf_counter()
    advice = recommend_torque(law, reference, report, target, settings["safety_margin"])
    timings["design_aid"] = time.perf_counter() - started
    recommended = advice.torque_max_recommended
    metrics = {
        "success_rate": report.success_rate,
        "ci95_low": report.ci95[0],
        "ci95_high": report.ci95[1],
        "reversal_rate": report.reversal_rate,
        "torque_max": float(law.torque_max),
        "torque_max_recommended": float("nan") if recommended is None else recommended,
    }
    payload = {
        **report.summary(),
        "design": advice.summary(),
        "uncertainty": robust_options.uncertainty.model_dump(),
        "verdict": report.status,
        "verdicts": {"success_probability": success_verdict(report, target).to_dict()},
        "target": target,
        "criteria": success_limits(requirements, robust_options).to_dict(),
    }
    record = to_record(
        report,
        "robust",
        reference.case_name or case.get("case", {}).get("name", ""),
        case,
        options,
        message=f"{report.message}; {advice.message}",
        metrics=metrics,
        payload=payload,
        trajectories={"samples": report.table},
        timings=timings,
        parent=settings["fit_run_id"],
    )
    return record, {"report": report, "advice": advice, "law": law, "reference": reference}


def success_verdict(report: RobustnessReport, target: float) -> RequirementVerdict:
    """The robust run's one requirement: the 95 % Wilson lower bound of its success rate ≥ p
    (passed as the report's own status says: :func:`~.robustness.run_robustness` judges it)."""
    low = float(report.ci95[0])
    description = "P(every requirement met) ≥ p, by the 95 % Wilson lower bound"
    passed = report.status == report.success_status
    return RequirementVerdict(
        "success_probability", description, "1", low, target, low - target, passed
    )


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
