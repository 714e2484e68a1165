"""The one place where a command's error or result becomes its exit status (:class:`ExitStatus`)."""

from __future__ import annotations

import errno
import functools
import os
from collections.abc import Callable
from typing import Any

import typer

from workbench.errors import ExitStatus, InputError, JobCrashed, SystemFailure, crash_line

#: The exit statuses, for the ``workbench --help`` text.
EXIT_STATUS_HELP = (
    "Exit status: 0 success; 1 a result that failed (infeasible, not converged, diverged); "
    "2 bad input; 3 the store or the system failed."
)


def exit_status(success: bool) -> ExitStatus:
    """OK for a result that succeeded (its ``success``), FAILED otherwise."""
    return ExitStatus.OK if success else ExitStatus.FAILED


def exit_with(success: bool) -> None:
    """End the command with the exit status of its result (:func:`exit_status`)."""
    raise typer.Exit(exit_status(success))


#: Errors of the system underneath, not of the path the user gave.
SYSTEM_ERRNOS = {errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.ENOMEM}
#: Set to 1 to see the traceback of an unexpected error instead of its one line.
TRACEBACK_VARIABLE = "WORKBENCH_TRACEBACK"


def exits_on_error(command: Callable[..., Any]) -> Callable[..., Any]:
    """``command`` printing every error as one ``error:`` line on stderr, never a traceback:
    InputError exits 2, SystemFailure 3, a crashed job (JobCrashed) 1; an OSError on a path the
    user gave (an output file in a missing folder, a directory) 2, one of the system (disk
    full) 3; any other exception 1, with its type and where it happened (set
    ``WORKBENCH_TRACEBACK=1`` for the traceback).  Typer reads the wrapped signature."""

    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except InputError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(ExitStatus.BAD_INPUT) from None
        except SystemFailure as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(ExitStatus.SYSTEM_FAILURE) from None
        except JobCrashed as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(ExitStatus.FAILED) from None
        except typer.Exit:
            raise
        except OSError as error:
            if error.errno in SYSTEM_ERRNOS or not error.filename:
                typer.echo(f"error: {error.strerror or error}", err=True)
                raise typer.Exit(ExitStatus.SYSTEM_FAILURE) from None
            typer.echo(f"error: {error.filename}: {error.strerror}; check the path", err=True)
            raise typer.Exit(ExitStatus.BAD_INPUT) from None
        except Exception as error:
            if os.environ.get(TRACEBACK_VARIABLE) == "1":
                raise
            typer.echo(f"error: {crash_line(error)}", err=True)
            raise typer.Exit(ExitStatus.FAILED) from None

    return run
