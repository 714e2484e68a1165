"""Cable data of the FE web (paper 2, docs/references.md §6) and the explicit time step."""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Zylon cable data of the thesis FE model (section 4.1).
YOUNGS_MODULUS = 180e9  # Pa
DENSITY = 1540.0  # kg/m^3
#: Courant safety factor of the thesis explicit integration, Δt = 0.9 · min(L_e / c).
COURANT_FACTOR = 0.9


@dataclass(frozen=True)
class CableMaterial:
    """Young's modulus, density and cross-section of every truss (one truss per cable)."""

    youngs_modulus: float
    density: float
    area: float

    @property
    def axial_stiffness(self) -> float:
        """EA in newtons."""
        return self.youngs_modulus * self.area

    @property
    def wave_speed(self) -> float:
        """Bar wave speed c = √(E/ρ) in m/s."""
        return math.sqrt(self.youngs_modulus / self.density)

    def mass_per_length(self) -> float:
        """ρA in kg/m."""
        return self.density * self.area


def area_for_web_mass(web_mass: float, total_cable_length: float, density: float) -> float:
    """Cross-section that gives the coarse FE mesh the mass of the real 30 mm web (section 4.1)."""
    return web_mass / (density * total_cable_length)


def stable_time_step(
    shortest_bar: float,
    wave_speed: float,
    damping_beta: float = 0.0,
    factor: float = COURANT_FACTOR,
) -> float:
    """Central-difference step Δt = factor · L_e/c, reduced for stiffness-proportional damping.

    With damping N_d = β EA ε̇ the highest mode ω_max = 2c/L_e has damping ratio ξ = β ω_max/2
    and the stability limit becomes (2/ω_max)(√(1+ξ²) − ξ) (Belytschko's bound).
    """
    step = factor * shortest_bar / wave_speed
    omega_max = 2.0 * wave_speed / shortest_bar
    xi = 0.5 * damping_beta * omega_max
    return step * (math.sqrt(1.0 + xi * xi) - xi)
