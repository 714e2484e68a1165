"""``workbench robust CASE --law NAME --samples N``: Monte-Carlo robustness of a fitted law."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import Progress

from workbench.commands.exits import exits_on_error
from workbench.commands.output import print_and_exit
from workbench.errors import InputError
from workbench.jobs.launch import DbOption, ForceOption, JsonOption, NoStoreOption, launch

from .fit import number


def _parameters(items: list[str]) -> dict[str, float] | None:
    from workbench.spinweb.cases import parse_value

    if not items:
        return None
    values = {}
    for item in items:
        key, sep, text = item.partition("=")
        value = parse_value(text.strip())
        if not sep or isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"--set {item}", "expected NAME=NUMBER", "e.g. --set torque_max=3000")
        if value != value:
            raise InputError(f"--set {key.strip()}", "must be finite (got nan)")
        values[key.strip()] = float(value)
    return values


def _print(summary: dict) -> None:
    low, high = summary["ci95"]
    typer.echo(f"verdict: {summary['status']} ({summary['message']})")
    typer.echo(f"law: {summary['law']} {summary['parameters']}")
    typer.echo(f"success_rate: {number(summary['success_rate'])} (ci95 {low:.4f}, {high:.4f})")
    typer.echo(f"reversal_rate: {number(summary['reversal_rate'])}")
    for curve, key in (("delay", "delay"), ("scale", "scale")):
        typer.echo(f"margin vs {curve}:")
        for point in summary["margins"][curve]:
            typer.echo(
                f"  {key} {point[key]:8.4g}: success {number(point['success_rate'])} "
                f"[{point['ci95_low']:.3f}, {point['ci95_high']:.3f}] of {point['runs']}"
            )
    typer.echo(f"design: {summary['design']['message']}")


def robust_command(
    case: Annotated[Path, typer.Argument(help="web OCP case or physics case (TOML)")],
    law: Annotated[str, typer.Option("--law", help="mk, mk-power or mk-modified")],
    samples: Annotated[int, typer.Option("--samples", help="Monte-Carlo samples")] = 200,
    seed: Annotated[int, typer.Option("--seed", help="random seed (>= 0)")] = 0,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="law parameter NAME=VALUE (default: fit the case)"),
    ] = None,
    fit_run: Annotated[
        str | None, typer.Option("--fit-run", help="take the law from this stored fit run")
    ] = None,
    margin_samples: Annotated[
        int, typer.Option("--margin-samples", help="samples per margin-curve point")
    ] = 50,
    workers: Annotated[int | None, typer.Option("--workers", help="processes")] = None,
    target: Annotated[
        float | None,
        typer.Option("--target", help="success probability to reach (lower bound; 0.95)"),
    ] = None,
    as_json: JsonOption = False,
    figure: Annotated[
        Path | None, typer.Option("--figure", help="write the margin curves (HTML)")
    ] = None,
    db: DbOption = None,
    no_store: NoStoreOption = False,
    force: ForceOption = False,
) -> None:
    """Success probability (95 % CI) of LAW under the uncertainty set, and the margin curves.

    Exit 0 when the lower bound of the success rate reaches the target, 1 when it does not."""
    from workbench.spinweb.design.families import family
    from workbench.tomlfile import read_toml

    family(law)
    if samples < 1:
        raise InputError("--samples", f"need at least one sample (got {samples})")
    options = {
        "law": law,
        "samples": samples,
        "seed": seed,
        "parameters": _parameters(set_ or []),
        "fit_run_id": fit_run,
        "robustness": {"margin_samples": margin_samples, "workers": workers},
    }
    if target is not None:
        options["target"] = target
    data = read_toml(case)
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"robustness of {law}", total=1.0)
        launched = launch(
            "robust",
            data,
            options,
            db=db,
            store=not no_store,
            force=force,
            source=str(case),
            need_objects=figure is not None,
            progress=lambda fraction, text: bar.update(task, completed=fraction),
        )
    record = launched.record
    payload = record.payload
    summary = {
        key: payload[key]
        for key in ("law", "parameters", "success_rate", "ci95", "reversal_rate", "margins")
    }
    summary.update(
        status=record.status,
        target=payload["target"],
        criteria=payload["criteria"],
        verdicts=payload["verdicts"],
        design=payload["design"],
        message=record.message,
        run_id=record.run_id,
    )
    if figure is not None:
        from workbench.spinweb.design.figures import margin_figure

        margin_figure({law: launched.objects["report"]}).write_html(figure)
    print_and_exit(launched, summary, as_json, _print)


def register(app: typer.Typer) -> None:
    app.command("robust")(exits_on_error(robust_command))
