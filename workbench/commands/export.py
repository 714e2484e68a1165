"""``workbench export --format FMT --out FILE``: the control-law parameter table of fit runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from workbench.errors import InputError
from workbench.jobs.launch import DbOption


def export_table(db: str | None, case: str | None, run_ids: list[str] | None):
    """The table of the stored "ok" fit runs (newest per case, law and mode)."""
    from workbench.design.table import table_from_records
    from workbench.store import open_store

    store = open_store(db)
    try:
        runs = store.query(kind="fit", status="ok", case=case, run_ids=run_ids or None)
        if runs.empty:
            raise InputError("store", "no finished fit runs match", "run `workbench fit` first")
        records = [store.load(run_id) for run_id in runs["run_id"]]
    finally:
        store.close()
    newest = {}
    for record in records:  # the query is newest first
        newest.setdefault((record.case_name, record.payload["law"], record.payload["mode"]), record)
    return table_from_records(newest.values())


def export_command(
    fmt: Annotated[str, typer.Option("--format", help="csv, json, latex or xlsx")],
    out: Annotated[Path, typer.Option("--out", help="file to write")],
    case: Annotated[str | None, typer.Option("--case", help="only this case name")] = None,
    run: Annotated[list[str] | None, typer.Option("--run", help="only these fit run ids")] = None,
    db: DbOption = None,
) -> None:
    """Write the control-law parameter table (one row per case × law × mode) of stored fits."""
    from workbench.design.table import FORMATS, write_table

    try:
        if fmt not in FORMATS:
            raise InputError(
                "--format", f"unknown format {fmt!r}", f"use one of {', '.join(FORMATS)}"
            )
        table = export_table(db, case, run)
        write_table(table, out, fmt)
    except InputError as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(2) from None
    typer.echo(f"wrote {len(table)} rows to {out}")


def register(app: typer.Typer) -> None:
    app.command("export")(export_command)
