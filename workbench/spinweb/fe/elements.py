"""Bars and nodes of the central-difference step (section 3.4.1), over runs of them: the
pieces the serial loop (:mod:`.kernel`, all bars and nodes) and the parallel pass
(:mod:`.parallel`, one part's) both call, so the two kernels compute every bar force, switch
correction, release and drift with the same code.

A run is a row (start, stop) of an (r, 2) index array; each function loops over its runs inside
(a call per node would cost more than the node's work, and contiguous runs keep the serial
loop's speed).  The loop indices are unsigned: numba then drops the negative-index wraparound of
every array access (measured: bar forces 30% slower with signed run bounds).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

FREE = 0
ATTACHED = 1
CONTACT = 2

#: Columns of the step-5 data of one switched bar (:func:`switch_energy_errors` and
#: :func:`switch_inverse_masses` write them, :func:`~.kernel.switch_impulses` reads them):
#: τ_e + debt, the axis u at t_n, hub arm ρ, inverse mass s.
SWITCH_COLUMNS = ("tau", "axis_x", "axis_y", "axis_z", "arm", "inverse_mass")
S_TAU = SWITCH_COLUMNS.index("tau")
S_AXIS_X = SWITCH_COLUMNS.index("axis_x")  # u_x, u_y, u_z in consecutive columns
S_AXIS_Y = SWITCH_COLUMNS.index("axis_y")
S_AXIS_Z = SWITCH_COLUMNS.index("axis_z")
S_ARM = SWITCH_COLUMNS.index("arm")
S_INVERSE_MASS = SWITCH_COLUMNS.index("inverse_mass")


@njit(cache=True, inline="always")
def bar_geometry(x, bars, e):
    """End nodes, end-to-end vector and current length of bar e."""
    i = bars[e, 0]
    j = bars[e, 1]
    dx = x[j, 0] - x[i, 0]
    dy = x[j, 1] - x[i, 1]
    dz = x[j, 2] - x[i, 2]
    return i, j, dx, dy, dz, math.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=True)
def bar_forces(web, x, v, f, taut, bar_runs, lo, hi, switched):
    """Step 2 for the bars of ``bar_runs`` and the nodes lo ≤ i < hi: zero f of those
    nodes, then add to them the forces of the no-compression co-rotational bars,
    N = max(EA ε + β EA ε̇, 0) along each bar while L > L₀, none when slack (Eq. 3.65).

    A bar whose first end is among the nodes keeps its slack–taut state in ``taut``; each one that
    changed is written to ``switched``.  Returns their count.
    """
    bars, rest_length = web.bars, web.rest_length
    axial_stiffness, damping_beta = web.axial_stiffness, web.damping_beta
    for i in range(np.uint64(lo), np.uint64(hi)):
        f[i, 0] = 0.0
        f[i, 1] = 0.0
        f[i, 2] = 0.0
    count = 0
    for r in range(bar_runs.shape[0]):
        for e in range(np.uint64(bar_runs[r, 0]), np.uint64(bar_runs[r, 1])):
            i, j, dx, dy, dz, length = bar_geometry(x, bars, e)
            l0 = rest_length[e]
            own = lo <= i < hi
            if length > l0:
                if own and not taut[e]:
                    taut[e] = True
                    switched[count] = e
                    count += 1
                n = axial_stiffness * (length - l0) / l0
                if damping_beta > 0.0:
                    dv = (
                        dx * (v[j, 0] - v[i, 0])
                        + dy * (v[j, 1] - v[i, 1])
                        + dz * (v[j, 2] - v[i, 2])
                    )
                    n = max(0.0, n + damping_beta * axial_stiffness * dv / (length * l0))
                scale = n / length
                fx = scale * dx
                fy = scale * dy
                fz = scale * dz
                if own:
                    f[i, 0] += fx
                    f[i, 1] += fy
                    f[i, 2] += fz
                if lo <= j < hi:
                    f[j, 0] -= fx
                    f[j, 1] -= fy
                    f[j, 2] -= fz
            elif own and taut[e]:
                taut[e] = False
                switched[count] = e
                count += 1
    return count


@njit(cache=True)
def _elastic_bar(d0, d1, d2, l0, axial_stiffness):
    """(length, N/length, strain energy) of a bar with end difference d, N = max(EA ε, 0)."""
    length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    if length <= l0:
        return length, 0.0, 0.0
    n = axial_stiffness * (length - l0) / l0
    return length, n / length, 0.5 * n * (length - l0)


@njit(cache=True)
def switch_energy_errors(web, x, x_prev, debt, switched, count, rows):
    """Step 5, first part, of the bars ``switched[:count]`` that switched between slack and taut
    from x_{n−1} to x_n: row q gets τ_e + debt (τ_e = ΔU − ½ (N u|_{n−1} + N u|_n)·Δd, the
    bar's energy error of the step; the debt is then cleared) and the axis u at t_n (0 for
    coincident ends)."""
    bars, rest_length, axial_stiffness = web.bars, web.rest_length, web.axial_stiffness
    for q in range(count):
        e = switched[q]
        i = bars[e, 0]
        j = bars[e, 1]
        p0 = x_prev[j, 0] - x_prev[i, 0]
        p1 = x_prev[j, 1] - x_prev[i, 1]
        p2 = x_prev[j, 2] - x_prev[i, 2]
        d0, d1, d2 = x[j, 0] - x[i, 0], x[j, 1] - x[i, 1], x[j, 2] - x[i, 2]
        _, scale_prev, energy_prev = _elastic_bar(p0, p1, p2, rest_length[e], axial_stiffness)
        length, scale, energy = _elastic_bar(d0, d1, d2, rest_length[e], axial_stiffness)
        work = 0.5 * (
            (scale_prev * p0 + scale * d0) * (d0 - p0)
            + (scale_prev * p1 + scale * d1) * (d1 - p1)
            + (scale_prev * p2 + scale * d2) * (d2 - p2)
        )
        rows[q, S_TAU] = energy - energy_prev - work + debt[e]
        debt[e] = 0.0
        length = max(length, 1e-300)
        rows[q, S_AXIS_X] = d0 / length
        rows[q, S_AXIS_Y] = d1 / length
        rows[q, S_AXIS_Z] = d2 / length


@njit(cache=True)
def switch_inverse_masses(x, kind, mass, bars, switched, count, rows, inertia):
    """Step 5, first part, the rest: row q gets the hub arm ρ = (x_j × u)_z − (x_i × u)_z over
    the hub-fixed ends (0 if both are) and the pair's inverse mass along u, s = 1/m of free ends
    + u_z²/m of the axial freedom of contact nodes + ρ²/J_tot of the hub."""
    for q in range(count):
        e = switched[q]
        i = bars[e, 0]
        j = bars[e, 1]
        arm = 0.0
        s = 0.0
        for node, sign in ((i, -1.0), (j, 1.0)):
            if kind[node] == FREE:
                s += 1.0 / mass[node]
            else:
                arm += sign * (x[node, 0] * rows[q, S_AXIS_Y] - x[node, 1] * rows[q, S_AXIS_X])
                if kind[node] == CONTACT:
                    s += rows[q, S_AXIS_Z] ** 2 / mass[node]
        if kind[i] != FREE and kind[j] != FREE:
            arm = 0.0  # both ends ride the rigid hub: only axial freedoms can move
        rows[q, S_ARM] = arm
        rows[q, S_INVERSE_MASS] = s + arm * arm / inertia


@njit(cache=True)
def load_hub(node_runs, x, v, f, mass, kind, hub_xy, omega):
    """Step 3 and the hub's load for the nodes of ``node_runs``: a contact node pulled off the
    surface (outward in-plane force) is released with the surface velocity; returns the
    hub-fixed nodes' summed (torque Σ (x × f)_z, inertia Σ m |X|²)."""
    torque = 0.0
    inertia = 0.0
    for r in range(node_runs.shape[0]):
        for i in range(np.uint64(node_runs[r, 0]), np.uint64(node_runs[r, 1])):
            k = kind[i]
            if k == CONTACT and f[i, 0] * x[i, 0] + f[i, 1] * x[i, 1] > 0.0:
                kind[i] = FREE  # pulled off: leaves with the surface velocity
                v[i, 0] = -omega * x[i, 1]
                v[i, 1] = omega * x[i, 0]
                k = FREE
            if k != FREE:
                torque += x[i, 0] * f[i, 1] - x[i, 1] * f[i, 0]
                inertia += mass[i] * (hub_xy[i, 0] ** 2 + hub_xy[i, 1] ** 2)
    return torque, inertia


@njit(cache=True)
def drift(node_runs, x, x_prev, v, f, mass, kind, kick_dt, dt):
    """Step 4 for the nodes of ``node_runs``: x_prev keeps x_n; a free node's velocity by
    ``kick_dt`` f/m and its position by Δt v; a contact node only along the axis; a hub-fixed
    node stays (placed at R(ψ) X at the next step)."""
    for r in range(node_runs.shape[0]):
        for i in range(np.uint64(node_runs[r, 0]), np.uint64(node_runs[r, 1])):
            x_prev[i, 0] = x[i, 0]
            x_prev[i, 1] = x[i, 1]
            x_prev[i, 2] = x[i, 2]
            k = kind[i]
            if k == FREE:
                rm = kick_dt / mass[i]
                v[i, 0] += rm * f[i, 0]
                v[i, 1] += rm * f[i, 1]
                v[i, 2] += rm * f[i, 2]
                x[i, 0] += dt * v[i, 0]
                x[i, 1] += dt * v[i, 1]
                x[i, 2] += dt * v[i, 2]
            elif k == CONTACT:
                v[i, 2] += kick_dt * f[i, 2] / mass[i]
                x[i, 2] += dt * v[i, 2]
