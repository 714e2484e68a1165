"""The client side of a sweep: skip finished keys, submit the rest to Dask, store each result.

The client is the only writer: workers return :class:`~workbench.batch.tasks.PointOutcome`s and
the client saves each record as it arrives, so a sweep stopped at any moment keeps every point
finished so far and a rerun computes only the rest.  A point whose worker is lost is retried
(``retries``); points of a solve sweep wait for their neighbour and start from its solution.
"""

from __future__ import annotations

import logging
import os
import time
from collections import Counter
from contextlib import contextmanager
from dataclasses import dataclass, field

import pandas as pd
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from workbench.errors import InputError
from workbench.jobs.registry import failed_record
from workbench.results import StatusResult, TableStatus, summary_of
from workbench.store import Store, StoreError
from workbench.store.store import QUERY_COLUMNS

from .sweep import Sweep
from .tasks import WARM_KINDS, PointOutcome, run_point, warm_up

SCHEDULER_TIMEOUT = "5s"


@dataclass
class SweepReport(StatusResult):
    """What a sweep did: per point its run id and status; counts of computed and reused."""

    name: str
    status: TableStatus
    message: str
    run_ids: dict[int, str] = field(default_factory=dict)
    statuses: dict[int, str] = field(default_factory=dict)
    computed: int = 0
    reused: int = 0
    wall_seconds: float = 0.0
    compute_seconds: float = 0.0

    def summary(self) -> dict:
        names = ("computed", "reused", "wall_seconds", "compute_seconds")
        return {"name": self.name, **summary_of(self, *names)}

    def to_dataframe(self, sweep: Sweep | None = None, store: Store | None = None) -> pd.DataFrame:
        """One row per point: (given the sweep) its values, status, run id and (given the store)
        the run's metrics."""
        points = sweep.points if sweep is not None else []
        values = {p.index: p.values for p in points}
        indices = [p.index for p in points] if sweep is not None else sorted(self.statuses)
        rows = [
            {"point": index, **values.get(index, {}), "status": self.statuses.get(index),
             "run_id": self.run_ids.get(index)}
            for index in indices
        ]  # fmt: skip
        frame = pd.DataFrame(rows)
        if store is None or not self.run_ids:
            return frame
        runs = store.query(run_ids=list(self.run_ids.values()))
        metrics = runs.drop(columns=[c for c in runs.columns if c in QUERY_COLUMNS[1:]])
        return frame.merge(metrics, on="run_id", how="left")


def _first_line(error: BaseException) -> str:
    return (str(error).strip().splitlines() or [type(error).__name__])[0]


@contextmanager
def dask_client(scheduler: str | None, workers: int | None):
    """A client on ``scheduler``, or on a fresh LocalCluster of ``workers`` processes."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as error:
            raise InputError(
                f"--scheduler {scheduler}",
                f"cannot reach the scheduler ({_first_line(error)})",
                "start `dask scheduler` and workers there, or leave --scheduler out",
            ) from None
        with client:
            yield client
        return
    count = workers or os.cpu_count() or 1
    if count < 1:
        raise InputError("--workers", f"{count} workers", "give at least 1")
    cluster = LocalCluster(
        n_workers=count,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.CRITICAL,
    )
    with cluster, Client(cluster) as client:
        yield client


def run_sweep(
    sweep: Sweep,
    store: Store,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    force: bool = False,
    show_progress: bool = True,
    client=None,
) -> SweepReport:
    """Run every point of ``sweep`` not finished in ``store`` (all of them with ``force``)."""
    start = time.perf_counter()
    report = SweepReport(sweep.name, "ok", "")
    pending = []
    for point in sweep.points:
        found = None if force else store.find_key(point.key)
        if found is None:
            pending.append(point)
        else:
            report.run_ids[point.index] = found
            report.statuses[point.index] = "stored"
            report.reused += 1
    if pending:
        if client is not None:
            _run_points(sweep, pending, store, client, report, show_progress)
        else:
            with dask_client(scheduler, workers) as fresh:
                _run_points(sweep, pending, store, fresh, report, show_progress)
    counts = Counter(report.statuses.values())
    report.message = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
    unfinished = counts.get("error", 0) + counts.get("timeout", 0) + counts.get("invalid", 0)
    report.status = "ok" if not unfinished else "incomplete"
    report.wall_seconds = time.perf_counter() - start
    return report


def _outcome(sweep: Sweep, point, future) -> PointOutcome:
    """The point's outcome with its record ready to store (key, sweep place)."""
    try:
        outcome: PointOutcome = future.result()
    except Exception as error:  # the task was lost more often than `retries`
        record = failed_record(
            sweep.command, point.case, sweep.options, "error", f"lost: {_first_line(error)}"
        )
        outcome = PointOutcome(record)
    record = outcome.record
    record.key = point.key
    record.payload = {
        **record.payload,
        "sweep": {"name": sweep.name, "point": point.index, "values": point.values},
    }
    return outcome


def _run_points(sweep, pending, store, client, report, show_progress) -> None:
    from distributed import as_completed

    client.run(warm_up)
    warm = sweep.warm_start and sweep.command in WARM_KINDS
    futures, by_key = {}, {}
    for point in pending:
        neighbour = futures.get(point.neighbour) if warm else None
        future = client.submit(
            run_point,
            sweep.command,
            point.case,
            sweep.source,
            sweep.options,
            sweep.time_limit,
            neighbour,
            key=f"{sweep.name}-{point.index}-{point.key[:16]}",
            retries=sweep.retries,
            pure=False,
        )
        futures[point.index] = future
        by_key[future.key] = point
    console = Console(stderr=True, quiet=not show_progress)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("{task.fields[counts]}"))  # fmt: skip
    counts: Counter = Counter()
    started = time.perf_counter()
    unsaved: list[tuple] = []

    def flush() -> None:  # one transaction for the results that arrived together
        try:
            run_ids = store.save_many(
                [outcome.record for _, outcome in unsaved],
                [outcome.encoded for _, outcome in unsaved],
            )
        except StoreError:
            for other in futures.values():
                other.cancel()
            raise
        for (point, outcome), run_id in zip(unsaved, run_ids, strict=True):
            report.run_ids[point.index] = run_id
            report.statuses[point.index] = outcome.record.status
        unsaved.clear()

    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(sweep.name, total=len(pending), counts="")
        arrivals = as_completed(list(futures.values())).batches()
        for batch in arrivals:
            for future in sorted(batch, key=lambda f: by_key[f.key].index):
                point = by_key[future.key]
                outcome = _outcome(sweep, point, future)
                if outcome.warm_started:
                    if any(p.index == point.neighbour for p, _ in unsaved):
                        flush()
                    outcome.record.parent = report.run_ids.get(point.neighbour)
                unsaved.append((point, outcome))
                counts[outcome.record.status] += 1
                futures.pop(point.index, None)  # its dependents are submitted already
                future.release()
            flush()
            report.computed = sum(counts.values())
            progress.update(
                task,
                completed=report.computed,
                counts=", ".join(f"{n} {s}" for s, n in sorted(counts.items())),
            )
    report.compute_seconds = time.perf_counter() - started


def sweep_runs(sweep: Sweep, store: Store) -> pd.DataFrame:
    """The stored run of each point of ``sweep`` (by run key): point, values, run_id or None."""
    rows = [{"point": p.index, **p.values, "run_id": store.find_key(p.key)} for p in sweep.points]
    return pd.DataFrame(rows)
