"""The unit of storage: one run of a workbench command, as plain data.

Every command (solve, simulate, fit, robust, fe, shells) turns its typed result into a
:class:`RunRecord` (:func:`to_record`, with a per-result-type :func:`record_builder`); the store
persists it, the batch runner ships it from workers to the client,
the dashboard and the exports read it back. Everything in it is JSON-able except the
trajectories, which are pandas DataFrames (one per name, e.g. "coil-off", "simulation").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any, TypeVar

import pandas as pd

from workbench.results import Result

#: The kinds of run the store knows.
RUN_KINDS = ("solve", "simulate", "fit", "design", "robust", "fe", "shells")
#: Per kind, the record statuses that count as success: the ``success`` rule of the kind's
#: result type (workbench/results.py). Any other status ("invalid", "error", "timeout") fails.
SUCCESS_STATUSES = {
    "solve": ("optimal",),
    "simulate": ("ok", "recoiled", "hub_reversed"),
    "fit": ("pass",),
    "design": ("pass",),
    "robust": ("pass",),
    "fe": ("pass",),
    "shells": ("ok",),
}


@dataclass
class RunRecord:
    """One run: what was asked (case, options), what came out (status, metrics, trajectories).

    ``metrics`` holds the scalar figures (objective, omega_min, torque_peak, ...); ``payload``
    holds structured JSON results (fitted parameters, convergence table, margin curves, ...).
    ``run_id``, ``key`` and ``created`` are filled in by the store.
    """

    kind: str
    case_name: str
    case: dict[str, Any]
    options: dict[str, Any]
    status: str
    message: str
    metrics: dict[str, float] = field(default_factory=dict)
    payload: dict[str, Any] = field(default_factory=dict)
    trajectories: dict[str, pd.DataFrame] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    parent: str | None = None
    run_id: str | None = None
    key: str | None = None
    created: datetime | None = None
    software_version: str = ""

    @property
    def success(self) -> bool:
        """The run succeeded by its kind's rule (:data:`SUCCESS_STATUSES`)."""
        return self.status in SUCCESS_STATUSES.get(self.kind, ())


#: Builds the kind-specific fields of a record (metrics, payload, trajectories, timings).
RecordBuilder = Callable[[Any], dict[str, Any]]
_BUILDERS: dict[type, RecordBuilder] = {}
Builder = TypeVar("Builder", bound=RecordBuilder)


def record_builder(result_type: type) -> Callable[[Builder], Builder]:
    """Register the decorated function as the record builder of ``result_type`` (and of its
    subclasses) for :func:`to_record`."""

    def register(builder: Builder) -> Builder:
        _BUILDERS[result_type] = builder
        return builder

    return register


def to_record(
    result: Result,
    kind: str,
    case_name: str,
    case: dict[str, Any],
    options: dict[str, Any],
    **fields: Any,
) -> RunRecord:
    """``result`` as a stored record: its status and message, the fields its type's
    :func:`record_builder` makes, then ``fields`` (which override both, e.g. a verdict's
    status or the job's own timings)."""
    built: dict[str, Any] = {"status": result.status, "message": result.message}
    builder = next((_BUILDERS[t] for t in type(result).__mro__ if t in _BUILDERS), None)
    if builder is not None:
        built.update(builder(result))
    built.update(fields)
    return RunRecord(kind=kind, case_name=case_name, case=case, options=options, **built)
