"""The parallel force pass of the FE loop (``[fe] threads`` > 1): one numba ``prange`` region
per step, race-free by node ownership.

The nodes are cut into P contiguous index ranges (one per thread) of about equal bar count.  A
part evaluates every bar with an end among its nodes and adds the force only to its own ends
(a bar across two parts is evaluated by both), so each node's force is summed over its bars in
bar order, exactly as in the serial loop, and no two threads write one node.  The part that owns
a bar's first end keeps its slack–taut state and switch data.  In the same region a part then
releases, loads the hub with and drifts its own nodes, except the *halo*: the ends of bars
across parts, whose positions and velocities the other part is still reading; those, the hub's
sum and the switch list follow serially (:func:`parallel_step`).  The result is the serial
step's, up to the order of the hub-torque sum (round-off).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from workbench.spinweb.fe.elements import (
    S_AXIS_Z,
    bar_forces,
    drift,
    load_hub,
    switch_energy_errors,
    switch_inverse_masses,
)


class Partition(NamedTuple):
    """Node ranges ``node_start[p]:node_start[p+1]`` of the parts; the bars each part evaluates,
    ``bar_runs[bar_start[p]:bar_start[p+1]]``, and its nodes outside the halo,
    ``inner_runs[inner_start[p]:inner_start[p+1]]``; the halo nodes, ``halo_runs``.  Runs are
    (start, stop) rows of ascending index ranges (:mod:`.elements`).  No parts (``node_start``
    of length 1): the serial loop."""

    node_start: np.ndarray
    bar_start: np.ndarray
    bar_runs: np.ndarray
    inner_start: np.ndarray
    inner_runs: np.ndarray
    halo_runs: np.ndarray

    @property
    def parts(self) -> int:
        return len(self.node_start) - 1


def index_runs(mask: np.ndarray) -> np.ndarray:
    """The (start, stop) rows of the maximal runs of True in a boolean mask."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return np.column_stack([np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)]).astype(
        np.int64
    )


def _stacked(masks: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(start offsets, stacked runs) of the runs of each mask."""
    runs = [index_runs(mask) for mask in masks]
    start = np.concatenate([[0], np.cumsum([len(r) for r in runs])]).astype(np.int64)
    return start, np.concatenate(runs)


def serial_partition() -> Partition:
    """The empty partition that selects the serial loop."""
    empty = np.zeros(0, dtype=np.int64)
    no_runs = np.zeros((0, 2), dtype=np.int64)
    return Partition(np.zeros(1, dtype=np.int64), empty, no_runs, empty, no_runs, no_runs)


def partition(bars: np.ndarray, n_nodes: int, parts: int) -> Partition:
    """``parts`` contiguous node ranges with about equal numbers of bar ends (``parts`` ≥ 2)."""
    ends = np.cumsum(np.bincount(bars.ravel(), minlength=n_nodes))
    cuts = np.searchsorted(ends, ends[-1] * np.arange(1, parts) / parts, side="right")
    node_start = np.concatenate([[0], cuts, [n_nodes]]).astype(np.int64)
    part_of = np.searchsorted(node_start, np.arange(n_nodes), side="right") - 1
    first, second = part_of[bars[:, 0]], part_of[bars[:, 1]]
    halo = np.zeros(n_nodes, dtype=np.bool_)
    halo[bars[first != second].ravel()] = True
    bar_start, bar_runs = _stacked([(first == p) | (second == p) for p in range(parts)])
    inner_start, inner_runs = _stacked([(part_of == p) & ~halo for p in range(parts)])
    return Partition(node_start, bar_start, bar_runs, inner_start, inner_runs, index_runs(halo))


class PartWork(NamedTuple):
    """Per-part results of the region: switched bars and their data rows (τ and u), their
    count, and the part's hub torque and inertia."""

    switched: np.ndarray
    rows: np.ndarray
    count: np.ndarray
    torque: np.ndarray
    inertia: np.ndarray


@njit(cache=True)
def _advance_part(p, web, state, f, layout, work, omega, kick_dt, dt):
    """One part's share of the step: forces on its nodes and its switches, then release, hub
    load and drift of its nodes outside the halo."""
    x, x_prev, v, kind = state.x, state.x_prev, state.v, state.kind
    bar_runs = layout.bar_runs[layout.bar_start[p] : layout.bar_start[p + 1]]
    inner = layout.inner_runs[layout.inner_start[p] : layout.inner_start[p + 1]]
    lo, hi = layout.node_start[p], layout.node_start[p + 1]
    count = bar_forces(web, x, v, f, state.taut, bar_runs, lo, hi, work.switched[p])
    switch_energy_errors(web, x, x_prev, state.debt, work.switched[p], count, work.rows[p])
    work.count[p] = count
    work.torque[p], work.inertia[p] = load_hub(inner, x, v, f, web.mass, kind, state.hub_xy, omega)
    drift(inner, x, x_prev, v, f, web.mass, kind, kick_dt, dt)


@njit(cache=True, parallel=True)
def _region(web, state, f, layout, work, omega, kick_dt, dt):
    """All parts at once (one ``prange`` region)."""
    for p in prange(layout.node_start.shape[0] - 1):
        _advance_part(p, web, state, f, layout, work, omega, kick_dt, dt)


@njit(cache=True)
def parallel_step(web, state, f, layout, work, switched, data, omega, psi, torque, kick_dt, dt):
    """Steps 2–4 and the first part of step 5 with the parts in parallel, then the halo, the hub
    and the switch list (ascending bar index, as the serial loop makes it) serially.

    Fills f, ``switched[:count]`` and the rows ``data[:count]``.  Returns (switched count,
    total hub torque, hub inertia with its nodes, ω, ψ), like :func:`~.kernel.serial_step`.
    """
    _region(web, state, f, layout, work, omega, kick_dt, dt)
    x, x_prev, v, kind = state.x, state.x_prev, state.v, state.kind
    total_torque = torque
    inertia = web.hub_inertia
    count = 0
    for p in range(layout.node_start.shape[0] - 1):
        total_torque += work.torque[p]
        inertia += work.inertia[p]
        for q in range(work.count[p]):
            switched[count] = work.switched[p, q]
            data[count, : S_AXIS_Z + 1] = work.rows[p, q, : S_AXIS_Z + 1]
            count += 1
    halo = layout.halo_runs
    node_torque, node_inertia = load_hub(halo, x, v, f, web.mass, kind, state.hub_xy, omega)
    total_torque += node_torque
    inertia += node_inertia
    drift(halo, x, x_prev, v, f, web.mass, kind, kick_dt, dt)
    if count > 1:
        order = np.argsort(switched[:count])
        switched[:count] = switched[:count][order]
        data[:count] = data[:count][order]
    # hub-fixed nodes keep x_n in-plane through the drift
    switch_inverse_masses(x, kind, web.mass, web.bars, switched, count, data, inertia)
    omega += kick_dt * total_torque / inertia
    psi += dt * omega
    return count, total_torque, inertia, omega, psi
