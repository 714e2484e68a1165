"""The energy balance of an FE run (issue 15, item 2): E(t) − E(0) = W(t) − D(t).

E = kinetic + strain energy of the nodes and the hub (the loop's discrete energy, history
columns ``kinetic_energy`` and ``strain_energy``) less the switch energy the loop still owes
(``switch_debt``, :mod:`.kernel` step 5: an error a switch impulse could not remove yet, taken at
the bar's next switch).  W = ∫ M ω dt is the work of the hub torque (trapezoidal rule over the
history rows).  D is the energy the inelastic sticking contact took, summed by the loop at each
node that sticks: its kinetic energy (:func:`.kernel.stick`) and the share of the half-step
energy the stick moves (:func:`.kernel.stick_step_correction`), history column
``contact_dissipated``.  So every term is measured and the balance is a check of the run: the
error is the largest |E − E(0) − W + D| over the debt samples, relative to the largest E of the
run (the torque may pump several times E(0) into the web).  A large debt means the trajectory
carries that much spurious energy: the switch impulses could not take it back (light nodes
beside heavy ones, docs/fe-validation.md).  Stiffness damping (``[fe] damping_beta``)
dissipates energy that D does not count.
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
    dissipated: float  # D(t_end): taken by the nodes that stuck to the hub
    residual: float  # the largest |E − E(0) − W + D| over the debt samples
    error: float  # residual / max E: relative to the most energy the web held
    largest_debt: float  # the largest switch debt sampled: energy the trajectory carries in excess

    def figures(self) -> dict[str, float]:
        """The balance as plain numbers (the decomposition table)."""
        return {
            "energy_change": self.energy_change,
            "torque_work": self.torque_work,
            "dissipated": self.dissipated,
            "energy_residual": self.residual,
            "energy_error": self.error,
            "largest_debt": self.largest_debt,
        }


def torque_work(history: pd.DataFrame) -> np.ndarray:
    """W(t) = ∫₀ᵗ M ω dt at every history row (trapezoidal rule)."""
    power = (history.torque * history.omega).to_numpy()
    steps = 0.5 * (power[1:] + power[:-1]) * np.diff(history.t.to_numpy())
    return np.concatenate([[0.0], np.cumsum(steps)])


def energy_balance(history: pd.DataFrame) -> EnergyBalance:
    """The balance of an FE history with ``switch_debt`` and ``contact_dissipated`` columns
    (:class:`~.simulate.FEResult`)."""
    sampled = np.flatnonzero(history.switch_debt.notna().to_numpy())
    energy = (history.kinetic_energy + history.strain_energy).to_numpy()
    initial = float(energy[0])  # no debt at t = 0
    corrected = np.concatenate(
        [[initial], energy[sampled] - history.switch_debt.to_numpy()[sampled]]
    )
    work = np.concatenate([[0.0], torque_work(history)[sampled]])
    dissipated = np.concatenate([[0.0], history.contact_dissipated.to_numpy()[sampled]])
    residual = corrected - initial - work + dissipated
    return EnergyBalance(
        initial_energy=initial,
        energy_change=float(corrected[-1] - initial),
        torque_work=float(work[-1]),
        dissipated=float(dissipated[-1]),
        residual=float(np.abs(residual).max()),
        error=float(np.abs(residual).max() / corrected.max()),
        largest_debt=float(history.switch_debt.max()),
    )
