"""The error types of the workbench and the exit statuses of its command line.

Bad user input (case file, expression, parameter, option) raises :class:`InputError`; a store or
system that fails underneath a valid request (disk full, database lost) raises
:class:`SystemFailure` (:class:`StoreError` for the results store).  Both carry a single line
that names where the problem is, what is wrong and how to fix it; the CLI prints that line and
exits with :attr:`ExitStatus.BAD_INPUT` or :attr:`ExitStatus.SYSTEM_FAILURE`.
"""

from __future__ import annotations

from enum import IntEnum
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


def input_error_from(
    error: Any, where: str, fix: str | None = None, known: tuple[str, ...] = ()
) -> InputError:
    """The one-line :class:`InputError` for the first problem of a pydantic ``ValidationError``.

    The field path is appended to ``where`` (``where.field``, list items as ``[i]``); a message
    from a model validator may start with ``"field: "`` to name its field; an unknown field names
    ``known`` as the fix."""
    first = error.errors()[0]
    field = field_path(first["loc"])
    message = first["msg"].removeprefix("Value error, ")
    if not field:
        head, sep, rest = message.partition(": ")
        field, message = (head, rest) if sep and head.isidentifier() else ("", message)
    elif first["type"] == "extra_forbidden":
        message, fix = "unknown field", (f"use one of {', '.join(known)}" if known else fix)
    elif first["type"] != "missing":
        message = f"{message} (got {first.get('input')!r})"
    return InputError(f"{where}.{field}" if field else where, message, fix)


def field_path(location: tuple) -> str:
    """``("phase", 0, "states")`` as ``"phase[0].states"`` (validator-function parts dropped)."""
    text = ""
    for part in location:
        if isinstance(part, int):
            text += f"[{part}]"
        elif not str(part).startswith("function"):
            text += f".{part}" if text else str(part)
    return text
