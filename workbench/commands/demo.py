"""``workbench demo``: the main job end to end on the embedded defaults (``workbench.main_job``)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from workbench.commands.exits import exits_on_error
from workbench.jobs.launch import DbOption, ForceOption
from workbench.main_job import MainJobResult, run_main_job


def _number(value, digits: int = 4) -> str:
    return "—" if value is None or value != value else f"{value:.{digits}g}"


def summary_table(result: MainJobResult) -> Table:
    """One row per fitted law: parameters, fit, analytical and FE validation."""
    table = Table(title=f"Control laws fitted to {result.solve.case_name}")
    for column in (
        "law",
        "parameters",
        "fit error",
        "∫M² / optimum",
        "ω_min [rad/s]",
        "hub reversal",
        "final ω error",
        "FE status",
        "FE ω_final [rad/s]",
    ):
        table.add_column(column, justify="left" if column in {"law", "parameters"} else "right")
    fe_runs = result.fe_runs or [None] * len(result.fits)
    for fit, fe in zip(result.fits, fe_runs, strict=True):
        metrics = fit.metrics
        parameters = ", ".join(f"{k} = {v:.5g}" for k, v in fit.payload["parameters"].items())
        table.add_row(
            fit.payload["law"],
            parameters,
            _number(metrics.get("fit_error")),
            _number(metrics.get("torque_squared_ratio")),
            _number(metrics.get("omega_min")),
            "yes" if metrics.get("hub_reversal") else "no",
            _number(metrics.get("final_omega_error")),
            fe.status if fe else "—",
            _number(fe.metrics.get("omega_final")) if fe else "—",
        )
    return table


def register(app: typer.Typer) -> None:
    @app.command("demo")
    @exits_on_error
    def demo_command(
        db: DbOption = None,
        out: Annotated[Path, typer.Option(help="folder for the parameter tables")] = Path("out"),
        mode: Annotated[str, typer.Option(help="fit mode: closed-loop or curve")] = "closed-loop",
        fe: Annotated[bool, typer.Option(help="validate the laws on the FE web")] = True,
        force: ForceOption = False,
    ) -> None:
        """The main job: solve web case 1, fit the MK laws, validate them, store, export."""
        console = Console(stderr=True)
        with console.status("main job") as status:
            result = run_main_job(db, out, mode, fe, force, tell=lambda text: status.update(text))
        output = Console(width=160)
        solve = result.solve
        output.print(
            f"{solve.case_name}: {solve.status}, J = {solve.metrics['objective']:.10g} N² m² s, "
            f"switch at {solve.metrics.get('switch_time', float('nan')):.4g} s, "
            f"torque peak {solve.metrics.get('torque_peak', float('nan')):.4g} N m "
            f"(run {solve.run_id})"
        )
        output.print(summary_table(result))
        for path in result.files:
            output.print(f"wrote {path}")
        if result.reused:
            output.print(f"{result.reused} runs reused from the store (--force recomputes)")
        url = db or os.environ.get("WORKBENCH_DB") or "sqlite:///workbench.db"
        output.print(f"open the dashboard: workbench serve --db {url}")
