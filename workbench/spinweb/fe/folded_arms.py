"""The real web's folding geometry and inertia with the star held folded (``[fe] folding =
"folded-arms"``, issue 15, item 2, step a).

The coiled star of Eqs. 3.74–3.81 (:func:`~.folding.coiled_star`) moves every node of one arm
station (the accordion stack across the sector) together.  Holding the star folded keeps each
stack together for the whole run, so the web becomes four chains, one node per station: a
station's node sits where its stack sits in the folded web (z = 0) and carries the stack's
lumped mass (the corner masses at the tips included).  Each chain hangs from its root, the
corner (±2Δ, ±2Δ) of the deployed centre (a vertex of the inner 16-gon), attached to the hub.
As in the consistency case (:mod:`.arms`) the tip is free and the coiled stations start stuck to
the hub: they turn with it and leave it where the chain pulls them outward; nothing sticks again
unless ``contact``.  Everything else (the inner rings and the stacks off the arms, on the inner
boundary) rides the hub: its Σ m ρ² is added to J_hub, so the model starts with the folded web's
J₀.  The chain's EA is that of the consistency case's arms, so the stiff arms separate the
geometry and inertia from the flexibility of the real web.
"""

from __future__ import annotations

import numpy as np

from workbench.spinweb.fe.arms import chain_material
from workbench.spinweb.fe.folding import INNER_RINGS, N_ARMS, FoldedWeb
from workbench.spinweb.fe.kernel import ATTACHED, CONTACT, FREE
from workbench.spinweb.fe.model import ArmLayout, FEModel, rigid_spin_velocities


def folded_arms_model(
    folded: FoldedWeb, web: FEModel, youngs_modulus: float, area: float
) -> FEModel:
    """The chains of the module docstring from a coiled star ``folded`` and its FE ``web``
    (:func:`~.model.web_model`: node masses, hub and start); EA = ``youngs_modulus`` · ``area``."""
    step = folded.net.mesh_width
    stations = int(folded.station.max())
    lattice = folded.net.lattice
    positions, mass, kind, bars, tips = [], [], [], [], []
    on_chains = np.zeros(web.n_nodes, dtype=bool)
    for arm in range(N_ARMS):
        stacks = [
            np.flatnonzero((folded.arm == arm) & (folded.station == s))
            for s in range(1, stations + 1)
        ]
        corner = INNER_RINGS * np.sign(lattice[stacks[0][0]])  # the arm's quadrant
        root = int(np.flatnonzero(np.all(lattice == corner, axis=1))[0])
        start = len(mass)
        positions.append(folded.positions[root, :2])
        mass.append(web.mass[root])
        kind.append(ATTACHED)
        on_chains[root] = True
        for stack in stacks:
            positions.append(folded.positions[stack[0], :2])
            mass.append(float(web.mass[stack].sum()))
            kind.append(CONTACT)
            on_chains[stack] = True
        kind[-1] = FREE  # the tip, free to leave
        bars += [(start + k, start + k + 1) for k in range(stations)]
        tips.append(start + stations)
    xy = np.array(positions)
    xyz = np.column_stack([xy, np.zeros(len(xy))])
    rest = web.positions[~on_chains, :2]
    riding = float(np.sum(web.mass[~on_chains] * np.sum(rest**2, axis=1)))
    bars = np.array(bars, dtype=np.int64)
    mass = np.array(mass)
    return FEModel(
        positions=xyz,
        velocities=rigid_spin_velocities(xyz, web.omega0),
        mass=mass,
        kind=np.array(kind, dtype=np.int8),
        bars=bars,
        rest_length=np.full(len(bars), step),
        material=chain_material(youngs_modulus, area, bars, mass, step),
        hub_inertia=web.hub_inertia + riding,
        hub_radius=web.hub_radius,
        omega0=web.omega0,
        tip_nodes=np.array(tips),
        damping_beta=web.damping_beta,
        arm_layout=ArmLayout(np.tile(np.arange(stations + 1), N_ARMS), step, np.zeros(len(bars))),
    )
