"""The one place where a command's error or result becomes its exit status (:class:`ExitStatus`)."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import typer

from workbench.errors import ExitStatus, InputError, SystemFailure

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


def exits_on_error(command: Callable[..., Any]) -> Callable[..., Any]:
    """``command`` printing an InputError or SystemFailure as one ``error:`` line on stderr and
    exiting with status 2 or 3 (typer reads the wrapped signature)."""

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

    return run
