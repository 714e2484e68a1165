"""The analytical model's web as an FE model (``[fe] folding = "arms"``, issue 15): n cable arms
wound clockwise on the hub surface, the consistency check of section 3.4 against §3.2.

What the hub-coiled model of :mod:`workbench.spinweb.hub_coiled` assumes, built as far as a
truss can: each arm is a chain of ``mesh_width`` bars from a root on the hub at r (ATTACHED) to
its tip, lying on the circle of radius r (the coil's thickness neglected, as in Eq. 3.27); the
chain's mass per length is the star pattern's, μ(σ) = 2 m_w σ / (n L_max²) at distance σ from the
tip (so the uncoiled part of length L has a(L) = m_c + m_w L²/L_max² and b(L) of Eqs. 3.21–3.22),
plus m_c/n at each tip.

The outer L₀ of each arm (``initial_length``, the analytical start α₀ = −(π/2 + (L_max − L₀)/r))
starts uncoiled: free, straight along the tangent t̂ at the point r n̂ where it leaves the hub,
with the analytical start's velocities.  A station at distance d along t̂ moves at
−r ω₀ t̂ + d (ω₀ + α̇₀) n̂: the arm turns at ω₀ + α̇₀ and unwinds at L̇ = r α̇₀ (α̇₀ = ω₀ by
default, :func:`~workbench.spinweb.models.hub_coiled_initial_state`).  The coiled nodes start
stuck to the hub (CONTACT: they turn with it, so J₀ = J_hub + a(L_max) r², plus the uncoiled
stations' Σ m d² that the analytical model carries as b²/a at L₀) and leave it where the chain
pulls them outward.  The arm's EA is ``youngs_modulus`` times the cross-section of a solid arm
of the arm's mean mass per length, far stiffer than the web's cables.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.spinweb.fe.kernel import ATTACHED, CONTACT, FREE
from workbench.spinweb.fe.material import CableMaterial
from workbench.spinweb.fe.model import ArmLayout, FEModel, lumped_masses, rigid_spin_velocities


def arm_chain_masses(max_length: float, web_mass: float, arms: int, bars: int) -> np.ndarray:
    """Masses of the ``bars`` equal elements of one arm, root first: ∫ μ(σ) dσ over each."""
    sigma = max_length - np.linspace(0.0, max_length, bars + 1)  # distance from the tip
    return web_mass / (arms * max_length**2) * (sigma[:-1] ** 2 - sigma[1:] ** 2)


def arm_area(web_mass: float, density: float, arms: int, max_length: float) -> float:
    """A of a solid arm of the arm's mean mass per length, m_w / (ρ n L_max)."""
    return web_mass / (density * arms * max_length)


def chain_material(
    youngs_modulus: float, area: float, bars: np.ndarray, mass: np.ndarray, step: float
) -> CableMaterial:
    """The arms' material: EA = E A, and a density that sets the wave speed c of the chain's
    highest mode, ω_e² = EA/L_e (1/m_i + 1/m_j), c = ω_max L_e/2, so Δt = 0.9 L_e/c is stable
    (the density only sets c here, not the node masses)."""
    stiffness = youngs_modulus * area
    omega_max = math.sqrt(
        float(np.max(stiffness / step * (1 / mass[bars[:, 0]] + 1 / mass[bars[:, 1]])))
    )
    wave_speed = omega_max * step / 2.0
    return CableMaterial(youngs_modulus, youngs_modulus / wave_speed**2, area)


def tangent_offsets(
    hub_radius: float, turn: float, leave_turn: float, step: float, coiled: np.ndarray
) -> np.ndarray:
    """Distance d along the tangent at the leaving point (angle ``leave_turn`` behind the root)
    of each station of one arm, 0 while coiled: the first uncoiled station one bar of ``step``
    from the last coiled one (on the circle at ``turn`` per bar), the rest one ``step`` apart, so
    that no bar starts stretched."""
    offsets = np.zeros(len(coiled))
    uncoiled = np.flatnonzero(~coiled)
    if len(uncoiled) == 0:
        return offsets
    last = turn * (uncoiled[0] - 1)  # the last coiled station's angle behind the root
    normal = np.array([math.cos(leave_turn), -math.sin(leave_turn)])
    tangent = np.array([normal[1], -normal[0]])
    w = hub_radius * (normal - np.array([math.cos(last), -math.sin(last)]))
    wt = float(w @ tangent)
    first = -wt + math.sqrt(wt * wt - float(w @ w) + step * step)  # |w + d t̂| = step
    offsets[uncoiled] = first + step * np.arange(len(uncoiled))
    return offsets


def coiled_arms_model(
    *,
    hub_radius: float,
    hub_inertia: float,
    max_length: float,
    web_mass: float,
    corner_mass: float,
    arms: int,
    mesh_width: float,
    youngs_modulus: float,
    density: float,
    omega0: float,
    contact: bool,
    initial_length: float,
    initial_alpha_rate: float,
    damping_beta: float = 0.0,
) -> FEModel:
    """The FE model of the module docstring (``corner_mass``: the total of all tips)."""
    count = max(1, math.ceil(max_length / mesh_width - 1e-9))
    step = max_length / count
    turn = 2.0 * math.asin(min(1.0, step / (2.0 * hub_radius)))  # chords of length Δs on r
    per_arm = count + 1
    station = step * np.arange(per_arm)  # arc length from the root
    leave = max_length - initial_length  # where the uncoiled start leaves the hub
    coiled = station <= leave + 1e-12 * max_length
    positions = np.zeros((arms * per_arm, 3))
    unwinding = np.zeros((arms * per_arm, 3))  # velocity beyond turning with the hub
    bars = []
    leave_turn = turn * leave / step  # the leaving point's angle behind the root
    offsets = tangent_offsets(hub_radius, turn, leave_turn, step, coiled)
    for arm in range(arms):
        root = 2 * math.pi * arm / arms
        angles = root - turn * np.arange(per_arm)  # clockwise from the root, chords of Δs
        first = arm * per_arm
        xy = hub_radius * np.column_stack([np.cos(angles), np.sin(angles)])
        normal = np.array([math.cos(root - leave_turn), math.sin(root - leave_turn)])
        tangent = np.array([normal[1], -normal[0]])  # clockwise
        along = offsets[~coiled, None]
        xy[~coiled] = hub_radius * normal + along * tangent
        positions[first : first + per_arm, :2] = xy
        # the uncoiled start turns at ω₀ + α̇₀ about its leaving point: d α̇₀ n̂ beyond ω₀ e_z × x
        unwinding[first : first + per_arm, :2][~coiled] = along * initial_alpha_rate * normal
        bars += [(first + k, first + k + 1) for k in range(count)]
    bars = np.array(bars, dtype=np.int64)
    element = np.tile(arm_chain_masses(max_length, web_mass, arms, count), arms)
    mass = lumped_masses(len(positions), bars, element)
    tips = np.arange(arms) * per_arm + count
    mass[tips] += corner_mass / arms
    kind = np.where(np.tile(coiled, arms), CONTACT, FREE).astype(np.int8)  # L₀ free
    kind[np.arange(arms) * per_arm] = ATTACHED
    area = arm_area(web_mass, density, arms, max_length)
    material = chain_material(youngs_modulus, area, bars, mass, step)
    return FEModel(
        positions=positions,
        velocities=rigid_spin_velocities(positions, omega0) + unwinding,
        mass=mass,
        kind=kind,
        bars=bars,
        rest_length=np.full(len(bars), step),
        material=material,
        hub_inertia=hub_inertia,
        hub_radius=hub_radius if contact else 0.0,
        omega0=omega0,
        tip_nodes=tips,
        damping_beta=damping_beta,
        arm_layout=ArmLayout(np.tile(np.arange(per_arm), arms), step, element),
        uncoiled_start_inertia=float(np.sum(mass * np.tile(offsets, arms) ** 2)),
    )
