"""The FE model: nodes, lumped masses, active bars and the rigid hub (section 3.4.1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.spinweb.fe.folding import FoldedWeb
from workbench.spinweb.fe.kernel import ATTACHED, FREE, bar_diagnostics
from workbench.spinweb.fe.material import CableMaterial, area_for_web_mass


@dataclass(frozen=True)
class ArmLayout:
    """Where the mass sits along the star arms (:mod:`.calibration`): each node's ``station``,
    steps of ``spacing`` from its arm's root (0: on the hub or off the arms; the tips at the
    largest station), and each active bar's mass ``bar_mass`` (a node's mass beyond its bars'
    halves is a point mass, e.g. a corner mass)."""

    station: np.ndarray  # (n,) int
    spacing: float
    bar_mass: np.ndarray  # (b,)


@dataclass(frozen=True)
class FEModel:
    """Everything the time loop needs, in SI units; arrays are copied by each run."""

    positions: np.ndarray  # (n, 3)
    velocities: np.ndarray  # (n, 3)
    mass: np.ndarray  # (n,)
    kind: np.ndarray  # (n,) int8: FREE / ATTACHED (CONTACT appears during a run)
    bars: np.ndarray  # (b, 2) int64 active bars (bars inside the rigid hub are dropped)
    rest_length: np.ndarray  # (b,)
    material: CableMaterial
    hub_inertia: float  # J_hub about the axis, without the attached web nodes
    hub_radius: float  # contact radius of the hub cylinder; 0 switches contact off
    omega0: float
    tip_nodes: np.ndarray  # nodes whose mean in-plane radius measures the deployment
    damping_beta: float = 0.0
    arm_layout: ArmLayout | None = None  # None: a web without star arms
    #: Σ m d² of the stations that start uncoiled along the tangent (``folding = "arms"``,
    #: d: distance from where they leave the hub): the inertia beyond the coiled web's, which
    #: the analytical model carries as b²/a at L₀ rather than in J₀.
    uncoiled_start_inertia: float = 0.0

    @property
    def n_nodes(self) -> int:
        return len(self.mass)

    @property
    def n_bars(self) -> int:
        return len(self.bars)

    def total_inertia(self) -> float:
        """J_hub + Σ m ρ² of every node: the system's inertia about the axis at the start."""
        rho2 = self.positions[:, 0] ** 2 + self.positions[:, 1] ** 2
        return self.hub_inertia + float(np.sum(self.mass * rho2))

    def coiled_inertia(self) -> float:
        """J₀ of the analytical model: the start's inertia without the uncoiled start's Σ m d²."""
        return self.total_inertia() - self.uncoiled_start_inertia

    def initial_energy(self) -> float:
        """Kinetic energy of the nodes and the hub plus the strain energy at t = 0."""
        kinetic = 0.5 * float(np.sum(self.mass * np.sum(self.velocities**2, axis=1)))
        strain = bar_diagnostics(
            self.positions, self.bars, self.rest_length, self.material.axial_stiffness
        )[0]
        return kinetic + 0.5 * self.hub_inertia * self.omega0**2 + strain

    def initial_angular_momentum(self) -> float:
        """H(0) = J_hub ω₀ + Σ m (x × v)_z."""
        x, v = self.positions, self.velocities
        return self.hub_inertia * self.omega0 + float(
            np.sum(self.mass * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]))
        )


def rigid_spin_velocities(positions: np.ndarray, omega: float) -> np.ndarray:
    """v = ω e_z × x: the folded web turns with the hub at the start (section 3.4.1 (i))."""
    v = np.zeros_like(positions)
    v[:, 0] = -omega * positions[:, 1]
    v[:, 1] = omega * positions[:, 0]
    return v


def lumped_masses(n_nodes: int, bars: np.ndarray, bar_mass: np.ndarray) -> np.ndarray:
    """Half of each bar's mass to each of its two end nodes."""
    mass = np.zeros(n_nodes)
    np.add.at(mass, bars[:, 0], 0.5 * bar_mass)
    np.add.at(mass, bars[:, 1], 0.5 * bar_mass)
    return mass


def web_model(
    folded: FoldedWeb,
    *,
    web_mass: float,
    corner_mass: float,
    hub_inertia: float,
    hub_radius: float,
    omega0: float,
    youngs_modulus: float,
    density: float,
    contact: bool = True,
    damping_beta: float = 0.0,
) -> FEModel:
    """FE model of a folded web: A scaled to the web mass, corner masses, inner rings on the hub."""
    net = folded.net
    area = area_for_web_mass(web_mass, net.total_length(), density)
    material = CableMaterial(youngs_modulus, density, area)
    rest = np.full(len(net.bars), net.mesh_width)
    mass = lumped_masses(len(net.lattice), net.bars, material.mass_per_length() * rest)
    corners = net.corner_nodes()
    mass[corners] += corner_mass
    kind = np.where(folded.attached, ATTACHED, FREE).astype(np.int8)
    inside = folded.attached[net.bars[:, 0]] & folded.attached[net.bars[:, 1]]
    return FEModel(
        positions=folded.positions.copy(),
        velocities=rigid_spin_velocities(folded.positions, omega0),
        mass=mass,
        kind=kind,
        bars=net.bars[~inside].copy(),
        rest_length=rest[~inside],
        material=material,
        hub_inertia=hub_inertia,
        hub_radius=hub_radius if contact else 0.0,
        omega0=omega0,
        tip_nodes=corners,
        damping_beta=damping_beta,
        arm_layout=ArmLayout(
            folded.station, net.mesh_width, (material.mass_per_length() * rest)[~inside]
        ),
    )
