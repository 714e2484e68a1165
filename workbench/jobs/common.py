"""Pieces the job modules share: where a case's files live, scalar metrics, options checks."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from workbench.errors import InputError


def case_folder(source: str) -> Path:
    """The folder relative paths in a case resolve against: the case file's, else the cwd."""
    path = Path(source)
    return path.parent if path.is_file() else Path.cwd()


def scalar_metrics(summary: Mapping[str, Any], skip: Iterable[str] = ()) -> dict[str, float]:
    """The finite-or-not real numbers of a summary (bools and None left out) as metrics."""
    skip = set(skip)
    return {
        name: float(value)
        for name, value in summary.items()
        if name not in skip and isinstance(value, int | float) and not isinstance(value, bool)
    }


def checked_options(options: Mapping[str, Any], defaults: Mapping[str, Any], kind: str) -> dict:
    """``defaults`` updated by ``options``; InputError on a key the job does not know."""
    unknown = sorted(set(options) - set(defaults))
    if unknown:
        known = ", ".join(defaults) or "none"
        raise InputError(f"{kind} options.{unknown[0]}", "unknown option", f"known: {known}")
    return {**defaults, **options}
