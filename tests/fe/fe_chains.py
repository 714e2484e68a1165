"""Small FE models for the physics tests: straight chains of bars and a small coiled web."""

from __future__ import annotations

import math

import numpy as np

from workbench.spinweb.fe.folding import coiled_star
from workbench.spinweb.fe.kernel import ATTACHED, FREE
from workbench.spinweb.fe.material import DENSITY, YOUNGS_MODULUS, CableMaterial
from workbench.spinweb.fe.mesh import square_net
from workbench.spinweb.fe.model import FEModel, lumped_masses, rigid_spin_velocities, web_model
from workbench.spinweb.fe.torque_codes import OP_NONE, CompiledLaw

NO_TORQUE = CompiledLaw.from_ops("none", [(OP_NONE, ())])

AREA = 1e-5


def chain_model(
    start: float,
    stop: float,
    n_bars: int,
    *,
    tip_mass: float = 0.0,
    fix_first: bool = True,
    fix_last: bool = False,
    omega0: float = 0.0,
    hub_inertia: float = 1e12,
    damping_beta: float = 0.0,
    prestrain: float = 0.0,
) -> FEModel:
    """A straight chain along x from ``start`` to ``stop`` (deployed, rest length (stop−start)/n).

    Node positions are stretched by ``prestrain``; fixed ends are attached to the hub.
    """
    material = CableMaterial(YOUNGS_MODULUS, DENSITY, AREA)
    rest = (stop - start) / n_bars
    xs = start + np.arange(n_bars + 1) * rest * (1.0 + prestrain)
    positions = np.zeros((n_bars + 1, 3))
    positions[:, 0] = xs
    bars = np.column_stack([np.arange(n_bars), np.arange(1, n_bars + 1)])
    rest_length = np.full(n_bars, rest)
    mass = lumped_masses(n_bars + 1, bars, material.mass_per_length() * rest_length)
    mass[-1] += tip_mass
    kind = np.full(n_bars + 1, FREE, dtype=np.int8)
    if fix_first:
        kind[0] = ATTACHED
    if fix_last:
        kind[-1] = ATTACHED
    return FEModel(
        positions=positions,
        velocities=rigid_spin_velocities(positions, omega0),
        mass=mass,
        kind=kind,
        bars=bars,
        rest_length=rest_length,
        material=material,
        hub_inertia=hub_inertia,
        hub_radius=0.0,
        omega0=omega0,
        tip_nodes=np.array([n_bars]),
        damping_beta=damping_beta,
    )


def coiled_web(side=30.0, omega0=2 * math.pi / 5, contact=True, damping_beta=0.0) -> FEModel:
    """The default web's coiled star scaled down to ``side`` (same mesh width, areal mass, hub)."""
    return web_model(
        coiled_star(square_net(side, 2.5)),
        web_mass=122.0 * (side / 100.0) ** 2,
        corner_mass=1.0,
        hub_inertia=1984.5,
        hub_radius=6.3,
        omega0=omega0,
        youngs_modulus=180e9,
        density=1540.0,
        contact=contact,
        damping_beta=damping_beta,
    )
