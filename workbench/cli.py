"""The ``workbench`` command line (typer).

Each sub-command lives in its own module under :mod:`workbench.commands` and exposes
``register(app)``; add the module name to :data:`COMMAND_MODULES` to publish it.
"""

from __future__ import annotations

import importlib

import typer

from workbench.commands.exits import EXIT_STATUS_HELP

app = typer.Typer(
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
