"""Case validation off the request thread, within a time and a memory budget.

The dashboard validates every edit with the CLI's front door
(:func:`workbench.spinweb.case.load_case`, which may build the problem and simulate its first
guess).  That runs in a child process: helper processes (``python -m app.validation``, at most
:data:`CONCURRENT`, started on first use with the workbench imported) fork one child per case.
The child caps its address space at :data:`MEMORY_BYTES` above what the imports take, only then
reads the case, and is killed after :data:`SECONDS`.  Whatever the input, the server process
only waits, bounded, for a one-line answer; a case that blows a budget is an InputError naming
the budget.  The page shows "validating…" meanwhile (``running`` of the Cases callbacks).
"""

from __future__ import annotations

import os
import pickle
import queue
import resource
import select
import signal
import struct
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

from workbench.errors import InputError, crash_line

#: Wall-clock budget of one validation [s] (building a web OCP and simulating its guess takes
#: about a second on the shipped cases).
SECONDS = 30.0
#: Memory a validation may take beyond the imported workbench [bytes].
MEMORY_BYTES = 2 * 2**30
#: Validations running at once (helper processes); more wait within the same time budget.
CONCURRENT = 2
#: Seconds a helper may take to start (import the workbench) on top of the budget.
START_SECONDS = 120.0
SMALLER = "make the case smaller (fewer mesh nodes, a shorter simulation)"

_IDLE: queue.Queue = queue.Queue()
_COUNT = {"helpers": 0}
_LOCK = threading.Lock()


# --- the helper and its children (another process) ------------------------------------------


def _address_space() -> int:
    """This process's virtual memory size [bytes]."""
    with open("/proc/self/statm") as handle:
        return int(handle.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")


def _answer(blob: bytes, source: str, base: str | None, memory: int) -> Any:
    """In the child: cap the memory, then unpickle and load the case (so both count)."""
    limit = _address_space() + memory
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        from workbench.spinweb.case import load_case

        load_case(pickle.loads(blob), source, Path(base) if base else None, files=False)
        return None
    except InputError as error:
        return (error.where, error.problem, error.fix)
    except MemoryError:
        return (source, f"validating it needs more than {memory / 2**20:.0f} MiB", SMALLER)
    except Exception as error:  # noqa: BLE001 - a crash is an answer, not a dead server
        return (source, f"cannot be validated ({crash_line(error)})", None)


def _read_all(fd: int) -> bytes:
    chunks = []
    while chunk := os.read(fd, 65536):
        chunks.append(chunk)
    return b"".join(chunks)


def _validate_in_child(blob: bytes, source: str, base: str | None, seconds, memory) -> Any:
    """In the helper: fork a child for one case, wait at most ``seconds`` for its answer."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(read)
        try:
            os.write(write, pickle.dumps(_answer(blob, source, base, memory)))
        finally:
            os._exit(0)
    os.close(write)
    ready, _, _ = select.select([read], [], [], seconds)
    if ready:
        reply = _read_all(read)
        answer = pickle.loads(reply) if reply else (source, "validating it failed", SMALLER)
    else:
        os.kill(pid, signal.SIGKILL)
        answer = (source, f"validating it takes longer than {seconds:g} s", SMALLER)
    os.close(read)
    os.waitpid(pid, 0)
    return answer


def _message(stream) -> bytes | None:
    header = stream.read(4)
    if len(header) < 4:
        return None
    return stream.read(struct.unpack("!I", header)[0])


def _send(stream, payload: bytes) -> None:
    stream.write(struct.pack("!I", len(payload)) + payload)
    stream.flush()


def serve() -> None:
    """The helper's loop: requests on stdin, answers on stdout (length-prefixed pickles)."""
    import workbench.spinweb.case  # noqa: F401 - imported once, shared by every child

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while (request := _message(sys.stdin.buffer)) is not None:
        blob, source, base, seconds, memory = pickle.loads(request)
        _send(
            sys.stdout.buffer, pickle.dumps(_validate_in_child(blob, source, base, seconds, memory))
        )


# --- the server's side ------------------------------------------------------------------------


def _helper(wait: float) -> subprocess.Popen | None:
    """An idle helper, a new one while fewer than CONCURRENT exist, else one that frees up
    within ``wait`` seconds (None: all stayed busy)."""
    try:
        return _IDLE.get_nowait()
    except queue.Empty:
        pass
    with _LOCK:
        if _COUNT["helpers"] < CONCURRENT:
            _COUNT["helpers"] += 1
            command = [sys.executable, "-m", "app.validation"]
            root = str(Path(__file__).resolve().parent.parent)
            env = {**os.environ, "PYTHONPATH": os.pathsep.join([root, *sys.path])}
            return subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
    try:
        return _IDLE.get(timeout=wait)
    except queue.Empty:
        return None


def _retire(helper: subprocess.Popen) -> None:
    helper.kill()
    helper.wait()
    with _LOCK:
        _COUNT["helpers"] -= 1


def validate_bounded(
    data: dict,
    source: str = "case",
    base: Path | None = None,
    seconds: float = SECONDS,
    memory: int = MEMORY_BYTES,
) -> InputError | None:
    """The front door's InputError for ``data`` (None: valid), found in a child process within
    ``seconds`` and ``memory``; a case over either budget gets an InputError naming it."""
    helper = _helper(seconds)
    if helper is None:
        return InputError(source, "the server is busy validating other cases", "try again")
    request = (pickle.dumps(data), source, str(base) if base else None, seconds, memory)
    try:
        _send(helper.stdin, pickle.dumps(request))
        ready, _, _ = select.select([helper.stdout], [], [], seconds + START_SECONDS)
        reply = _message(helper.stdout) if ready else None
        answer = pickle.loads(reply) if reply else None
    except (OSError, EOFError, pickle.UnpicklingError):
        reply = None
    if reply is None:
        _retire(helper)
        return InputError(source, "validating it ended the checking process", SMALLER)
    _IDLE.put(helper)
    return None if answer is None else InputError(*answer)


if __name__ == "__main__":
    serve()
