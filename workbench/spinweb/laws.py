"""The MK-type feedback laws of the thesis (section 4.1) and the spool law of paper 3.

Each is a frozen dataclass registered by name in :data:`workbench.laws.LAWS`, so case files and
the law registry reach them once the spin-web domain is imported.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from workbench.laws import register_law
from workbench.laws.base import FeedbackLaw, check_finite, check_positive


@register_law
@dataclass(frozen=True)
class MKLaw(FeedbackLaw):
    """Melnikov–Koshelev drooping law, Eq. 4.1: M = M̂ (1 − ω/ω₀).

    ``torque_max`` is M̂ [N m], ``omega_0`` the initial hub rate ω₀ [rad/s].
    """

    name: ClassVar[str] = "mk"
    torque_max: float
    omega_0: float

    def __post_init__(self) -> None:
        check_finite("law", torque_max=self.torque_max)
        check_positive("law", omega_0=self.omega_0)

    def torque(self, omega: Any, t: Any) -> Any:
        return self.torque_max * (1.0 - omega / self.omega_0)


@register_law
@dataclass(frozen=True)
class MKPowerLaw(FeedbackLaw):
    """MK power law, Eq. 4.2: M = M̂ (1 − ω/ω₀)^γ.

    For ω > ω₀ (negative base) the odd extension M̂ sign(d)|d|^γ, d = 1 − ω/ω₀, is used, which
    is Eq. 4.1 at γ = 1.  ``exponent`` is γ > 0.
    """

    name: ClassVar[str] = "mk-power"
    torque_max: float
    omega_0: float
    exponent: float

    def __post_init__(self) -> None:
        check_finite("law", torque_max=self.torque_max)
        check_positive("law", omega_0=self.omega_0, exponent=self.exponent)

    def torque(self, omega: Any, t: Any) -> Any:
        droop = 1.0 - omega / self.omega_0
        return self.torque_max * np.sign(droop) * np.abs(droop) ** self.exponent


@register_law
@dataclass(frozen=True)
class ModifiedMKLaw(FeedbackLaw):
    """Modified MK law, Eq. 4.3: M = max(0, M̂ (1 − ω/ω_f)); ``omega_f`` is the target rate."""

    name: ClassVar[str] = "mk-modified"
    torque_max: float
    omega_f: float

    def __post_init__(self) -> None:
        check_finite("law", torque_max=self.torque_max)
        check_positive("law", omega_f=self.omega_f)

    def torque(self, omega: Any, t: Any) -> Any:
        return np.maximum(0.0, self.torque_max * (1.0 - omega / self.omega_f))


@register_law
@dataclass(frozen=True)
class SpoolHedgepethLaw(FeedbackLaw):
    """Hedgepeth/LOFT-style law for spool-coiled arms (thesis §2.2.2, paper 3).

    Phase 1 (t < ``release_time``): constant torque M = M̂ supplies the angular momentum while the
    spools pay out slowly at ``slow_rate`` [m/s].  Release: the torque ramps linearly to zero
    over ``ramp_time`` [s] and the spools pay out at ``fast_rate``:

        M(t)  = M̂ · clip((t_r + t_ramp − t) / t_ramp, 0, 1)
        L̇_ref(t) = slow_rate (t < t_r), fast_rate (t ≥ t_r)

    The spool tension tracks the rate schedule, L̈ = k (L̇_ref − L̇) with k = ``rate_gain``
    [1/s]; the simulator solves Eqs. 3.34–3.35 for the tension nN that gives this L̈ and clips it
    at nN ≥ 0 (a spool can only pull).
    """

    name: ClassVar[str] = "spool-hedgepeth"
    torque_max: float
    release_time: float
    ramp_time: float
    slow_rate: float
    fast_rate: float
    rate_gain: float = 1.0

    def __post_init__(self) -> None:
        check_finite("law", torque_max=self.torque_max, slow_rate=self.slow_rate)
        check_finite("law", fast_rate=self.fast_rate)
        check_positive("law", release_time=self.release_time, ramp_time=self.ramp_time)
        check_positive("law", rate_gain=self.rate_gain)

    def torque(self, omega: Any, t: Any) -> Any:
        share = np.clip((self.release_time + self.ramp_time - t) / self.ramp_time, 0.0, 1.0)
        return self.torque_max * share + 0.0 * np.asarray(omega)

    def length_rate(self, t: Any) -> Any:
        """The scheduled pay-out rate L̇_ref(t) [m/s]."""
        return np.where(np.asarray(t) < self.release_time, self.slow_rate, self.fast_rate)
