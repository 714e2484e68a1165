"""The job process behind each batch worker, so a point over its time limit can be killed.

``python -m workbench.batch.child`` reads length-prefixed pickles ``(kind, case, source, options,
extra)`` from stdin and answers each with ``(record, encoded, warm_state)``: the record without its
trajectories, which come Parquet-encoded in ``encoded`` (so the client only writes); a request of
``None`` is a ping.  File descriptor 1 is moved to stderr first, so solver logs cannot corrupt
the answers.  :class:`JobProcess` is the worker side: it starts the child, sends requests and
kills the child when an answer does not come within the time limit.
"""

from __future__ import annotations

import os
import pickle
import select
import subprocess
import sys
import time
from typing import Any

HEADER = 8


def _read_exactly(fd: int, size: int) -> bytes:
    chunks, left = [], size
    while left:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            raise EOFError("the job process closed its pipe")
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _write(stream, value: Any) -> None:
    data = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(len(data).to_bytes(HEADER, "little") + data)
    stream.flush()


def serve() -> None:
    """The child's loop: run each request with :func:`workbench.jobs.registry.execute_job`."""
    answers = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    from workbench.jobs.registry import execute_job
    from workbench.store.store import encode_frames

    requests = sys.stdin.buffer.fileno()
    while True:
        try:
            size = int.from_bytes(_read_exactly(requests, HEADER), "little")
        except EOFError:
            return
        request = pickle.loads(_read_exactly(requests, size))
        if request is None:
            _write(answers, "ready")
            continue
        kind, case, source, options, extra = request
        record, objects = execute_job(kind, case, options, None, source, **extra)
        encoded = encode_frames(record)
        record.trajectories = {}
        _write(answers, (record, encoded, objects.get("solution")))


class TimeLimitExceeded(Exception):
    pass


class JobProcessDied(Exception):
    pass


class JobProcess:
    """One child process, started on first use and again after it was killed or died."""

    def __init__(self):
        self.process: subprocess.Popen | None = None

    def _start(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-m", "workbench.batch.child"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
        )
        self._exchange(None, 300.0)

    def _exchange(self, request: Any, seconds: float) -> Any:
        process = self.process
        try:
            _write(process.stdin, request)
            fd = process.stdout.fileno()
            deadline = time.monotonic() + seconds
            while not select.select([fd], [], [], max(deadline - time.monotonic(), 0.0))[0]:
                if time.monotonic() >= deadline:
                    self.stop()
                    raise TimeLimitExceeded(f"stopped at the {seconds:g} s time limit")
            size = int.from_bytes(_read_exactly(fd, HEADER), "little")
            return pickle.loads(_read_exactly(fd, size))
        except (EOFError, BrokenPipeError) as error:
            code = process.wait()
            self.process = None
            raise JobProcessDied(f"the job process died (exit code {code})") from error

    def run(self, request: tuple, seconds: float) -> Any:
        """The answer to ``request``; TimeLimitExceeded or JobProcessDied otherwise."""
        if self.process is None or self.process.poll() is not None:
            self._start()
        return self._exchange(request, seconds)

    def stop(self) -> None:
        if self.process is not None:
            self.process.kill()
            self.process.wait()
            self.process = None


if __name__ == "__main__":
    serve()
