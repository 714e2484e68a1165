"""The law families that can be fitted: which fields are free, their units, bounds and start.

* ``mk`` — MK-law, Eq. 4.1: free M̂; ω₀ fixed to the web's initial rate.
* ``mk-power`` — MK power-law, Eq. 4.2: free M̂, γ; ω₀ fixed.
* ``mk-modified`` — modified MK-law, Eq. 4.3: free M̂, ω_f.
* ``spool`` — the Hedgepeth/LOFT spool law (thesis §2.2.2): free M̂, release and ramp time; the
  pay-out rates and the rate gain are fixed (taken from the reference run).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError
from workbench.laws import FeedbackLaw, make_law
from workbench.spinweb.parameters import WebParameters

from .reference import ReferenceTrajectory

#: SI units of every law field a table can show.
UNITS = {
    "torque_max": "N m",
    "omega_0": "rad/s",
    "omega_f": "rad/s",
    "exponent": "1",
    "release_time": "s",
    "ramp_time": "s",
    "slow_rate": "m/s",
    "fast_rate": "m/s",
    "rate_gain": "1/s",
}


@dataclass(frozen=True)
class LawFamily:
    """A law of :mod:`workbench.laws` with its free parameters (``names``, ``lower``, ``upper``)."""

    key: str
    law_name: str
    model: str
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    fixed_values: Callable[[WebParameters, Mapping[str, float]], dict[str, float]]
    start: Callable[[ReferenceTrajectory], tuple[float, ...]]

    def fixed(self, reference: ReferenceTrajectory) -> dict[str, float]:
        """The law fields that are not fitted, for the reference's web."""
        return self.fixed_values(reference.parameters, reference.fixed)

    def build(self, theta, reference: ReferenceTrajectory) -> FeedbackLaw:
        """The law with free parameters ``theta`` (InputError on NaN or out-of-range values)."""
        return self.law_for(theta, reference.parameters, reference.fixed)

    def law_for(
        self, theta, parameters: WebParameters, extra: Mapping[str, float] | None = None
    ) -> FeedbackLaw:
        """The law for ``parameters`` (``extra``: fixed spool rates) with free ``theta``."""
        values = [float(v) for v in np.asarray(theta, dtype=float)]
        for name, value in zip(self.names, values, strict=True):
            if not np.isfinite(value):
                raise InputError(f"parameters.{name}", f"must be finite (got {value!r})")
        fixed = self.fixed_values(parameters, extra or {})
        return make_law(self.law_name, **fixed, **dict(zip(self.names, values, strict=True)))

    def units(self) -> dict[str, str]:
        return {name: UNITS[name] for name in self.names}


def _peak(reference: ReferenceTrajectory) -> float:
    return max(float(np.max(np.abs(reference.torque))), 1e-9)


def _release_start(reference: ReferenceTrajectory) -> tuple[float, float, float]:
    """(M̂, release time, ramp time) read off a constant-then-ramp torque history."""
    peak, t, torque = _peak(reference), reference.t, reference.torque
    high = t[torque >= 0.99 * peak]
    release = float(high[-1]) if high.size else float(t[len(t) // 2])
    low = t[(t > release) & (torque <= 0.01 * peak)]
    ramp = float(low[0] - release) if low.size else 0.1 * reference.final_time
    return peak, max(release, 1e-3), max(ramp, 1e-3)


def _omega_0(parameters: WebParameters, extra: Mapping[str, float]) -> dict[str, float]:
    return {"omega_0": parameters.omega_0}


def _nothing(parameters: WebParameters, extra: Mapping[str, float]) -> dict[str, float]:
    return {}


def _spool_fixed(parameters: WebParameters, extra: Mapping[str, float]) -> dict[str, float]:
    missing = [k for k in ("slow_rate", "fast_rate") if k not in extra]
    if missing:
        raise InputError(
            f"spool reference.{missing[0]}", "unknown pay-out rate", "fit to a spool run"
        )
    return {k: extra[k] for k in ("slow_rate", "fast_rate", "rate_gain") if k in extra}


FAMILIES: dict[str, LawFamily] = {
    family.key: family
    for family in (
        LawFamily(
            "mk",
            "mk",
            "hub-coiled",
            ("torque_max",),
            (0.0,),
            (np.inf,),
            _omega_0,
            lambda r: (_peak(r),),
        ),
        LawFamily(
            "mk-power",
            "mk-power",
            "hub-coiled",
            ("torque_max", "exponent"),
            (0.0, 0.05),
            (np.inf, 20.0),
            _omega_0,
            lambda r: (_peak(r), 1.0),
        ),
        LawFamily(
            "mk-modified",
            "mk-modified",
            "hub-coiled",
            ("torque_max", "omega_f"),
            (0.0, 1e-3),
            (np.inf, np.inf),
            _nothing,
            lambda r: (_peak(r), r.parameters.omega_f),
        ),
        LawFamily(
            "spool",
            "spool-hedgepeth",
            "spool-coiled",
            ("torque_max", "release_time", "ramp_time"),
            (0.0, 1e-6, 1e-6),
            (np.inf, np.inf, np.inf),
            _spool_fixed,
            _release_start,
        ),
    )
}


def family(key: str) -> LawFamily:
    """The family ``key``; InputError naming the known ones otherwise."""
    try:
        return FAMILIES[key]
    except KeyError:
        known = ", ".join(FAMILIES)
        raise InputError("--law", f"unknown law {key!r}", f"use one of {known}") from None
