"""The typed result of a law fit: parameters, units, costs, sensitivity (``.to_dataframe()``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from workbench.results import FitStatus, StatusResult, summary_of

from .sensitivity import cost_profile


@dataclass
class FitResult(StatusResult):
    """One fit of a law family to a reference trajectory.

    ``cost`` is the mode's own cost at the returned parameters, ``start_cost`` at the start;
    ``fit_error`` is √cost (a relative RMS error: torque for mode "curve", hub rate and
    terminal state for mode "closed-loop").  ``sensitivity`` maps each parameter to its cost
    profile at ±1 % (see :mod:`workbench.spinweb.design.sensitivity`).
    """

    status: FitStatus
    message: str
    law: str
    mode: str
    parameters: dict[str, float]
    units: dict[str, str]
    fixed: dict[str, float]
    cost: float
    start_cost: float
    start: dict[str, float]
    evaluations: int
    sensitivity: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def fit_error(self) -> float:
        return self.cost**0.5

    def summary(self) -> dict:
        names = ("law", "mode", "parameters", "fixed", "units", "cost", "start_cost", "fit_error")
        return summary_of(self, *names, "evaluations", "sensitivity")

    def to_dataframe(self) -> pd.DataFrame:
        """One row per free parameter: value, unit, start value and its cost profile."""
        rows = []
        for name, value in self.parameters.items():
            row = {"parameter": name, "value": value, "unit": self.units[name]}
            row["start"] = self.start[name]
            row.update(self.sensitivity.get(name, {}))
            rows.append(row)
        return pd.DataFrame(rows)


def fit_result(family, reference, mode, start, found, residuals) -> FitResult:
    """Package a :class:`~.least_squares.Minimum` with its sensitivity."""

    def cost(theta: np.ndarray) -> float:
        r = residuals(theta)
        return float(r @ r) if np.all(np.isfinite(r)) else float("inf")

    names = family.names
    finite = np.isfinite(found.cost)
    status = "ok" if finite else "failed"
    message = f"{mode} fit of {family.key}: {found.message}"
    if finite and found.cost >= found.start_cost:
        message += "; no improvement on the start, start kept"
    return FitResult(
        status=status,
        message=message,
        law=family.key,
        mode=mode,
        parameters={n: float(v) for n, v in zip(names, found.theta, strict=True)},
        units=family.units(),
        fixed=family.fixed(reference),
        cost=found.cost,
        start_cost=found.start_cost,
        start={
            n: float(v)
            for n, v in zip(names, np.clip(start, family.lower, family.upper), strict=True)
        },
        evaluations=found.evaluations,
        sensitivity=cost_profile(cost, found.theta, names) if finite else {},
    )
