"""``workbench show RUN``: one stored run (a unique prefix of its id is enough)."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from workbench.commands.exits import exits_on_error
from workbench.errors import InputError
from workbench.jobs.launch import DbOption
from workbench.store import RunRecord, open_store
from workbench.store.keys import json_safe


def record_summary(record: RunRecord) -> dict:
    """The record as JSON: what was asked, what came out, the trajectories' shapes."""
    return json_safe(
        {
            "run_id": record.run_id,
            "kind": record.kind,
            "case_name": record.case_name,
            "status": record.status,
            "message": record.message,
            "created": record.created.isoformat() if record.created else None,
            "key": record.key,
            "parent": record.parent,
            "software_version": record.software_version,
            "options": record.options,
            "metrics": record.metrics,
            "timings": record.timings,
            "trajectories": {
                name: {"rows": len(frame), "columns": list(frame.columns)}
                for name, frame in record.trajectories.items()
            },
            "payload": record.payload,
            "case": record.case,
        }
    )


def register(app: typer.Typer) -> None:
    @app.command("show")
    @exits_on_error
    def show_command(
        run: str = typer.Argument(..., help="run id (or a unique prefix, 4+ characters)"),
        as_json: bool = typer.Option(False, "--json", help="print the run as one JSON object"),
        csv_dir: Path | None = typer.Option(
            None, "--csv-dir", help="write each trajectory to DIR/NAME.csv"
        ),
        db: DbOption = None,
    ) -> None:
        """Print one stored run: inputs, status, metrics, timings and trajectories."""
        record = open_store(db).load(run)
        if csv_dir is not None and not csv_dir.is_dir():
            raise InputError("--csv-dir", f"{csv_dir} is not a folder", "create it first")
        if csv_dir is not None:
            for name, frame in record.trajectories.items():
                frame.to_csv(csv_dir / f"{name}.csv", index=False)
        summary = record_summary(record)
        if as_json:
            typer.echo(json.dumps(summary))
            return
        console = Console()
        for name in ("run_id", "kind", "case_name", "status", "message", "created", "parent"):
            console.print(f"{name}: {summary[name]}", markup=False)
        console.print(f"key: {record.key} (software {record.software_version})", markup=False)
        console.print(f"options: {json.dumps(summary['options'])}", markup=False)
        table = Table(title="metrics")
        table.add_column("name")
        table.add_column("value", justify="right")
        for name, value in record.metrics.items():
            table.add_row(name, f"{value:.10g}")
        console.print(table)
        timings = ", ".join(f"{name} {value:.3f} s" for name, value in record.timings.items())
        console.print(f"timings: {timings}", markup=False)
        for name, shape in summary["trajectories"].items():
            console.print(f"trajectory {name}: {shape['rows']} rows, {', '.join(shape['columns'])}")
