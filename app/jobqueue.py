"""The dashboard's job queue: at most :func:`workers` jobs run at once (default: the number of
cores); a launch beyond that waits for a free worker and says so in its progress line.

Each background job runs in its own process (Dash's diskcache manager); a worker is an
exclusive ``flock`` on one of ``workers`` slot files in the private cache folder, so the count
holds across those processes and a slot frees itself when its process ends, cancelled or killed.
"""

from __future__ import annotations

import fcntl
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from .cache import cache_folder

_WORKERS = {"workers": os.cpu_count() or 1}
#: Seconds between two looks for a free worker.
POLL_SECONDS = 0.5


def configure(workers: int | None) -> None:
    """Run at most ``workers`` jobs at once (None: the number of cores)."""
    _WORKERS["workers"] = max(1, workers or os.cpu_count() or 1)


def workers() -> int:
    return _WORKERS["workers"]


@contextmanager
def worker_slot(tell: Callable[[str], None]) -> Iterator[int]:
    """Hold a free worker for the duration (its index); while none is free, ``tell`` once that
    the job is queued, and wait."""
    folder = cache_folder() / "workers"
    folder.mkdir(mode=0o700, exist_ok=True)
    queued = False
    while True:
        for index in range(workers()):
            handle = open(folder / f"slot-{index}", "a+")  # noqa: SIM115 - held while yielding
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.close()
                continue
            try:
                yield index
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
                handle.close()
            return
        if not queued:
            tell(f"queued: all {workers()} workers are busy; the job starts when one is free")
            queued = True
        time.sleep(POLL_SECONDS)
