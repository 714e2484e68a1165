"""The error types of the workbench and the exit statuses of its command line.

Bad user input (case file, expression, parameter, option) raises :class:`InputError`; a store or
system that fails underneath a valid request (disk full, database lost) raises
:class:`SystemFailure` (:class:`StoreError` for the results store); a job that crashes on valid
input raises :class:`JobCrashed`.  Each carries a single line that names where the problem is,
what is wrong and how to fix it; the CLI prints that line and exits with
:attr:`ExitStatus.BAD_INPUT`, :attr:`ExitStatus.SYSTEM_FAILURE` or :attr:`ExitStatus.FAILED`.
"""

from __future__ import annotations

import traceback
from collections.abc import Iterable
from enum import IntEnum
from pathlib import Path
from typing import Any


class ExitStatus(IntEnum):
    """Exit statuses of every ``workbench`` command."""

    OK = 0
    FAILED = 1  # a result that failed: infeasible, not converged, diverged, ...
    BAD_INPUT = 2
    SYSTEM_FAILURE = 3  # the store or the system failed; nothing stored before was changed


class OneLineError(Exception):
    """An error explained in one line: ``"<where>: <what is wrong>; <fix>"``."""

    def __init__(self, where: str, problem: str, fix: str | None = None):
        self.where = where
        self.problem = problem
        self.fix = fix
        text = f"{where}: {problem}" if where else problem
        super().__init__(f"{text}; {fix}" if fix else text)


class InputError(OneLineError, ValueError):
    """Bad user input: the line names the file or option, the field and the fix."""


class SystemFailure(OneLineError, RuntimeError):
    """A valid request that the system underneath (store, disk, network) could not carry out."""


class StoreError(SystemFailure):
    """The results store could not be written or read; nothing stored before was changed."""


class JobCrashed(OneLineError, RuntimeError):
    """A job that crashed on valid input: its own message and where it happened (the run is
    stored with status "error"); the CLI exits with :attr:`ExitStatus.FAILED`."""


def crash_line(error: BaseException) -> str:
    """``"Type: message (at file.py:line)"`` of an unexpected exception, on one line."""
    frames = traceback.extract_tb(error.__traceback__)
    where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    text = (str(error).strip().splitlines() or [""])[0]
    return f"{type(error).__name__}: {text}{where}"


UNKNOWN_KEY_FIX = "remove it or check its spelling (extra keys are errors)"
#: Location parts pydantic adds for union members and validators (not keys of the input).
_TYPE_TAGS = frozenset({"bool", "int", "float", "str", "none"})


def input_error_from(
    error: Any,
    where: str,
    fix: str | None = None,
    known: Iterable[str] = (),
    separator: str = ".",
) -> InputError:
    """The one-line :class:`InputError` for the first problem of a pydantic ``ValidationError``.

    The line names ``where`` and the field (``where.field``, or ``where: field`` with
    ``separator=": "``; list items as ``[i]``) and the value given.  A model validator names its
    field by starting its message with ``"field: "``; an unknown key gets ``known`` as its fix.
    Of the errors of a union (a number or a table), a type mismatch of one member is passed
    over for the problem inside another (``final_time.upper: is NaN``, not "should be a valid
    number"); a NaN or an infinity where a finite number is needed says so."""
    errors = error.errors()
    first = next((item for item in errors if not item["type"].endswith("_type")), errors[0])
    field = field_path(first["loc"])
    message = first["msg"].removeprefix("Value error, ")
    if first["type"] == "finite_number":
        value = first.get("input")
        nan = isinstance(value, float) and value != value or str(value).lower() == "nan"
        message = "is NaN" if nan else f"must be finite (got {value!r})"
        fix = fix or ("give a number" if nan else "give a finite number")
    elif first["type"] == "extra_forbidden":
        names = ", ".join(known)
        message, fix = "unknown key", f"use one of {names}" if names else UNKNOWN_KEY_FIX
    elif not field:
        head, sep, rest = message.partition(": ")
        if sep and head.replace(".", "_").isidentifier():
            field, message = head, rest
    elif first["type"] != "missing":
        message = f"{message} (got {first.get('input')!r})"
    return InputError(f"{where}{separator}{field}" if field else where, message, fix)


def field_path(location: Iterable) -> str:
    """``("phase", 0, "states")`` as ``"phase[0].states"``, without pydantic's union and
    validator tags (``float``, ``IntervalSpec``, ``function-after[...]``, ``tuple[...]``)."""
    text = ""
    for part in location:
        if isinstance(part, int):
            text += f"[{part}]"
        elif not _is_tag(str(part)):
            text += f".{part}" if text else str(part)
    return text


def _is_tag(part: str) -> bool:
    camel_case = part[:1].isupper() and "_" not in part and not part.isupper()
    return part in _TYPE_TAGS or "[" in part or part.startswith("function") or camel_case
