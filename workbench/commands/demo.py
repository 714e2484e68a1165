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
from workbench.main_job import MainJobResult, failing_requirements, run_main_job


def _number(value, digits: int = 4) -> str:
    return "—" if value is None or value != value else f"{value:.{digits}g}"


def _fe_verdict(fe) -> str:
    """The FE run's status, with its failing requirements when it fails."""
    if fe is None:
        return "—"
    failing = failing_requirements(fe).replace(";", ", ")
    return f"{fe.status.upper()} ({failing})" if failing else fe.status


def summary_table(result: MainJobResult) -> Table:
    """One row per law: parameters, analytical validation with its verdict and failing
    requirements, and the FE verdict (a failing law is never shown as valid)."""
    table = Table(title=f"Control laws designed for {result.solve.case_name}")
    for column in (
        "law",
        "parameters",
        "∫M² / optimum",
        "ω_min [rad/s]",
        "hub reversal",
        "final ω error",
        "verdict",
        "failing requirements",
        "FE verdict",
        "FE ω_final [rad/s]",
    ):
        left = {"law", "parameters", "failing requirements"}
        table.add_column(column, justify="left" if column in left else "right")
    fe_runs = {id(law): fe for law, fe in zip(result.judged, result.fe_runs, strict=False)}
    for law in result.laws:
        metrics = law.metrics
        fe = fe_runs.get(id(law))
        parameters = ", ".join(f"{k} = {v:.5g}" for k, v in law.payload["parameters"].items())
        table.add_row(
            law.payload["law"],
            parameters,
            _number(metrics.get("torque_squared_ratio")),
            _number(metrics.get("omega_min")),
            "yes" if metrics.get("hub_reversal") else "no",
            _number(metrics.get("final_omega_error")),
            law.status if law.status == "pass" else law.status.upper(),
            failing_requirements(law).replace(";", ", ") or "—",
            _fe_verdict(fe),
            _number(fe.metrics.get("omega_final")) if fe else "—",
        )
    return table


def register(app: typer.Typer) -> None:
    @app.command("demo")
    @exits_on_error
    def demo_command(
        db: DbOption = None,
        out: Annotated[Path, typer.Option(help="folder for the parameter tables")] = Path("out"),
        objective: Annotated[
            str, typer.Option(help="design objective: effort (least ∫M² dt) or closeness")
        ] = "effort",
        fe: Annotated[bool, typer.Option(help="validate the laws on the FE web")] = True,
        force: ForceOption = False,
    ) -> None:
        """The main job: solve web case 1, design the MK laws to its requirements, validate them
        on the FE web, store, export."""
        console = Console(stderr=True)
        with console.status("main job") as status:
            result = run_main_job(
                db, out, objective, fe, force, tell=lambda text: status.update(text)
            )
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
        from workbench.store.engine import make_url_text

        output.print(f"open the dashboard: workbench serve --db {make_url_text(url)}")
