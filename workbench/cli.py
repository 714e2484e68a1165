"""The ``workbench`` command line (typer).

Each sub-command lives in its own module under :mod:`workbench.commands` and exposes
``register(app)``; add the module name to :data:`COMMAND_MODULES` to publish it.  A usage error
(unknown option, a value of the wrong type, a missing argument) is one ``error:`` line on stderr
with exit status 2, like every other bad input.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any

import typer
from typer.core import TyperGroup

try:  # typer 0.2x carries its own copy of click
    from typer._click import exceptions as click_errors
except ImportError:  # pragma: no cover - an older typer on plain click
    from click import exceptions as click_errors

from workbench.commands.exits import EXIT_STATUS_HELP
from workbench.errors import ExitStatus


class OneLineUsageErrors(TyperGroup):
    """The ``workbench`` group, printing a usage error as one line instead of a usage box."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        try:
            code: Any = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click_errors.NoArgsIsHelpError as error:
            error.show()
            code = 0
        except click_errors.UsageError as error:
            path = error.ctx.command_path if error.ctx is not None else "workbench"
            message = error.format_message().rstrip(".")
            typer.echo(f"error: {message}; see '{path} --help'", err=True)
            code = ExitStatus.BAD_INPUT
        except click_errors.ClickException as error:
            typer.echo(f"error: {error.format_message()}", err=True)
            code = error.exit_code
        except click_errors.Abort:
            typer.echo("error: aborted", err=True)
            code = ExitStatus.FAILED
        code = int(code) if isinstance(code, int) else 0
        if standalone_mode:
            sys.exit(code)
        return code


app = typer.Typer(
    cls=OneLineUsageErrors,
    name="workbench",
    help="Design deployment control of spinning space webs and membranes.",
    epilog=EXIT_STATUS_HELP,
    no_args_is_help=True,
    add_completion=False,
)


@app.callback()
def _root() -> None:
    """Design deployment control of spinning space webs and membranes."""


#: Sub-command modules in ``workbench.commands``, each with a ``register(app)`` function.
COMMAND_MODULES: tuple[str, ...] = (
    "simulate",
    "solve",
    "fe",
    "shells",
    "benchmarks",
    "demo",
    "serve",
    "runs",
    "show",
    "batch",
    "fit",
    "design",
    "robust",
    "export",
)

for _name in COMMAND_MODULES:
    importlib.import_module(f"workbench.commands.{_name}").register(app)


def main() -> None:
    """Console-script entry point."""
    app()
