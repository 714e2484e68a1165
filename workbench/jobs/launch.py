"""Command-side runs with the store: reuse a finished run with the same key, else run and save.

The CLI commands call :func:`launch`; the shared ``--db``, ``--no-store`` and ``--force`` options
are defined here once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

import typer

from workbench.errors import ExitStatus, InputError, JobCrashed
from workbench.store import RunRecord, StoreError, open_store, run_key

from .registry import execute_job, job_inputs

DbOption = Annotated[
    str | None,
    typer.Option("--db", help="store URL (default $WORKBENCH_DB, else sqlite:///workbench.db)"),
]
NoStoreOption = Annotated[bool, typer.Option("--no-store", help="do not store the run")]
JsonOption = Annotated[bool, typer.Option("--json", help="print one JSON object")]
ForceOption = Annotated[
    bool, typer.Option("--force", help="recompute even when a finished run has the same key")
]


@dataclass
class Launched:
    """A command's run: the record, the in-memory objects (empty when reused), store outcome."""

    record: RunRecord
    objects: dict[str, Any] = field(default_factory=dict)
    reused: bool = False
    store_error: str | None = None

    @property
    def run_id(self) -> str | None:
        return self.record.run_id

    def run_line(self) -> str:
        """The line naming the run id (or why there is none)."""
        if self.store_error:
            return f"run not stored: {self.store_error}"
        if self.record.run_id is None:
            return "run not stored (--no-store)"
        if self.reused:
            return f"run id: {self.record.run_id} (stored result reused; --force recomputes)"
        return f"run id: {self.record.run_id}"

    def finish(self) -> None:
        """Print the run line on stderr; exit 3 when the store could not be written."""
        typer.echo(self.run_line(), err=True)
        if self.store_error:
            raise typer.Exit(ExitStatus.SYSTEM_FAILURE)


def launch(
    kind: str,
    case: str | Path | Mapping[str, Any],
    options: Mapping[str, Any] | None = None,
    *,
    db: str | None = None,
    store: bool = True,
    force: bool = False,
    source: str = "case",
    need_objects: bool = False,
    progress=None,
    **extra: Any,
) -> Launched:
    """Run ``kind`` on ``case`` unless a finished run with the same key is stored.

    ``need_objects`` (figures that need in-memory results) always recomputes.  Bad input raises
    InputError before anything runs or is stored; a store that cannot be opened too.  A job
    that crashed is stored with status "error" and raises :class:`JobCrashed` with its message.
    ``db`` is also the store a job reads stored runs from; it is never a job option.
    """
    options = dict(options or {})
    data, source = job_inputs(kind, case, source)
    results = open_store(db) if store else None
    key = run_key(kind, data, options)
    if results is not None and not force and not need_objects:
        found = results.find_key(key)
        if found is not None:
            launched = Launched(results.load(found), reused=True)
            results.close()
            return launched
    record, objects = execute_job(kind, data, options, progress, source, store_url=db, **extra)
    if record.status == "invalid":
        if results is not None:
            results.close()
        raise InputError("", record.message)
    launched = Launched(record, objects)
    if results is not None:
        record.key = key
        try:
            results.save(record)
        except StoreError as error:
            launched.store_error = str(error)
        finally:
            results.close()
    if record.status == "error":
        raise JobCrashed(f"{kind} job", record.message, launched.run_line())
    return launched
