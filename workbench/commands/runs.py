"""``workbench runs``: list stored runs, newest first, filtered by kind, status and case."""

from __future__ import annotations

import json

import typer
from rich.console import Console
from rich.table import Table

from workbench.commands.exits import exits_on_error
from workbench.errors import InputError
from workbench.jobs.launch import DbOption
from workbench.store import RUN_KINDS, open_store

SHOWN_METRICS = ("objective", "omega_min", "torque_peak", "straight_time", "fit_error")


def register(app: typer.Typer) -> None:
    @app.command("runs")
    @exits_on_error
    def runs_command(
        kind: str | None = typer.Option(None, "--kind", help=f"one of {', '.join(RUN_KINDS)}"),
        status: str | None = typer.Option(None, "--status", help="e.g. optimal, ok, diverged"),
        case: str | None = typer.Option(None, "--case", help="case name"),
        limit: int = typer.Option(50, "--limit", help="most runs listed (0: all)"),
        as_json: bool = typer.Option(False, "--json", help="print the rows as JSON"),
        db: DbOption = None,
    ) -> None:
        """List stored runs (newest first); `workbench show RUN` prints one."""
        if kind is not None and kind not in RUN_KINDS:
            raise InputError("--kind", f"unknown kind {kind!r}", f"use {', '.join(RUN_KINDS)}")
        store = open_store(db)
        frame = store.query(kind=kind, status=status, case=case, limit=limit or None)
        total = store.count(kind=kind, status=status, case=case)
        if as_json:
            frame["created"] = frame["created"].map(lambda value: value.isoformat())
            rows = frame.astype(object).where(frame.notna(), None).to_dict(orient="records")
            typer.echo(json.dumps(rows))
            return
        table = Table(title=f"{len(frame)} of {total} runs in {store.url}")
        metrics = [name for name in SHOWN_METRICS if name in frame]
        for column in ("run id", "created (UTC)", "kind", "status", "case", *metrics, "message"):
            table.add_column(column, overflow="fold")
        for row in frame.itertuples(index=False):
            values = [f"{getattr(row, name):.6g}" for name in metrics]
            table.add_row(
                row.run_id[:12],
                row.created.strftime("%Y-%m-%d %H:%M:%S"),
                row.kind,
                row.status,
                row.case_name,
                *values,
                row.message[:60],
            )
        Console().print(table)
