"""``workbench fit CASE_OR_RUN --law NAME``: fit a feedback law to an optimal solution."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from workbench.commands.exits import exits_on_error
from workbench.commands.output import print_and_exit, print_parameters
from workbench.errors import InputError
from workbench.jobs.launch import DbOption, ForceOption, JsonOption, NoStoreOption, launch

#: The case or stored solve a law is fitted or designed to, and the law family (fit, design).
TargetArgument = Annotated[
    str, typer.Argument(help="web OCP case (.toml) or the id of a solve run")
]
LawOption = Annotated[str, typer.Option("--law", help="mk, mk-power, mk-modified or spool")]


def fit_inputs(target: str, law: str, mode: str, db: str | None):
    """(case dict, options, source, extra) for a .toml case path or a stored solve run id."""
    from workbench.tomlfile import read_toml

    options = {"law": law, "mode": mode}
    if target.endswith(".toml"):
        return read_toml(Path(target)), options, target, {}
    from workbench.spinweb.design.reference import from_record
    from workbench.store import open_store

    store = open_store(db)
    try:
        record = store.load(target)
    finally:
        store.close()
    reference = from_record(record)
    options["solve_run_id"] = record.run_id
    return record.case, options, f"run {record.run_id}", {"reference": reference}


def number(value) -> str:
    """A metric for the text output (None: not available)."""
    return "n/a" if value is None or value != value else f"{value:.6g}"


def print_verdicts(verdicts: dict) -> None:
    """One line per requirement: pass, FAIL or not measured, with value, limit and margin."""
    typer.echo("requirements:")
    for name, item in verdicts.items():
        mark = ("pass" if item["pass"] else "FAIL") if item["measured"] else "not measured"
        typer.echo(
            f"  {name}: {mark} (value {number(item['value'])} {item['unit']}, "
            f"limit {number(item['limit'])}, margin {number(item['margin'])})"
        )


def _print(summary: dict) -> None:
    typer.echo(f"law: {summary['law']} ({summary['mode']} fit; {summary['message']})")
    typer.echo(f"verdict: {summary['status']}")
    print_parameters(summary)
    typer.echo(f"fit_error: {number(summary['fit_error'])}")
    typer.echo("validation:")
    for name, value in summary["validation"].items():
        typer.echo(f"  {name}: {number(value)}")
    print_verdicts(summary["verdicts"])


def fit_command(
    target: TargetArgument,
    law: LawOption,
    mode: Annotated[
        str, typer.Option("--mode", help="curve (M(ω) fit) or closed-loop (trajectory fit)")
    ] = "closed-loop",
    as_json: JsonOption = False,
    figure: Annotated[
        Path | None, typer.Option("--figure", help="write the law-vs-optimal figure (HTML)")
    ] = None,
    db: DbOption = None,
    no_store: NoStoreOption = False,
    force: ForceOption = False,
) -> None:
    """Fit LAW to an optimal solution; print its parameters, fit error, validation and verdict.

    Exit 0 when the law meets every requirement of the case, 1 when it fails one."""
    from workbench.spinweb.design.families import family
    from workbench.spinweb.design.pipeline import MODES

    err = Console(stderr=True)
    family(law)
    if mode not in MODES:
        raise InputError("--mode", f"unknown mode {mode!r}", f"use one of {', '.join(MODES)}")
    case, options, source, extra = fit_inputs(target, law, mode, db)
    with err.status(f"fitting {law} ({mode}) to {source}"):
        launched = launch(
            "fit",
            case,
            options,
            db=db,
            store=not no_store,
            force=force,
            source=source,
            need_objects=figure is not None,
            **extra,
        )
    record = launched.record
    payload = record.payload
    summary = {
        "law": payload["law"],
        "mode": payload["mode"],
        "status": record.status,
        "message": record.message,
        "parameters": payload["parameters"],
        "fixed": payload["fixed"],
        "units": payload["units"],
        "fit_error": record.metrics["fit_error"],
        "sensitivity": payload["sensitivity"],
        "validation": payload["validation"],
        "verdict": payload.get("verdict", record.status),
        "verdicts": payload.get("verdicts", {}),
        "run_id": record.run_id,
    }
    if figure is not None:
        from workbench.spinweb.design.figures import law_comparison_figure

        outcome = launched.objects["outcome"]
        fig = law_comparison_figure(outcome.reference, {law: outcome.validation.run})
        fig.write_html(figure)
    print_and_exit(launched, summary, as_json, _print)


def register(app: typer.Typer) -> None:
    app.command("fit")(exits_on_error(fit_command))
