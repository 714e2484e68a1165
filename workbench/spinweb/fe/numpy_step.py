"""The same central-difference step as :mod:`.kernel`, vectorised with numpy.

A second, independent implementation: the tests check it reproduces the compiled loop, and the
benchmark measures the compiled loop against it.  The slack–taut impulses of one step are
applied in rounds of bars that share no node (nor the hub), which gives the kernel's
one-bar-after-another result.
"""

from __future__ import annotations

import numpy as np

from workbench.spinweb.fe.kernel import CONTACT, FREE, LoopState


def new_state(model) -> dict:
    """The loop state at t = 0: the arrays of :class:`~.kernel.LoopState`, ω and ψ."""
    return {**LoopState.initial(model)._asdict(), "omega": model.omega0, "psi": 0.0}


def _elastic(d, rest_length, axial_stiffness):
    """Lengths, tensions max(EA ε, 0) and strain energies of bars with end differences d."""
    length = np.sqrt(np.einsum("ij,ij->i", d, d))
    n = np.where(length > rest_length, axial_stiffness * (length - rest_length) / rest_length, 0.0)
    return length, n, 0.5 * n * (length - rest_length)


def numpy_bar_forces(x, v, bars, rest_length, axial_stiffness, damping_beta):
    """No-compression truss forces (Eq. 3.65), scattered with bincount, and the taut mask."""
    i, j = bars[:, 0], bars[:, 1]
    d = x[j] - x[i]
    length = np.sqrt(np.einsum("ij,ij->i", d, d))
    n = axial_stiffness * (length - rest_length) / rest_length
    if damping_beta > 0.0:
        rate = np.einsum("ij,ij->i", d, v[j] - v[i]) / (length * rest_length)
        n = n + damping_beta * axial_stiffness * rate
    taut = length > rest_length
    scale = np.zeros_like(length)
    scale[taut] = np.maximum(n[taut], 0.0) / length[taut]
    pair = scale[:, None] * d
    f = np.empty_like(x)
    size = len(x)
    for axis in range(3):
        f[:, axis] = np.bincount(i, pair[:, axis], size) - np.bincount(j, pair[:, axis], size)
    return f, taut


def _rounds(i, j, on_hub):
    """Round of each listed bar: one more than the last earlier bar sharing a node or the hub."""
    last = {}
    rounds = np.empty(len(i), dtype=int)
    for q, (a, b, hub) in enumerate(zip(i.tolist(), j.tolist(), on_hub.tolist(), strict=True)):
        keys = (a, b, -1) if hub else (a, b)
        rounds[q] = 1 + max(last.get(key, -1) for key in keys)
        for key in keys:
            last[key] = rounds[q]
    return rounds


def _switch_impulses(state, model, f, switched, x_n, x_prev, total_torque, inertia, dt):
    """Step 5 of :mod:`.kernel`: the energy-consistent central impulses of the switched bars,
    applied to the velocities after the kick and (times Δt) to the positions after the drift."""
    x, v, kind, debt = state["x"], state["v"], state["kind"], state["debt"]
    mass, ea, half = model.mass, model.material.axial_stiffness, 0.5 * dt
    bars = model.bars[switched]
    rest = model.rest_length[switched]
    i, j = bars[:, 0], bars[:, 1]
    d_prev = x_prev[j] - x_prev[i]
    d = x_n[j] - x_n[i]
    length_prev, n_prev, energy_prev = _elastic(d_prev, rest, ea)
    length, n, energy = _elastic(d, rest, ea)
    force = 0.5 * ((n_prev / length_prev)[:, None] * d_prev + (n / length)[:, None] * d)
    tau = energy - energy_prev - np.einsum("ij,ij->i", force, d - d_prev) + debt[switched]
    debt[switched] = 0.0
    u = d / length[:, None]
    fixed_i, fixed_j = kind[i] != FREE, kind[j] != FREE
    both = fixed_i & fixed_j
    arm = np.where(fixed_j, x_n[j, 0] * u[:, 1] - x_n[j, 1] * u[:, 0], 0.0) - np.where(
        fixed_i, x_n[i, 0] * u[:, 1] - x_n[i, 1] * u[:, 0], 0.0
    )
    arm[both] = 0.0
    inverse_mass = np.zeros(len(switched))
    for ends, fixed in ((i, fixed_i), (j, fixed_j)):
        axial = np.where(kind[ends] == CONTACT, u[:, 2] ** 2, 0.0)
        inverse_mass += np.where(fixed, axial, 1.0) / mass[ends]
    inverse_mass += arm**2 / inertia
    rounds = _rounds(i, j, fixed_i | fixed_j)
    for level in range(rounds.max() + 1):
        q = np.flatnonzero((rounds == level) & (tau != 0.0) & (inverse_mass > 0.0))
        if len(q) == 0:
            continue
        omega_n = state["omega"] - half * total_torque / inertia
        w = omega_n * arm[q]
        for ends, fixed, sign in ((i[q], fixed_i[q], -1.0), (j[q], fixed_j[q], 1.0)):
            velocity = v[ends] - half * f[ends] / mass[ends, None]
            velocity[fixed, :2] = 0.0
            velocity[fixed & (kind[ends] != CONTACT), 2] = 0.0
            w += sign * np.einsum("ij,ij->i", velocity, u[q])
        s, t = inverse_mass[q], tau[q]
        discriminant = w * w - 2.0 * s * t
        ok = discriminant >= 0.0
        root = np.copysign(np.sqrt(np.where(ok, discriminant, 0.0)), w)
        impulse = np.where(ok, -2.0 * t / np.where(ok, w + root, 1.0), -w / s)
        short = q[~ok]
        debt[switched[short]] = (t - 0.5 * w * w / s)[~ok]
        spin = np.sum(impulse * arm[q]) / inertia
        state["omega"] += spin
        state["psi"] += dt * spin
        for ends, fixed, sign in ((i[q], fixed_i[q], -1.0), (j[q], fixed_j[q], 1.0)):
            change = (sign * impulse)[:, None] * u[q] / mass[ends, None]
            free = ends[~fixed]
            v[free] += change[~fixed]
            x[free] += dt * change[~fixed]
            touching = fixed & (kind[ends] == CONTACT)
            v[ends[touching], 2] += change[touching, 2]
            x[ends[touching], 2] += dt * change[touching, 2]


def numpy_step(state: dict, model, torque: float, dt: float, step: int) -> None:
    """Advance ``state`` (:func:`new_state`) by step ``step`` in place."""
    x, v, kind, hub_xy = state["x"], state["v"], state["kind"], state["hub_xy"]
    omega, psi = state["omega"], state["psi"]
    c, s = np.cos(psi), np.sin(psi)
    fixed = kind != FREE
    x[fixed, 0] = c * hub_xy[fixed, 0] - s * hub_xy[fixed, 1]
    x[fixed, 1] = s * hub_xy[fixed, 0] + c * hub_xy[fixed, 1]
    v[fixed, 0] = -omega * x[fixed, 1]
    v[fixed, 1] = omega * x[fixed, 0]
    f, taut = numpy_bar_forces(
        x, v, model.bars, model.rest_length, model.material.axial_stiffness, model.damping_beta
    )
    switched = np.flatnonzero(taut != state["taut"])
    state["taut"] = taut
    pulled = (kind == CONTACT) & (np.einsum("ij,ij->i", f[:, :2], x[:, :2]) > 0.0)
    kind[pulled] = FREE
    v[pulled, 0] = -omega * x[pulled, 1]
    v[pulled, 1] = omega * x[pulled, 0]
    fixed = kind != FREE
    total_torque = torque + np.sum(x[fixed, 0] * f[fixed, 1] - x[fixed, 1] * f[fixed, 0])
    inertia = model.hub_inertia + np.sum(model.mass[fixed] * np.sum(hub_xy[fixed] ** 2, axis=1))
    kick = 0.5 * dt if step == 0 else dt
    omega = omega + kick * total_torque / inertia
    psi = psi + dt * omega
    x_prev, x_n = state["x_prev"], x.copy()
    free = kind == FREE
    v[free] += kick * f[free] / model.mass[free, None]
    x[free] += dt * v[free]
    touching = kind == CONTACT
    v[touching, 2] += kick * f[touching, 2] / model.mass[touching]
    x[touching, 2] += dt * v[touching, 2]
    state["omega"], state["psi"], state["x_prev"] = omega, psi, x_n
    if step > 0 and len(switched):
        _switch_impulses(state, model, f, switched, x_n, x_prev, total_torque, inertia, dt)
    omega, psi = state["omega"], state["psi"]
    radius2 = model.hub_radius**2
    if radius2 > 0.0:
        c, s = np.cos(psi), np.sin(psi)
        for i in np.flatnonzero(free & (x[:, 0] ** 2 + x[:, 1] ** 2 < radius2)):
            m = model.mass[i]
            moment = m * (x[i, 0] * v[i, 1] - x[i, 1] * v[i, 0])
            rho2 = x[i, 0] ** 2 + x[i, 1] ** 2
            omega = (inertia * omega + moment) / (inertia + m * rho2)
            inertia += m * rho2
            hub_xy[i] = (c * x[i, 0] + s * x[i, 1], -s * x[i, 0] + c * x[i, 1])
            kind[i] = CONTACT
    state["omega"], state["psi"] = omega, psi
