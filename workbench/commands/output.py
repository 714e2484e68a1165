"""The tail the job commands share: print the summary (and the law's parameters), the run line,
and exit."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import typer

from workbench.commands.exits import exit_with
from workbench.jobs.launch import Launched
from workbench.store.keys import json_safe


def print_parameters(summary: dict[str, Any]) -> None:
    """The law's free parameters with their units, then its fixed ones."""
    typer.echo("parameters:")
    for name, value in summary["parameters"].items():
        typer.echo(f"  {name} = {value:.8g} {summary['units'][name]}")
    for name, value in summary["fixed"].items():
        typer.echo(f"  {name} = {value:.8g} (fixed)")


def print_and_exit(
    launched: Launched, summary: dict[str, Any], as_json: bool, show: Callable[[dict], None]
) -> None:
    """Print ``summary`` as one JSON object (``--json``) or as ``show`` writes it, then the run
    line (:meth:`Launched.finish`), and exit with the run's status (:func:`exit_with`)."""
    if as_json:
        typer.echo(json.dumps(json_safe(summary)))
    else:
        show(summary)
    launched.finish()
    exit_with(launched.record.success)
