"""The design job: a law designed to the case's requirements, confirmed and judged.

Case: a web OCP case (solved here unless ``solve_run_id`` names a stored solve in the store at
``store_url``, an argument and never an option), or a spool OCP or spool physics case for the
spool law; its ``[requirements]`` table sets the limits.  Options: ``law`` (mk, mk-power,
mk-modified, spool),
``objective`` ("effort": least ∫M² dt; "closeness": nearest the optimal torque history),
``design`` (fields of :class:`~workbench.spinweb.design.designer.DesignOptions`), ``front``
(also compute the trade-off front), ``robust`` (fields of
:class:`~workbench.spinweb.design.robust_design.RobustDesignOptions`: the least-effort design
that passes with probability ≥ p under the Monte-Carlo uncertainty set), ``fe_case`` (an FE
case, as a file path or its parsed dict: check the design on the FE web and correct it there,
:mod:`workbench.spinweb.design.fe_correction`).

Record: status "pass" or "fail" (the confirming event simulation against every requirement),
metrics effort_ratio, closeness, ``margin_<requirement>`` and the validation metrics of the fit
job; payload law, mode "design", objective, parameters, fixed, units, verdicts, requirements,
bindings, the front rows and the FE correction; trajectories "closed_loop" and "optimal".
"""

from __future__ import annotations

from typing import Any

from workbench.errors import InputError, input_error_from
from workbench.store import RunRecord

from .common import checked_options, stages
from .fit import load_reference, reference_steps

OPTIONS = {
    "law": "mk-power",
    "objective": "effort",
    "solve_run_id": None,
    "design": {},
    "front": False,
    "fe_case": None,
    "robust": None,
}
#: One line of help per option (units in brackets), as the dashboard's Run page shows it;
#: ``design``, ``robust`` (tables) and ``fe_case`` are given as JSON.
OPTION_HELP = {
    "law": "law family to design (the law registry)",
    "objective": "effort: least ∫M² dt [N²m²s]; closeness: nearest the optimal torque history",
    "solve_run_id": "stored solve run as the reference (id or prefix); blank: solve the case",
    "front": "also sweep the trade-off front of the requirements",
}
#: The value type of an option whose default is None (a blank form field leaves the default).
BLANK_TYPES = {"solve_run_id": str}
#: ``execute`` takes ``store_url=`` (the store that holds ``solve_run_id``).
READS_STORE = True
#: Options that may name a file on this machine (refused for cases from the dashboard).
FILE_OPTIONS = ("fe_case",)


def option_choices() -> dict[str, tuple[str, ...]]:
    """The options with a closed set of values: the law registry's families, the objectives."""
    from typing import get_args

    from workbench.spinweb.design.designer import Objective
    from workbench.spinweb.design.families import FAMILIES

    return {"law": tuple(FAMILIES), "objective": get_args(Objective)}


def _design_options(settings: dict):
    from pydantic import ValidationError

    from workbench.spinweb.design.designer import DesignOptions

    try:
        return DesignOptions(objective=settings["objective"], **settings["design"])
    except ValidationError as error:
        raise input_error_from(error, "design options") from None


def _robust(settings: dict, reference, requirements, design_options, progress):
    from pydantic import ValidationError

    from workbench.spinweb.design.robust_design import RobustDesignOptions, robust_design

    try:
        options = RobustDesignOptions(**settings["robust"])
    except ValidationError as error:
        raise input_error_from(error, "design options.robust") from None
    law = settings["law"]
    return robust_design(law, reference, requirements, options, design_options, progress)


def check_law_options(law: str, fe_case: Any, robust: Any) -> None:
    """The spool law is designed on the analytical model alone: the FE web's arms are coiled on
    the hub (no spools), and the Monte-Carlo samples the hub-coiled model."""
    from workbench.spinweb.design.families import family

    if family(law).model == "hub-coiled":
        return
    if fe_case:
        raise InputError("--fe", f"the FE web has no spools to run {law!r} on", "leave out --fe")
    if robust is not None:
        raise InputError(
            "--robust",
            f"the Monte-Carlo samples hub-coiled webs, not {law!r}",
            "leave out --robust",
        )


def execute(
    case: dict, source: str, options: dict, progress=None, reference=None, store_url=None
) -> tuple[RunRecord, dict[str, Any]]:
    """Design, confirm, optionally sweep the front and correct on the FE web; build the record."""
    from workbench.spinweb.design.designer import design_law
    from workbench.spinweb.design.front import trade_off_front
    from workbench.spinweb.design.record import design_record
    from workbench.spinweb.requirements import case_requirements

    settings = checked_options(options, OPTIONS, "design")
    check_law_options(settings["law"], settings["fe_case"], settings["robust"])
    design_options = _design_options(settings)
    requirements = case_requirements(case)
    timings: dict[str, float] = {}
    solving, designing = reference_steps(progress, "design", reference, settings)
    if reference is None:
        reference = load_reference(case, source, settings, timings, store_url, solving)
    steps = [
        "",
        *(["front · "] if settings["front"] else []),
        *(["FE check · "] if settings["fe_case"] else []),
    ]
    told = dict(zip(steps, stages(designing, steps), strict=True))
    if settings["robust"] is not None:
        robust = _robust(settings, reference, requirements, design_options, told[""])
        result = robust.chosen.design
        objects: dict[str, Any] = {"robust": robust}
    else:
        result = design_law(reference, settings["law"], requirements, design_options, told[""])
        objects = {}
    objects.update(design=result, reference=reference)
    if settings["front"]:
        objects["front"] = trade_off_front(
            settings["law"], reference, requirements, design_options, told["front · "]
        )
    if settings["fe_case"]:
        from workbench.spinweb.design.fe_correction import correct_on_fe

        fe_case = settings["fe_case"]
        objects["fe"] = correct_on_fe(result, reference, fe_case, told["FE check · "])
    record = design_record(result, reference, case, options, objects, timings)
    return record, objects


def run(case: dict, source: str, options: dict, progress=None) -> RunRecord:
    return execute(case, source, options, progress)[0]
