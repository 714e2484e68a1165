"""The deployed square cable net of side S and mesh width Δ (section 3.4.2).

Nodes sit on the integer lattice (i, j), −S/(2Δ) ≤ i, j ≤ S/(2Δ), at (iΔ, jΔ); one truss joins
each pair of lattice neighbours.  Integer coordinates are kept so the folding maps can decide
sectors and fold parities exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError


@dataclass(frozen=True)
class SquareNet:
    """Lattice coordinates, positions and bar connectivity of the deployed web."""

    side: float
    mesh_width: float
    lattice: np.ndarray  # (n_nodes, 2) int, units of Δ, centred on the hub axis
    bars: np.ndarray  # (n_bars, 2) int node indices

    @property
    def half_cells(self) -> int:
        """S/(2Δ): lattice steps from the centre to an edge."""
        return int(self.lattice.max())

    @property
    def positions(self) -> np.ndarray:
        """Deployed positions (n_nodes, 3) in metres, z = 0."""
        xyz = np.zeros((len(self.lattice), 3))
        xyz[:, :2] = self.lattice * self.mesh_width
        return xyz

    def corner_nodes(self) -> np.ndarray:
        """Indices of the four corner nodes (where the corner masses sit)."""
        h = self.half_cells
        return np.flatnonzero(np.all(np.abs(self.lattice) == h, axis=1))

    def total_length(self) -> float:
        """Sum of all deployed bar lengths (every bar is Δ long)."""
        return len(self.bars) * self.mesh_width


def square_net(side: float, mesh_width: float) -> SquareNet:
    """Build the net; S/(2Δ) must be an integer ≥ 3 so the centre and both inner rings are nodes."""
    if mesh_width <= 0 or side <= 0:
        raise InputError("web.side / fe.mesh_width", "must be positive", "give lengths in metres")
    ratio = side / (2.0 * mesh_width)
    half = round(ratio)
    if abs(ratio - half) > 1e-9 or half < 3:
        raise InputError(
            "fe.mesh_width",
            f"S/(2Δ) = {ratio:g} is not an integer ≥ 3",
            "choose Δ so that the half side holds a whole number (≥ 3) of meshes",
        )
    ticks = np.arange(-half, half + 1)
    jj, ii = np.meshgrid(ticks, ticks, indexing="ij")
    lattice = np.column_stack([ii.ravel(), jj.ravel()]).astype(np.int64)
    n = 2 * half + 1
    index = np.arange(n * n).reshape(n, n)  # index[j, i]
    horizontal = np.column_stack([index[:, :-1].ravel(), index[:, 1:].ravel()])
    vertical = np.column_stack([index[:-1, :].ravel(), index[1:, :].ravel()])
    bars = np.vstack([horizontal, vertical]).astype(np.int64)
    return SquareNet(side=side, mesh_width=mesh_width, lattice=lattice, bars=bars)
