"""What a Dask worker runs for one sweep point: the job in the worker's job process."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Any

from workbench.jobs.registry import failed_record
from workbench.store import RunRecord

from .child import JobProcess, JobProcessDied, TimeLimitExceeded

#: Kinds whose job accepts ``previous=`` (a neighbouring result to start from).
WARM_KINDS = ("solve",)

_local = threading.local()


@dataclass
class PointOutcome:
    """A point's record and, for warm-startable kinds, the in-memory state its neighbour uses."""

    record: RunRecord
    warm_state: Any = None
    warm_started: bool = False
    #: The record's trajectories, Parquet-encoded on the worker (name -> (rows, bytes)).
    encoded: dict = field(default_factory=dict)


def job_process() -> JobProcess:
    """This worker thread's job process (kept between tasks)."""
    if getattr(_local, "process", None) is None:
        _local.process = JobProcess()
    return _local.process


def warm_up() -> bool:
    """Start this worker's job process now (so the first point does not pay for it)."""
    process = job_process()
    if process.process is None:
        process._start()
    return True


def run_point(
    kind: str,
    case: dict,
    source: str,
    options: dict,
    time_limit: float,
    neighbour: PointOutcome | None = None,
) -> PointOutcome:
    """Run one point; a time limit or a crashed job process gives a record, not an exception."""
    start = time.perf_counter()
    previous = neighbour.warm_state if neighbour is not None else None
    extra = {"previous": previous} if previous is not None and kind in WARM_KINDS else {}
    request = (kind, case, source, options, extra)
    encoded: dict = {}
    try:
        record, encoded, warm_state = job_process().run(request, time_limit)
    except TimeLimitExceeded as error:
        record, warm_state = failed_record(kind, case, options, "timeout", str(error)), None
    except JobProcessDied as error:
        record, warm_state = failed_record(kind, case, options, "error", str(error)), None
    record.timings["worker"] = time.perf_counter() - start
    if kind not in WARM_KINDS:
        warm_state = None
    return PointOutcome(record, warm_state, warm_started=bool(extra), encoded=encoded)
