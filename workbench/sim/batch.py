"""Many closed-loop runs of one hybrid model at once under a memoryless feedback law.

The lanes of :func:`~workbench.sim.lanes.run_lanes` with continuous feedback and the adaptive
Dormand–Prince 5(4) stepper; the summary is a table with one row per run.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from workbench.laws import FeedbackLaw
from workbench.results import SimulationStatus, summary_of

from .hybrid import HybridModel
from .lane_torque import Feedback
from .lanes import run_lanes
from .steppers import DormandPrince5


@dataclass
class BatchResult:
    """Per-lane summary of a batch: ``.table`` (one row per run), ``.status``, ``.message``."""

    status: SimulationStatus  # "diverged" when some lane hit a cap, else "ok"
    message: str
    table: pd.DataFrame
    steps: int

    @property
    def success(self) -> bool:
        return self.status != "diverged"

    def to_dataframe(self) -> pd.DataFrame:
        return self.table

    def summary(self) -> dict[str, Any]:
        counts = self.table["status"].value_counts().to_dict()
        return {
            **summary_of(self),
            "runs": len(self.table),
            "steps": self.steps,
            "statuses": {str(name): int(count) for name, count in counts.items()},
        }


def run_batch(
    model: HybridModel,
    p: Any,
    law: FeedbackLaw,
    x0: np.ndarray,
    regimes: list[str],
    t_end: float,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    stop_on_hub_reversal: bool = False,
    guard_tolerance: float = 1e-10,
    max_iterations: int = 200_000,
    progress: bool = False,
) -> BatchResult:
    """Integrate ``len(x0)`` lanes from ``x0`` (lanes × states) in ``regimes`` to ``t_end``.

    Columns of the table: status, t_reached, omega_final, omega_min, straight_time,
    first_reversal, torque_peak, power_peak, switches.  ``progress`` shows the time reached by
    the slowest lane on stderr.
    """
    lanes = run_lanes(
        model,
        p,
        Feedback(law),
        x0,
        regimes,
        t_end,
        DormandPrince5(rtol, atol),
        stop_on_hub_reversal=stop_on_hub_reversal,
        guard_tolerance=guard_tolerance,
        max_iterations=max_iterations,
        progress=progress,
    )
    table = pd.DataFrame(
        {
            "status": lanes.status,
            "t_reached": lanes.t_reached,
            "omega_final": lanes.final_state[:, 0],
            "omega_min": lanes.omega_min,
            "straight_time": lanes.straight_time,
            "first_reversal": lanes.first_reversal,
            "torque_peak": lanes.torque_peak,
            "power_peak": lanes.power_peak,
            "switches": lanes.switches,
        }
    )
    counts = table["status"].value_counts().to_dict()
    message = f"{len(table)} runs in {lanes.steps} steps: " + ", ".join(
        f"{count} {name}" for name, count in sorted(counts.items())
    )
    overall = "diverged" if np.any(lanes.capped) else "ok"
    return BatchResult(status=overall, message=message, table=table, steps=lanes.steps)


def stack_constants(records: list[Any]) -> Any:
    """One record whose numeric fields are arrays over ``records`` (same non-numeric fields)."""
    first = records[0]
    values = {}
    for field in dataclasses.fields(first):
        items = [getattr(r, field.name) for r in records]
        if isinstance(items[0], int | float):
            values[field.name] = np.array(items, dtype=float)
        else:
            values[field.name] = items[0]
    return dataclasses.replace(first, **values)
