"""Folding maps of the square web (section 3.4.2): star, incomplete star, coiled star arms.

Every map sends the deployed lattice to a folded configuration with the same bar lengths (the
tests check 1e-9).  The square web has n = 4 star arms along the diagonals; each of the four
sectors |x| ≤ y tan(π/n) (rotated by multiples of 90°) is mapped in its own local frame, in which
the sector's centre line is the +y axis.  Lattice coordinates are integers (units of Δ), so sector
membership and fold parities are exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError
from workbench.spinweb.fe.mesh import SquareNet

#: Star arms of the square web.
N_ARMS = 4
#: Rings of elements that stay deployed around the hub in the incomplete star (section 3.4.2.2).
INNER_RINGS = 2


@dataclass(frozen=True)
class FoldedWeb:
    """A folded configuration of a :class:`SquareNet` and the bookkeeping the FE model needs."""

    net: SquareNet
    positions: np.ndarray  # (n_nodes, 3) folded coordinates, m
    attached: np.ndarray  # (n_nodes,) bool: node belongs to the deployed centre fixed to the hub
    arm: np.ndarray  # (n_nodes,) int: star arm (0..3) of a node on an arm, −1 otherwise
    station: np.ndarray  # (n_nodes,) int: steps Δ along its arm from the arm root, 0 off the arms
    attachment_radius: float  # radius of the ring of web nodes fixed to the hub, m


def _to_local(lattice: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sector k and local integer coordinates (a, b) with b ≥ |a|: local = R90^k · global."""
    x, y = lattice[:, 0], lattice[:, 1]
    sector = np.select([y >= np.abs(x), x >= np.abs(y), -y >= np.abs(x)], [0, 1, 2], default=3)
    a, b = x.copy(), y.copy()
    for _ in range(3):  # apply R90 (x, y) -> (−y, x) until the sector is the +y one
        turn = sector > _
        a, b = np.where(turn, -b, a), np.where(turn, a, b)
    return sector, a, b


def _to_global(sector: np.ndarray, xy_local: np.ndarray) -> np.ndarray:
    """Undo :func:`_to_local` on float in-plane coordinates: apply R90^(−k)."""
    u, v = xy_local[:, 0].copy(), xy_local[:, 1].copy()
    for k in range(3):
        turn = sector > k
        u, v = np.where(turn, v, u), np.where(turn, -u, v)
    return np.column_stack([u, v])


def zigzag_height(b: np.ndarray, mesh_width: float, theta: float) -> np.ndarray:
    """Eqs. 3.72–3.73: z of the accordion fold across the sector, fold lines every 2Δ."""
    chi = b / 2.0 - np.floor(b / 2.0)
    magnitude = np.where(chi <= 0.5, 2 * chi, 2 * (1 - chi)) * mesh_width * math.cos(theta / 2)
    sign = np.where(np.floor(b / 2.0) % 2 == 0, -1.0, 1.0)
    return sign * magnitude


def star_fold_angle(theta: float, n: int = N_ARMS) -> float:
    """Eq. 3.71: row rotation φ that keeps neighbouring sectors joined on their side lines."""
    t = math.tan(math.pi / n)
    s, c = math.sin(theta / 2), math.cos(theta / 2)
    value = (s / t + math.sqrt(t * t + c * c)) / (t * (1 + 1 / (t * t)))
    return math.acos(min(1.0, value))


def complete_star(net: SquareNet, theta: float) -> np.ndarray:
    """Eqs. 3.68–3.73: the star with fold angle θ (π deployed, 0 folded), folded to the centre."""
    if not 0.0 <= theta <= math.pi:
        raise InputError("folding.theta", f"fold angle {theta:g} rad outside [0, π]", "use 0..π")
    sector, a, b = _to_local(net.lattice)
    phi = star_fold_angle(theta)
    d = net.mesh_width
    local = np.column_stack(
        [a * d * math.cos(phi), b * d * math.sin(theta / 2) + np.abs(a) * d * math.sin(phi)]
    )
    xyz = np.empty((len(a), 3))
    xyz[:, :2] = _to_global(sector, local)
    xyz[:, 2] = zigzag_height(b, d, theta)
    return xyz


def _inner_ring_vertices(rings: int, mesh_width: float) -> tuple[dict, float]:
    """Regular 8w-gon of side Δ replacing the boundary of the deployed (2w)Δ square (w = rings)."""
    count = 8 * rings
    radius = mesh_width / (2 * math.sin(math.pi / count))
    ring = []
    for i in range(-rings, rings + 1):
        for j in range(-rings, rings + 1):
            if max(abs(i), abs(j)) == rings:
                ring.append((i, j))
    ring.sort(key=lambda q: math.atan2(q[1], q[0]) % (2 * math.pi))
    vertices = {}
    for k, q in enumerate(ring):
        angle = 2 * math.pi * k / count
        vertices[q] = radius * np.array([math.cos(angle), math.sin(angle)])
    return vertices, radius


def incomplete_star(net: SquareNet, circular: bool = True) -> FoldedWeb:
    """Eqs. 3.74–3.76 at θ = 0: two inner rings stay deployed, the arms fold along the diagonals.

    With ``circular`` the deployed centre's boundary becomes a regular 16-gon of side Δ and every
    folded node hanging on a boundary point (the accordion stacks and the arms) moves with it, which
    keeps all lengths of bars that are not inside the hub (those become part of the rigid hub).
    """
    w = INNER_RINGS
    if net.half_cells <= w:
        raise InputError("fe.mesh_width", "the web has no arms outside the inner rings", "refine Δ")
    d = net.mesh_width
    sector, a, b = _to_local(net.lattice)
    t, sn, cn = math.tan(math.pi / N_ARMS), math.sin(math.pi / N_ARMS), math.cos(math.pi / N_ARMS)
    phi = star_fold_angle(0.0)
    on_arm = np.abs(a) > w  # |x₀| > 2Δ tan(π/n), exact on the lattice since tan(π/4) = 1
    local = np.where(
        on_arm[:, None],
        np.column_stack(
            [
                a * d * math.cos(phi) + w * d * np.sign(a) * t * (1 - sn),
                np.abs(a) * d * math.sin(phi) + w * d * t * (1 - cn),
            ]
        ),
        np.column_stack([a * d, np.minimum(b, w) * d]),
    )
    xyz = np.empty((len(a), 3))
    xyz[:, :2] = _to_global(sector, local)
    xyz[:, 2] = np.where(b >= w, zigzag_height(b, d, 0.0), 0.0)
    inner = np.max(np.abs(net.lattice), axis=1) <= w
    # Anchor of each folded node on the inner boundary: (a, w) for stacks, the corner for arms.
    anchor_local = np.column_stack([np.where(on_arm, np.sign(a) * w, a), np.full_like(a, w)])
    anchor = np.rint(_to_global(sector, anchor_local.astype(float))).astype(int)
    arm = np.where(on_arm, _arm_of_corner(anchor), -1)
    station = np.where(on_arm, np.abs(a) - w, 0)
    radius = math.hypot(w * d, w * d)
    if circular:
        vertices, radius = _inner_ring_vertices(w, d)
        for node in range(len(a)):
            if inner[node] and max(abs(int(q)) for q in net.lattice[node]) < w:
                continue
            q = tuple(int(v) for v in (net.lattice[node] if inner[node] else anchor[node]))
            xyz[node, :2] += vertices[q] - np.asarray(q) * d
        arm_nodes = np.flatnonzero(on_arm)
        corner_xy = anchor[arm_nodes] * d
        direction = corner_xy / np.linalg.norm(corner_xy, axis=1)[:, None]
        xyz[arm_nodes, :2] = (
            np.array([vertices[tuple(q)] for q in anchor[arm_nodes]])
            + station[arm_nodes, None] * d * direction
        )
    return FoldedWeb(net, xyz, inner, arm, station, radius)


def _arm_of_corner(corner: np.ndarray) -> np.ndarray:
    """Arm index 0..3 of the diagonal through a corner lattice point (quadrant order)."""
    angle = np.arctan2(corner[:, 1], corner[:, 0]) % (2 * math.pi)
    return np.floor(angle / (math.pi / 2)).astype(int) % N_ARMS


def coil_turn_angle(apothem: float, mesh_width: float) -> float:
    """Eq. 3.80: relative rotation α of successive arm segments closing a circle round the hub."""
    return -(math.pi - 2 * math.acos(mesh_width / (2 * math.sqrt(apothem**2 + mesh_width**2 / 4))))


def coiled_star(
    net: SquareNet,
    separation: float = 0.01,
    perturbation: float = 0.0,
    seed: int | None = None,
) -> FoldedWeb:
    """Eqs. 3.77–3.81: the incomplete star with its arms wound clockwise around the hub.

    Arm segment m (m = 1..K) points along γ_m = β − π/2 + α/2 + Σ_{j<m} α_j with α_j = α − (j−1)ϑ,
    ϑ = ``separation``·α (Eq. 3.81), β the arm's root angle (Eq. 3.78) and α from Eq. 3.80 with the
    apothem of the inner polygon as r₀, so the first turn lies on the polygon and each later turn a
    little outside.  All nodes of one arm station (the accordion stack) move together, z unchanged.
    ``perturbation`` > 0 draws each arm's ϑ as ϑ (1 + perturbation · N(0, 1)) from ``seed``: an
    asymmetric start that still keeps every length.
    """
    star = incomplete_star(net, circular=True)
    d = net.mesh_width
    count = 8 * INNER_RINGS
    apothem = star.attachment_radius * math.cos(math.pi / count)
    alpha = coil_turn_angle(apothem, d)
    rng = np.random.default_rng(seed)
    xyz = star.positions.copy()
    stations = int(star.station.max())
    for arm in range(N_ARMS):
        factor = 1.0 + perturbation * rng.standard_normal() if perturbation > 0 else 1.0
        nodes = np.flatnonzero(star.arm == arm)
        root = xyz[nodes[star.station[nodes] == 1][0], :2] - d * _unit(xyz[nodes[0], :2])
        beta = math.atan2(root[1], root[0])
        turns = alpha - np.arange(stations) * separation * alpha * factor
        gamma = beta - math.pi / 2 + alpha / 2 + np.concatenate([[0.0], np.cumsum(turns[:-1])])
        chain = root + d * np.cumsum(np.column_stack([np.cos(gamma), np.sin(gamma)]), axis=0)
        xyz[nodes, :2] = chain[star.station[nodes] - 1]
    return FoldedWeb(net, xyz, star.attached, star.arm, star.station, star.attachment_radius)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def star_web(net: SquareNet, theta: float) -> FoldedWeb:
    """The complete star at fold angle θ as a :class:`FoldedWeb`; the inner rings ride the hub."""
    xyz = complete_star(net, theta)
    inner = np.max(np.abs(net.lattice), axis=1) <= INNER_RINGS
    radius = float(np.max(np.linalg.norm(xyz[inner, :2], axis=1)))
    none = np.full(len(xyz), -1)
    return FoldedWeb(net, xyz, inner, none, np.zeros(len(xyz), dtype=int), radius)
