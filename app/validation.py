"""Case validation off the request thread, within a time and a memory budget.

The dashboard validates every edit with the CLI's front door
(:func:`workbench.spinweb.case.load_case`, which may build the problem and simulate its first
guess).  Here that runs in a child process forked from a forkserver that has the workbench
imported: its address space is capped at :data:`MEMORY_BYTES` above what the imports take, it is
killed after :data:`SECONDS`, and at most :data:`CONCURRENT` run at once.  Whatever the input,
the server process only waits, bounded, for a one-line answer; a case that blows a budget is an
InputError that names the budget.  The page shows "validating…" while it runs (``running`` of
the Cases callbacks).
"""

from __future__ import annotations

import multiprocessing
import os
import resource
import threading
from pathlib import Path
from typing import Any

from workbench.errors import InputError, crash_line

#: Wall-clock budget of one validation [s] (building a web OCP and simulating its guess takes
#: about a second on the shipped cases).
SECONDS = 30.0
#: Memory a validation may take beyond the imported workbench [bytes].
MEMORY_BYTES = 2 * 2**30
#: Validations running at once; more wait for a free one within the same time budget.
CONCURRENT = 2
_SLOTS = threading.BoundedSemaphore(CONCURRENT)
_CONTEXT: dict[str, Any] = {}


def _context():
    if "context" not in _CONTEXT:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["workbench.spinweb.case", "app.validation"])
        _CONTEXT["context"] = context
    return _CONTEXT["context"]


def _address_space() -> int:
    """This process's virtual memory size [bytes]."""
    with open("/proc/self/statm") as handle:
        return int(handle.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")


def _validate(connection, source: str, base: str | None, memory: int) -> None:
    """The child: cap its memory, then receive the case (so that it counts against the cap),
    load it and send None or (where, problem, fix)."""
    limit = _address_space() + memory
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        from workbench.spinweb.case import load_case

        data = connection.recv()
        load_case(data, source, Path(base) if base else None, files=False)
        answer = None
    except InputError as error:
        answer = (error.where, error.problem, error.fix)
    except MemoryError:
        answer = (source, f"validating it needs more than {memory / 2**20:.0f} MiB", SMALLER)
    except Exception as error:  # noqa: BLE001 - a crash is an answer, not a dead server
        answer = (source, f"cannot be validated ({crash_line(error)})", None)
    connection.send(answer)
    connection.close()


SMALLER = "make the case smaller (fewer mesh nodes, a shorter simulation)"


def validate_bounded(
    data: dict,
    source: str = "case",
    base: Path | None = None,
    seconds: float = SECONDS,
    memory: int = MEMORY_BYTES,
) -> InputError | None:
    """The front door's InputError for ``data`` (None: valid), found in a child process within
    ``seconds`` and ``memory``; a case over either budget gets an InputError naming it."""
    if not _SLOTS.acquire(timeout=seconds):
        return InputError(source, "the server is busy validating other cases", "try again")
    try:
        context = _context()
        ours, theirs = context.Pipe()
        arguments = (theirs, source, str(base) if base else None, memory)
        child = context.Process(target=_validate, args=arguments, daemon=True)
        child.start()
        theirs.close()
        try:
            ours.send(data)
            answer = ours.recv() if ours.poll(seconds) else "timeout"
        except (EOFError, BrokenPipeError):  # the child died without answering
            answer = (source, "validating it ended the checking process", SMALLER)
        if answer == "timeout":
            child.kill()
            answer = (source, f"validating it takes longer than {seconds:g} s", SMALLER)
        child.join(timeout=5)
        ours.close()
    finally:
        _SLOTS.release()
    return None if answer is None else InputError(*answer)
