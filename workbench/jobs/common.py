"""Pieces the job modules share: where a case's files live, scalar metrics, options checks,
nested progress."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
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


#: The type an option must have, by the type of its default (None: the job checks it).
_OPTION_TYPES = {bool: "true or false", int: "a whole number", float: "a number", str: "text"}


def checked_options(options: Mapping[str, Any], defaults: Mapping[str, Any], kind: str) -> dict:
    """``defaults`` updated by ``options``; InputError on a key the job does not know (``db``:
    the store is never an option) or a value not of its default's type (bool, int, float, str,
    dict); a default of None leaves the check to the job."""
    if "db" in options:
        raise InputError(
            f"{kind} options.db",
            "the store is not a job option",
            "the command's --db chooses it (the dashboard runs jobs on its own store)",
        )
    unknown = sorted(set(options) - set(defaults))
    if unknown:
        known = ", ".join(defaults) or "none"
        raise InputError(f"{kind} options.{unknown[0]}", "unknown option", f"known: {known}")
    for name, value in options.items():
        default = defaults[name]
        if default is None:
            continue
        if not _of_type(value, type(default)):
            wanted = _OPTION_TYPES.get(type(default), type(default).__name__)
            raise InputError(
                f"{kind} options.{name}", f"must be {wanted} (got {value!r})", f"e.g. {default!r}"
            )
    return {**defaults, **options}


def _of_type(value: Any, wanted: type) -> bool:
    if wanted is bool or isinstance(value, bool):
        return isinstance(value, bool) and wanted is bool
    if wanted is int:
        return isinstance(value, int) or isinstance(value, float) and value.is_integer()
    if wanted is float:
        return isinstance(value, int | float)
    return isinstance(value, wanted)


Progress = Callable[[float, str], None]


def nested(progress: Progress | None, start: float, end: float, step: str) -> Progress | None:
    """``progress`` as a step of a job sees it: the step's fractions scaled into [start, end] of
    the job's, its text prefixed with ``step`` (e.g. "design: solve · "); None stays None."""
    if progress is None:
        return None

    def tell(fraction: float, text: str) -> None:
        share = min(max(float(fraction), 0.0), 1.0)
        progress(start + (end - start) * share, f"{step}{text}")

    return tell


def stages(progress: Progress | None, prefixes: Sequence[str]) -> list[Progress | None]:
    """``progress`` split evenly over a job's steps, in order (:func:`nested`): step i's
    fractions fill the i-th share, its text prefixed with ``prefixes[i]``."""
    count = len(prefixes)
    return [
        nested(progress, index / count, (index + 1) / count, prefix)
        for index, prefix in enumerate(prefixes)
    ]
