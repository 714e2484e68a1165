"""``workbench fe CASE.toml``: finite-element simulation of the folded web's deployment."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from workbench.commands.exits import exit_with, exits_on_error
from workbench.commands.settings import parse_settings
from workbench.jobs.launch import DbOption, ForceOption, JsonOption, NoStoreOption, launch

from .fit import print_verdicts


def fe_command(
    case: Annotated[Path, typer.Argument(help="FE case file (TOML with an [fe] table)")],
    law: Annotated[str | None, typer.Option("--law", help="law name (default: the case's)")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override KEY=VALUE (fe.*, law, parameters; dotted ok)"),
    ] = None,
    t_end: Annotated[float | None, typer.Option("--t-end", help="simulated time [s]")] = None,
    as_json: JsonOption = False,
    frames: Annotated[
        Path | None, typer.Option("--frames", help="write a plotly animation (HTML)")
    ] = None,
    compare_html: Annotated[
        Path | None,
        typer.Option("--compare", help="also run the analytical model; write the figure (HTML)"),
    ] = None,
    db: DbOption = None,
    no_store: NoStoreOption = False,
    force: ForceOption = False,
) -> None:
    """Run the FE web of CASE.toml; exit 0 when it meets the case's requirements, 1 when it
    fails one or diverged, 2 on bad input.

    ``--frames`` and ``--compare`` need the in-memory results, so they always recompute."""
    from workbench.spinweb.case import case_data

    err = Console(stderr=True)
    settings = parse_settings(set_ or [], "fe.mesh_width=5")
    if t_end is not None:
        settings["fe.t_end"] = t_end
    data = case_data(case, law, settings, as_fe=True)
    launched = launch(
        "fe",
        data,
        {"compare": compare_html is not None},
        db=db,
        store=not no_store,
        force=force,
        source=str(case),
        need_objects=frames is not None or compare_html is not None,
        progress=lambda _fraction, text: err.print(text),
        show_progress=True,
    )
    record = launched.record
    summary = record.payload["summary"]
    beta = summary.get("damping_beta")
    why = "0.9 · min L_e/c" + (f", reduced for damping β = {beta:g} s" if beta else "")
    err.print(f"Δt = {record.payload['dt']:.6g} s ({why}), {record.payload['steps']} steps")
    if compare_html is not None:
        from workbench.spinweb.fe.compare import comparison_figure

        comparison_figure(launched.objects["comparison"], record.case_name).write_html(compare_html)
    if frames is not None:
        from workbench.spinweb.fe.animation import animation_figure

        objects = launched.objects
        animation_figure(objects["model"], objects["result"]).write_html(frames)
    verdicts = record.payload.get("verdicts", {})
    if as_json:
        judged = {
            "fe_status": summary["status"],
            "status": record.status,
            "message": record.message,
            "verdicts": verdicts,
            "unmeasured": record.payload.get("unmeasured", []),
        }
        typer.echo(json.dumps({**summary, **judged, "run_id": record.run_id}))
    else:
        typer.echo(f"status: {record.status} ({record.message})")
        for key, value in summary.items():
            if key not in ("status", "message"):
                typer.echo(f"{key}: {value:.6g}" if isinstance(value, float) else f"{key}: {value}")
        print_verdicts(verdicts)
    launched.finish()
    exit_with(record.success)


def register(app: typer.Typer) -> None:
    app.command("fe")(exits_on_error(fe_command))
