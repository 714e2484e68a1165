"""``workbench batch SWEEP.toml``: run a parameter sweep on Dask and store every point."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from workbench.commands.exits import exit_with, exits_on_error
from workbench.errors import InputError
from workbench.jobs.launch import DbOption, ForceOption

#: Metrics shown in the sweep table when present (all are in --json).
SHOWN_METRICS = ("objective", "omega_min", "straight_time", "torque_peak", "fit_error")


def register(app: typer.Typer) -> None:
    @app.command("batch")
    @exits_on_error
    def batch_command(
        sweep_file: Path = typer.Argument(..., help="sweep file (TOML)"),
        workers: int | None = typer.Option(
            None, "--workers", help="LocalCluster worker processes (default: one per core)"
        ),
        scheduler: str | None = typer.Option(
            None, "--scheduler", help="an existing Dask scheduler, e.g. tcp://host:8786"
        ),
        db: DbOption = None,
        force: ForceOption = False,
        as_json: bool = typer.Option(False, "--json", help="print the points as JSON"),
        quiet: bool = typer.Option(False, "--quiet", help="no progress bar"),
    ) -> None:
        """Run every point of a sweep not yet stored (finished keys are skipped; rerunnable)."""
        from workbench.batch import load_sweep, run_sweep
        from workbench.store import open_store

        if workers is not None and workers < 1:
            raise InputError("--workers", f"{workers} workers", "give at least 1")
        sweep = load_sweep(sweep_file)
        store = open_store(db)
        report = run_sweep(
            sweep, store, workers=workers, scheduler=scheduler, force=force,
            show_progress=not quiet,
        )  # fmt: skip
        frame = report.to_dataframe(sweep, store)
        if as_json:
            rows = frame.astype(object).where(frame.notna(), None).to_dict("records")
            typer.echo(json.dumps(rows))
        else:
            metrics = [name for name in SHOWN_METRICS if name in frame][:3]
            shown = frame[["point", *sweep.parameters, "status", *metrics, "run_id"]].copy()
            shown["run_id"] = shown["run_id"].map(lambda value: value[:12] if value else "")
            table = Table(title=f"sweep {sweep.name}: {sweep.command} over {len(frame)} points")
            for column in shown.columns:
                table.add_column(str(column))
            for row in shown.itertuples(index=False):
                table.add_row(*[f"{v:.6g}" if isinstance(v, float) else str(v) for v in row])
            Console().print(table)
        Console(stderr=True).print(
            f"{report.status}: {report.computed} computed, {report.reused} already stored "
            f"({report.message}) in {report.wall_seconds:.1f} s; store {store.url}"
        )
        exit_with(report.success)
