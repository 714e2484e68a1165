"""``workbench export --format FMT --out FILE``: the control-law table of fit and design runs.

Every judged law is exported, passing or failing: the table's ``verdict``, ``failing`` and
``margin_<name>`` columns say which (:mod:`workbench.spinweb.design.table`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from workbench.commands.exits import exits_on_error
from workbench.errors import InputError
from workbench.jobs.launch import DbOption

#: The statuses of a judged law run (a fit that found no finite parameters is "failed").
JUDGED = ("pass", "fail")


def sweep_fit_runs(sweep_file: Path, store) -> list[str]:
    """The stored runs of a fit sweep's points (``command = "fit"``), in point order."""
    from workbench.batch.runner import sweep_runs
    from workbench.batch.sweep import load_sweep

    sweep = load_sweep(sweep_file)
    if sweep.command != "fit":
        raise InputError(
            f"--sweep {sweep_file}",
            f"a {sweep.command} sweep has no fitted laws",
            'export a sweep with command = "fit"',
        )
    found = sweep_runs(sweep, store)["run_id"].dropna().tolist()
    if not found:
        raise InputError(
            f"--sweep {sweep_file}", "no point is stored", "run `workbench batch` first"
        )
    return found


def export_table(
    db: str | None, case: str | None, run_ids: list[str] | None, sweep: Path | None = None
):
    """The table of the stored judged fit and design runs (status "pass" or "fail"): the given
    run ids and a fit sweep's points, one row each (oldest first), or else the newest run per
    case, law and mode."""
    import pandas as pd

    from workbench.spinweb.design.table import LAW_KINDS, table_from_records
    from workbench.store import open_store

    store = open_store(db)
    try:
        if sweep is not None:
            run_ids = [*(run_ids or []), *sweep_fit_runs(sweep, store)]
        found = [
            store.query(kind=kind, status=status, case=case, run_ids=run_ids or None)
            for kind in LAW_KINDS
            for status in JUDGED
        ]
        runs = pd.concat(found).sort_values(["created", "run_id"], ascending=[False, True])
        if runs.empty:
            raise InputError(
                "store", "no judged fit or design runs match", "run `workbench fit` first"
            )
        records = [store.load(run_id) for run_id in runs["run_id"]]
    finally:
        store.close()
    if run_ids:
        return table_from_records(reversed(records))
    newest = {}
    for record in records:  # the query is newest first
        newest.setdefault((record.case_name, record.payload["law"], record.payload["mode"]), record)
    return table_from_records(newest.values())


def export_command(
    fmt: Annotated[str, typer.Option("--format", help="csv, json, latex or xlsx")],
    out: Annotated[Path, typer.Option("--out", help="file to write")],
    case: Annotated[str | None, typer.Option("--case", help="only this case name")] = None,
    run: Annotated[
        list[str] | None, typer.Option("--run", help="only these fit or design run ids")
    ] = None,
    sweep: Annotated[
        Path | None, typer.Option("--sweep", help="only the runs of this fit sweep (TOML)")
    ] = None,
    db: DbOption = None,
) -> None:
    """Write the control-law table (one row per case × law × mode) of stored fits and designs,
    passing and failing ones alike (the verdict and failing columns mark them)."""
    from workbench.spinweb.design.table import FORMATS, write_table

    if fmt not in FORMATS:
        raise InputError("--format", f"unknown format {fmt!r}", f"use one of {', '.join(FORMATS)}")
    table = export_table(db, case, run, sweep)
    write_table(table, out, fmt)
    typer.echo(f"wrote {len(table)} rows to {out}")


def register(app: typer.Typer) -> None:
    app.command("export")(exits_on_error(export_command))
