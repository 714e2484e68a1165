"""``workbench design CASE_OR_RUN --law NAME``: a law designed to the case's requirements."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from workbench.commands.exits import exit_with, exits_on_error
from workbench.commands.fit import LawOption, TargetArgument, fit_inputs, print_verdicts
from workbench.commands.output import print_and_exit, print_parameters
from workbench.errors import InputError
from workbench.jobs.launch import DbOption, ForceOption, JsonOption, NoStoreOption, launch

OBJECTIVES = ("effort", "closeness")


def _print(summary: dict) -> None:
    typer.echo(f"law: {summary['law']} designed for {summary['objective']}: {summary['status']}")
    typer.echo(f"  {summary['message']}")
    print_parameters(summary)
    typer.echo(
        f"effort ∫M²/J* = {summary['effort_ratio']:.6g}, closeness = {summary['closeness']:.6g}"
    )
    print_verdicts(summary["verdicts"])
    if summary.get("robust"):
        typer.echo(f"robust: {summary['robust']['message']}")
    if summary.get("fe"):
        typer.echo(f"FE web: {summary['fe']['message']}")


def design_command(
    target: TargetArgument,
    law: LawOption,
    objective: Annotated[
        str, typer.Option("--objective", help="effort (least ∫M²) or closeness (to the optimum)")
    ] = "effort",
    fe: Annotated[
        Path | None, typer.Option("--fe", help="FE case: check on the FE web and correct there")
    ] = None,
    front: Annotated[
        Path | None, typer.Option("--front", help="also compute the trade-off front (HTML figure)")
    ] = None,
    robust: Annotated[
        float | None,
        typer.Option("--robust", help="pass with this probability under the uncertainty set"),
    ] = None,
    samples: Annotated[
        int, typer.Option("--samples", help="Monte-Carlo samples of --robust")
    ] = 1000,
    unconstrained: Annotated[
        bool,
        typer.Option(
            "--unconstrained", help="drop the requirements from the design, only judge them"
        ),
    ] = False,
    as_json: JsonOption = False,
    db: DbOption = None,
    no_store: NoStoreOption = False,
    force: ForceOption = False,
) -> None:
    """Design LAW to the case's [requirements]; exit 0 when every requirement passes, 1 if not."""
    from workbench.jobs.design import check_law_options

    err = Console(stderr=True)
    check_law_options(law, fe, robust)
    if objective not in OBJECTIVES:
        raise InputError(
            "--objective", f"unknown objective {objective!r}", "use effort or closeness"
        )
    case, options, source, extra = fit_inputs(target, law, "closed-loop", db)
    options = {k: v for k, v in options.items() if k != "mode"} | {"objective": objective}
    if fe is not None:
        from workbench.spinweb.case import case_data, load_case

        options["fe_case"] = case_data(fe, as_fe=True)  # its content: an edited file is a new run
        load_case(options["fe_case"], str(fe), fe.parent)  # validated before the design
    if front is not None:
        options["front"] = True
    if robust is not None:
        options["robust"] = {"probability": robust, "samples": samples}
    if unconstrained:
        options["design"] = {"enforce_requirements": False}
    with err.status(f"designing {law} ({objective}) for {source}"):
        launched = launch(
            "design",
            case,
            options,
            db=db,
            store=not no_store,
            force=force,
            source=source,
            **extra,
        )
    record = launched.record
    if record.status not in ("pass", "fail"):
        typer.echo(f"error: {record.message}", err=True)
        launched.finish()
        exit_with(record.success)
    payload = record.payload
    summary = {
        "law": payload["law"],
        "parameters": payload["parameters"],
        "fixed": payload["fixed"],
        "units": payload["units"],
        "status": record.status,
        "message": record.message,
        "verdicts": payload["verdicts"],
        "objective": payload["objective"],
        "effort_ratio": record.metrics.get("effort_ratio"),
        "closeness": record.metrics.get("closeness"),
        "bindings": payload["bindings"],
        "fe": payload.get("fe"),
        "robust": payload.get("robust"),
        "run_id": record.run_id,
    }
    if front is not None:
        import pandas as pd

        from workbench.spinweb.design.front import front_figure

        front_figure(pd.DataFrame(payload["front"])).write_html(front)
    print_and_exit(launched, summary, as_json, _print)


def register(app: typer.Typer) -> None:
    app.command("design")(exits_on_error(design_command))
