"""``workbench simulate CASE.toml``: forward simulation of a physics case under a feedback law."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from workbench.commands.exits import exit_with, exits_on_error
from workbench.commands.settings import parse_settings
from workbench.jobs.launch import DbOption, ForceOption, JsonOption, NoStoreOption, launch


def simulate_command(
    case: Annotated[Path, typer.Argument(help="physics case file (TOML)")],
    law: Annotated[str | None, typer.Option("--law", help="law name (default: the case's)")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override KEY=VALUE (law, parameters, simulation; dotted ok)"),
    ] = None,
    t_end: Annotated[float | None, typer.Option("--t-end", help="end time [s]")] = None,
    as_json: JsonOption = False,
    csv: Annotated[Path | None, typer.Option("--csv", help="write the time histories")] = None,
    db: DbOption = None,
    no_store: NoStoreOption = False,
    force: ForceOption = False,
) -> None:
    """Simulate CASE.toml; exit 0 when the run finished, 1 if it diverged, 2 on bad input."""
    from workbench.spinweb.case import case_data

    err = Console(stderr=True)
    settings = parse_settings(set_ or [], "torque_max=3000")
    if t_end is not None:
        settings["simulation.t_end"] = t_end
    data = case_data(case, law, settings)
    law_name = data.get("law", {}).get("name", "none")
    with err.status(f"simulating {case.name} with law {law_name!r}"):
        launched = launch(
            "simulate", data, {}, db=db, store=not no_store, force=force, source=str(case)
        )
    record = launched.record
    if csv is not None:
        frame = record.trajectories["simulation"]
        angle = "alpha" if "alpha" in frame else "phi"
        columns = ["t", "omega", angle, f"{angle}_dot", "torque", "L", "regime"]
        frame[columns].to_csv(csv, index=False)
    summary = record.payload["summary"]
    if as_json:
        typer.echo(json.dumps({**summary, "run_id": record.run_id}))
    else:
        typer.echo(f"status: {record.status} ({record.message})")
        for key in ("t_end", "omega_min", "omega_final", "alpha_final", "torque_peak"):
            typer.echo(f"{key}: {summary[key]:.6g}")
        for key in ("power_peak", "angular_momentum_final"):
            typer.echo(f"{key}: {summary[key]:.6g}")
        for event in summary["events"]:
            typer.echo(f"  t = {event['t']:10.4f} s  {event['kind']:13s} {event['detail']}")
    launched.finish()
    exit_with(record.success)


def register(app: typer.Typer) -> None:
    app.command("simulate")(exits_on_error(simulate_command))
