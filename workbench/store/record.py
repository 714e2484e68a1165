"""The unit of storage: one run of a workbench command, as plain data.

Every command (solve, simulate, fit, robust, fe, shells) turns its typed result into a
:class:`RunRecord`; the store persists it, the batch runner ships it from workers to the client,
the dashboard and the exports read it back. Everything in it is JSON-able except the
trajectories, which are pandas DataFrames (one per name, e.g. "coil-off", "simulation").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

import pandas as pd

#: The kinds of run the store knows.
RUN_KINDS = ("solve", "simulate", "fit", "design", "robust", "fe", "shells")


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
