"""The energy balance of an FE run (issue 15, item 2): E(t) − E(0) = W(t) − D(t).

E = kinetic + strain energy of the nodes and the hub (the loop's discrete energy, history
columns ``kinetic_energy`` and ``strain_energy``) less the switch energy the loop still owes
(``switch_debt``, :mod:`.kernel` step 5: an error a switch impulse could not remove yet, taken at
the bar's next switch).  W = ∫ M ω dt is the work of the hub torque (trapezoidal rule over the
history rows).  D is the energy the inelastic sticking contact removes (kernel step 6), measured
as the energy lost over the intervals between debt samples in which the number of nodes on the
hub changed (one history row either side included); over every other interval the balance
must close by itself.  The error is the largest |E − E(0) − W + D| relative to the largest E of
the run (the torque may pump several times E(0) into the web).  With debt samples at every step
(``simulate(..., history_every=1, chunks=steps)``) D is the loss of the sticking steps alone;
with the coarse samples of a stored run an interval often holds a sticking step, and D then
takes the whole loss of those intervals (``sticking_intervals`` says how many).  A large debt
means the trajectory carries that much spurious energy: the switch impulses could not take it
back (light nodes beside heavy ones, as near the point-mass limit, docs/fe-validation.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class EnergyBalance:
    """The balance of one run, energies in J; ``error`` relative to the run's largest E."""

    initial_energy: float  # E(0)
    energy_change: float  # E(t_end) − E(0), debt removed
    torque_work: float  # W(t_end)
    dissipated: float  # D(t_end): lost over the intervals in which nodes stuck or left
    residual: float  # the largest |E − E(0) − W + D| over the debt samples
    error: float  # residual / max E: relative to the most energy the web held
    largest_debt: float  # the largest switch debt sampled: energy the trajectory carries in excess
    intervals: int  # intervals between debt samples
    sticking_intervals: int  # of which the number of nodes on the hub changed

    def figures(self) -> dict[str, float | int]:
        """The balance as plain numbers (the decomposition table)."""
        return {
            "energy_change": self.energy_change,
            "torque_work": self.torque_work,
            "dissipated": self.dissipated,
            "energy_residual": self.residual,
            "energy_error": self.error,
            "largest_debt": self.largest_debt,
            "sticking_intervals": self.sticking_intervals,
            "intervals": self.intervals,
        }


def torque_work(history: pd.DataFrame) -> np.ndarray:
    """W(t) = ∫₀ᵗ M ω dt at every history row (trapezoidal rule)."""
    power = (history.torque * history.omega).to_numpy()
    steps = 0.5 * (power[1:] + power[:-1]) * np.diff(history.t.to_numpy())
    return np.concatenate([[0.0], np.cumsum(steps)])


def energy_balance(history: pd.DataFrame) -> EnergyBalance:
    """The balance of an FE history with a ``switch_debt`` column (:class:`FEResult`)."""
    sampled = np.flatnonzero(history.switch_debt.notna().to_numpy())
    energy = (history.kinetic_energy + history.strain_energy).to_numpy()
    corrected = energy[sampled] - history.switch_debt.to_numpy()[sampled]
    work = torque_work(history)[sampled]
    initial = float(energy[0])  # no debt at t = 0
    corrected = np.concatenate([[initial], corrected])
    work = np.concatenate([[0.0], work])
    deficit = np.diff(corrected) - np.diff(work)  # energy gained beyond the work, per interval
    contact = history.contact_nodes.to_numpy()
    bounds = np.concatenate([[0], sampled])
    pairs = zip(bounds[:-1], bounds[1:], strict=True)
    # the count changes a row late or early: one row either side of the interval is included
    sticking = np.array([np.ptp(contact[max(lo - 1, 0) : hi + 2]) > 0 for lo, hi in pairs])
    dissipated = -np.cumsum(np.where(sticking, deficit, 0.0))
    residual = corrected - initial - work + np.concatenate([[0.0], dissipated])
    return EnergyBalance(
        initial_energy=initial,
        energy_change=float(corrected[-1] - initial),
        torque_work=float(work[-1]),
        dissipated=float(dissipated[-1]) if len(dissipated) else 0.0,
        residual=float(np.abs(residual).max()),
        error=float(np.abs(residual).max() / corrected.max()),
        largest_debt=float(history.switch_debt.max()),
        intervals=len(deficit),
        sticking_intervals=int(sticking.sum()),
    )
