"""The explicit central-difference time loop, one numba function (section 3.4.1), serial or
with the force pass in parallel (:mod:`.parallel`, ``[fe] threads``).

State per node: position x, half-step velocity v, mass m and a kind (FREE, ATTACHED: part of the
rigid hub, CONTACT: stuck in-plane to the hub surface, free along the axis).  Hub-fixed nodes
carry their hub-frame coordinates X and move as x = R(ψ) X.  Per step n:

1. place hub-fixed nodes at R(ψₙ) X;
2. truss forces of the no-compression co-rotational bars, N = max(EA ε + β EA ε̇, 0) (Eq. 3.65),
   listing the bars that changed between slack and taut since step n − 1;
3. release contact nodes pulled off the surface (outward in-plane force), with the hub's velocity;
4. torque M(ω, t) of the compiled law; hub: J_tot ω̇ = M + Σ_hub-fixed (x × f)_z; free nodes
   v += Δt f/m (contact nodes only along z), then x += Δt v, ψ += Δt ω;
5. slack–taut switches: a central impulse along each bar that changed state (below), added to
   the new velocities and, times Δt, to the new positions;
6. kinematic, fully inelastic contact: a free node that crossed the hub radius sticks to the hub
   where it is (its penetration is one step's travel, and no position jump means no spurious
   strain energy); ω jumps so that J_tot ω + Σ m x × v is unchanged (the impulse comes from the
   hub), and the energy this takes is summed (history ``contact_dissipated``: the kinetic
   energy, and at the next step the half-step share, :func:`stick_step_correction`).

Discrete energy.  For linear bars central differences conserve exactly
E_n = ½ Σ m v_{n−½}·v_{n+½} + U(x_n) (hub: ½ J ω_{n−½} ω_{n+½}), and its change over a step is a
sum over bars of τ_e = ΔU_e − ½ (N u|_{n−1} + N u|_n)·Δd_e (the trapezoidal rule's error in the
bar's work).  While a bar stays taut or slack τ_e is the usual bounded O(Δt²) oscillation, but
when the kink of N = max(EA ε, 0) lies inside the step it is of first order, with a positive mean
over many switches at Δt = 0.9 L/c: the undamped yo-yo web gained +57% energy in 20 s.  Step 5
removes τ_e of every switched bar with the impulse J along its axis u that solves
J w + J² s/2 + τ_e = 0 (w: relative normal velocity at t_n, s: inverse mass of the pair along u,
the hub included), so no switch changes E.  The impulse is central: linear and angular momentum
stay exact.

All internal forces are central and evaluated at the same positions, so the discrete angular
momentum H = J_tot ω + Σ_free m (x × v)_z changes by exactly Δt·M per step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from workbench.spinweb.fe.elements import (
    ATTACHED,
    CONTACT,
    FREE,
    S_ARM,
    S_AXIS_X,
    S_AXIS_Z,
    S_INVERSE_MASS,
    S_TAU,
    SWITCH_COLUMNS,
    bar_forces,
    bar_geometry,
    drift,
    load_hub,
    switch_energy_errors,
    switch_inverse_masses,
)
from workbench.spinweb.fe.parallel import PartWork, parallel_step
from workbench.spinweb.fe.torque_codes import TorqueProgram, evaluate_torque

__all__ = ["ATTACHED", "CONTACT", "FREE", "run_loop"]

STATUS_OK = 0
STATUS_DIVERGED = 1

#: Columns of the history array (rows at t_n = n Δt; velocities and ω at t_n; ``switches``:
#: slack–taut changes of bars since the previous row).
HISTORY_COLUMNS = (
    "t",
    "omega",
    "torque",
    "kinetic_energy",
    "strain_energy",
    "angular_momentum",
    "torque_impulse",
    "max_tension",
    "slack_fraction",
    "tip_radius",
    "contact_nodes",
    "switches",
    "contact_dissipated",
)
H_TIME = HISTORY_COLUMNS.index("t")
H_OMEGA = HISTORY_COLUMNS.index("omega")
H_TORQUE = HISTORY_COLUMNS.index("torque")
H_KINETIC = HISTORY_COLUMNS.index("kinetic_energy")
H_STRAIN = HISTORY_COLUMNS.index("strain_energy")
H_MOMENTUM = HISTORY_COLUMNS.index("angular_momentum")
H_IMPULSE = HISTORY_COLUMNS.index("torque_impulse")
H_MAX_TENSION = HISTORY_COLUMNS.index("max_tension")
H_SLACK = HISTORY_COLUMNS.index("slack_fraction")
H_TIP_RADIUS = HISTORY_COLUMNS.index("tip_radius")
H_CONTACT = HISTORY_COLUMNS.index("contact_nodes")
H_SWITCHES = HISTORY_COLUMNS.index("switches")
H_DISSIPATED = HISTORY_COLUMNS.index("contact_dissipated")


class Web(NamedTuple):
    """What a run does not change: node masses, bars (end nodes, rest lengths, EA, stiffness
    damping β), the hub (inertia J without nodes, radius; 0: no contact) and the tip nodes."""

    mass: np.ndarray
    bars: np.ndarray
    rest_length: np.ndarray
    axial_stiffness: float
    damping_beta: float
    hub_inertia: float
    hub_radius: float
    tip_nodes: np.ndarray

    @classmethod
    def of(cls, model) -> Web:
        """The constant data of a :class:`~workbench.spinweb.fe.model.FEModel`."""
        return cls(
            model.mass,
            model.bars,
            model.rest_length,
            float(model.material.axial_stiffness),
            float(model.damping_beta),
            float(model.hub_inertia),
            float(model.hub_radius),
            model.tip_nodes,
        )


class LoopState(NamedTuple):
    """The arrays a run advances in place: x_n, x_{n−1}, half-step velocities, node kinds,
    hub-frame coordinates X, per bar whether it was taut and its energy debt (step 5), and the
    nodes that stuck in the last step with their in-plane velocities just before (step 6)."""

    x: np.ndarray
    x_prev: np.ndarray
    v: np.ndarray
    kind: np.ndarray
    hub_xy: np.ndarray
    taut: np.ndarray
    debt: np.ndarray
    stuck: np.ndarray
    stuck_velocity: np.ndarray

    @classmethod
    def initial(cls, model) -> LoopState:
        """The state at t = 0 of a :class:`~workbench.spinweb.fe.model.FEModel` (copies)."""
        return cls(
            model.positions.copy(),
            model.positions.copy(),
            model.velocities.copy(),
            model.kind.copy(),
            np.ascontiguousarray(model.positions[:, :2].copy()),
            np.zeros(model.n_bars, dtype=np.bool_),  # set by the first force evaluation
            np.zeros(model.n_bars),
            np.zeros(model.n_nodes, dtype=np.int64),
            np.zeros((model.n_nodes, 2)),
        )


class Hub(NamedTuple):
    """The scalars a run carries from chunk to chunk: ω, ψ, the torque impulse ∫M dt, the
    energy the sticking contact has dissipated (step 6), and of the last step's sticks their
    count and ω before and after them."""

    omega: float
    psi: float
    impulse: float
    dissipated: float = 0.0
    stuck_count: int = 0
    omega_before_stick: float = 0.0
    omega_after_stick: float = 0.0


class Recording(NamedTuple):
    """Where a run writes: a history row every ``history_every`` steps (:data:`HISTORY_COLUMNS`),
    a snapshot of x every ``snapshot_every``; kinetic + strain energy above ``energy_bound``
    stops it as diverged."""

    history_every: int
    history: np.ndarray
    snapshot_every: int
    snapshots: np.ndarray
    energy_bound: float


@njit(cache=True)
def _place_hub_nodes(x, v, hub_xy, kind, psi, omega):
    """Hub-fixed nodes at R(ψ) X with the in-plane velocity ω e_z × x (used by the damping)."""
    c, s = math.cos(psi), math.sin(psi)
    for i in range(x.shape[0]):
        if kind[i] != FREE:
            x[i, 0] = c * hub_xy[i, 0] - s * hub_xy[i, 1]
            x[i, 1] = s * hub_xy[i, 0] + c * hub_xy[i, 1]
            v[i, 0] = -omega * x[i, 1]
            v[i, 1] = omega * x[i, 0]


@njit(cache=True)
def bar_diagnostics(x, bars, rest_length, axial_stiffness):
    """(strain energy, largest tension, fraction of slack bars) at the current positions."""
    energy = 0.0
    largest = 0.0
    slack = 0
    for e in range(bars.shape[0]):
        i, j, dx, dy, dz, length = bar_geometry(x, bars, e)
        l0 = rest_length[e]
        if length > l0:
            n = axial_stiffness * (length - l0) / l0
            energy += 0.5 * n * (length - l0)
            largest = max(largest, n)
        else:
            slack += 1
    return energy, largest, slack / max(1, bars.shape[0])


@njit(cache=True)
def serial_step(web, state, f, nodes, bar_runs, switched, data, omega, psi, torque, kick_dt, dt):
    """Steps 2–4 and the first part of step 5 over all bars and nodes, one after another.

    Fills f, ``switched[:count]`` and their rows ``data[:count]`` of :data:`SWITCH_COLUMNS`
    (τ_e + debt and the axis u with the forces; the hub arm ρ and the inverse mass s after the
    releases).  Returns (switched count, total hub torque, hub inertia with its nodes, ω, ψ),
    like :func:`~.parallel.parallel_step`.
    """
    x, x_prev, v, kind = state.x, state.x_prev, state.v, state.kind
    count = bar_forces(web, x, v, f, state.taut, bar_runs, 0, x.shape[0], switched)
    switch_energy_errors(web, x, x_prev, state.debt, switched, count, data)
    node_torque, node_inertia = load_hub(nodes, x, v, f, web.mass, kind, state.hub_xy, omega)
    total_torque = torque + node_torque
    inertia = web.hub_inertia + node_inertia
    switch_inverse_masses(x, kind, web.mass, web.bars, switched, count, data, inertia)
    omega += kick_dt * total_torque / inertia
    psi += dt * omega
    drift(nodes, x, x_prev, v, f, web.mass, kind, kick_dt, dt)
    return count, total_torque, inertia, omega, psi


@njit(cache=True)
def switch_impulses(web, state, f, switched, count, data, omega, psi, total_torque, inertia, dt):
    """Step 5, second part: the central impulse J along u of each switched bar with
    J w + J² s/2 = −τ (module docstring), applied to v, ω and (times Δt) to x_{n+1}, ψ.

    w is the relative normal velocity at t_n: v − Δt f/(2m) of free ends and of the axial
    freedom of contact nodes, ω_n ρ of the hub.  Bars are taken in index order, each seeing the
    impulses before it.  If τ exceeds the pair's normal kinetic energy w²/(2s), that is taken and
    the rest kept in ``debt[e]``, to be taken at the bar's next switch.  Returns (ω, ψ).
    """
    x, v, kind, debt = state.x, state.v, state.kind, state.debt
    bars, mass = web.bars, web.mass
    half = 0.5 * dt
    for q in range(count):
        tau, s = data[q, S_TAU], data[q, S_INVERSE_MASS]
        if tau == 0.0 or s == 0.0:
            continue
        e = switched[q]
        i = bars[e, 0]
        j = bars[e, 1]
        w = (omega - half * total_torque / inertia) * data[q, S_ARM]
        for node, sign in ((i, -1.0), (j, 1.0)):
            if kind[node] == FREE:
                for a in range(3):
                    w += (
                        sign * (v[node, a] - half * f[node, a] / mass[node]) * data[q, S_AXIS_X + a]
                    )
            elif kind[node] == CONTACT:
                w += sign * (v[node, 2] - half * f[node, 2] / mass[node]) * data[q, S_AXIS_Z]
        discriminant = w * w - 2.0 * s * tau
        if discriminant >= 0.0:
            impulse = -2.0 * tau / (w + math.copysign(math.sqrt(discriminant), w))
        else:  # take all of the pair's normal kinetic energy now, the rest at the next switch
            impulse = -w / s
            debt[e] = tau - 0.5 * w * w / s
        spin = impulse * data[q, S_ARM] / inertia
        omega += spin
        psi += dt * spin
        for node, sign in ((i, -1.0), (j, 1.0)):
            if kind[node] == FREE:
                for a in range(3):
                    change = sign * impulse * data[q, S_AXIS_X + a] / mass[node]
                    v[node, a] += change
                    x[node, a] += dt * change
            elif kind[node] == CONTACT:
                change = sign * impulse * data[q, S_AXIS_Z] / mass[node]
                v[node, 2] += change
                x[node, 2] += dt * change
    return omega, psi


@njit(cache=True)
def stick(x, v, mass, kind, hub_xy, stuck, stuck_velocity, inertia, omega, psi, radius2):
    """Step 6: free nodes inside the hub radius stick to it, H-conserving; each is listed in
    ``stuck`` with its in-plane velocity before in ``stuck_velocity``.  Returns ω, the kinetic
    energy lost, ½ J ω² + ½ m |v_xy|² − ½ (J + m ρ²) ω'² per node (the axial v stays), and the
    number of nodes that stuck."""
    c, s = math.cos(psi), math.sin(psi)
    lost = 0.0
    count = 0
    for i in range(x.shape[0]):
        rho2 = x[i, 0] ** 2 + x[i, 1] ** 2
        if kind[i] == FREE and rho2 < radius2:
            m = mass[i]
            moment = m * (x[i, 0] * v[i, 1] - x[i, 1] * v[i, 0])
            before = 0.5 * inertia * omega**2 + 0.5 * m * (v[i, 0] ** 2 + v[i, 1] ** 2)
            omega = (inertia * omega + moment) / (inertia + m * rho2)
            inertia += m * rho2
            lost += before - 0.5 * inertia * omega**2
            hub_xy[i, 0] = c * x[i, 0] + s * x[i, 1]
            hub_xy[i, 1] = -s * x[i, 0] + c * x[i, 1]
            kind[i] = CONTACT
            stuck[count] = i
            stuck_velocity[count, 0] = v[i, 0]
            stuck_velocity[count, 1] = v[i, 1]
            count += 1
    return omega, lost, count


@njit(cache=True)
def stick_step_correction(state, f, count, omega_before, omega_after, total_torque, dt):
    """The discrete energy's share of the last step's sticks that :func:`stick` cannot see, with
    the forces f of the step after them.  The loop's energy pairs half-step velocities,
    E = ½ J ω₋½ ω₊½ + Σ ½ m v₋½·v₊½ (:func:`momentum_and_energy`), so a stick between
    them takes, beyond its kinetic energy, ½ Δt [(ω − ω') M_others + Σ (v − ω' e_z × x)·f]:
    ω, v before and ω' after the sticks, M_others the hub torque without the stuck nodes'."""
    x, kind = state.x, state.kind
    others = total_torque
    nodes = 0.0
    for q in range(count):
        i = state.stuck[q]
        fx, fy = f[i, 0], f[i, 1]
        torque = x[i, 0] * fy - x[i, 1] * fx
        if kind[i] != FREE:  # still on the hub (not released again in this step)
            others -= torque
        nodes += state.stuck_velocity[q, 0] * fx + state.stuck_velocity[q, 1] * fy
        nodes -= omega_after * torque
    return 0.5 * dt * ((omega_before - omega_after) * others + nodes)


@njit(cache=True)
def momentum_and_energy(x, v, f, mass, kind, omega, total_torque, inertia, dt):
    """(ω_n, H_n, discrete kinetic energy) at t_n from the velocities after the kick.

    Velocities at t_n are v − Δt f/(2m); the kinetic energy is the scheme's
    ½ Σ m v_{n−½}·v_{n+½} = Σ ½ v·(m v − Δt f) (hub: ½ ω (J ω − Δt M_tot)), the one central
    differences conserve with U for linear bars.
    """
    half = 0.5 * dt
    omega_n = omega - half * total_torque / inertia
    moment = inertia * omega_n
    kinetic = 0.5 * omega * (inertia * omega - dt * total_torque)
    for i in range(x.shape[0]):
        m = mass[i]
        if kind[i] == FREE:
            vx = v[i, 0] - half * f[i, 0] / m
            vy = v[i, 1] - half * f[i, 1] / m
            moment += m * (x[i, 0] * vy - x[i, 1] * vx)
            for a in range(3):
                kinetic += 0.5 * v[i, a] * (m * v[i, a] - dt * f[i, a])
        elif kind[i] == CONTACT:
            kinetic += 0.5 * v[i, 2] * (m * v[i, 2] - dt * f[i, 2])
    return omega_n, moment, kinetic


@njit(cache=True)
def _tip_radius(x, tip_nodes):
    """Mean in-plane radius of the tip nodes (0 without any)."""
    total = 0.0
    for q in range(tip_nodes.shape[0]):
        total += math.sqrt(x[tip_nodes[q], 0] ** 2 + x[tip_nodes[q], 1] ** 2)
    return total / max(1, tip_nodes.shape[0])


@njit(cache=True)
def _count_contact(kind):
    """Number of nodes stuck to the hub surface."""
    contact = 0
    for i in range(kind.shape[0]):
        contact += kind[i] == CONTACT
    return contact


@njit(cache=True)
def _copy_state(state, law):
    """Copies of what the end-state evaluation would change (the run stops after it)."""
    copied = LoopState(
        state.x.copy(),
        state.x_prev.copy(),
        state.v.copy(),
        state.kind.copy(),
        state.hub_xy,
        state.taut.copy(),
        state.debt.copy(),
        state.stuck.copy(),
        state.stuck_velocity.copy(),
    )
    return copied, TorqueProgram(law.program, law.params, law.memory.copy())


# nogil: runs in separate threads use separate cores (the FE correction's candidates)
@njit(cache=True, nogil=True)
def run_loop(web, state, hub, law, record, step0, dt, n_steps, record_end, layout):
    """Integrate n_steps of the :class:`Web` from ``state`` (:class:`LoopState`, advanced in
    place), ``hub`` (:class:`Hub`) under ``law`` (:class:`TorqueProgram`); fills the
    :class:`Recording`'s history rows and snapshots in place.  ``layout``: the
    :class:`~.parallel.Partition` of the parallel force pass, one without parts for the serial
    loop.

    Steps are numbered globally from ``step0`` (t = step·Δt) so a run can be split into chunks
    (x_prev, taut and debt carry the previous step between chunks); the state after the last step is
    recorded only with ``record_end``, on copies.  Returns (status, steps done, :class:`Hub`,
    history rows written, snapshots written).
    """
    omega, psi, impulse, dissipated = hub.omega, hub.psi, hub.impulse, hub.dissipated
    stuck, omega_before = hub.stuck_count, hub.omega_before_stick
    omega_after = hub.omega_after_stick
    history, snapshots = record.history, record.snapshots
    n_bars = web.bars.shape[0]
    f = np.zeros_like(state.x)
    switched = np.empty(n_bars, dtype=np.int64)
    data = np.empty((n_bars, len(SWITCH_COLUMNS)))
    parts = layout.node_start.shape[0] - 1
    work = PartWork(
        np.zeros((parts, n_bars), dtype=np.int64),
        np.zeros((parts, n_bars, len(SWITCH_COLUMNS))),
        np.zeros(parts, dtype=np.int64),
        np.zeros(parts),
        np.zeros(parts),
    )
    nodes = np.array([[0, state.x.shape[0]]])  # one run of all nodes, one of all bars
    bar_runs = np.array([[0, n_bars]])
    radius2 = web.hub_radius * web.hub_radius
    rows = 0
    frames = 0
    status = STATUS_OK
    switches = 0
    local = 0
    for local in range(n_steps + 1):
        step = step0 + local
        t = step * dt
        end = local == n_steps
        if end and not record_end:
            break
        _place_hub_nodes(state.x, state.v, state.hub_xy, state.kind, psi, omega)
        if step % record.snapshot_every == 0 and frames < snapshots.shape[0]:
            snapshots[frames, :, :] = state.x
            frames += 1
        if end:  # the end state: one more force evaluation and kick, on copies
            state, law = _copy_state(state, law)
        x, x_prev, v, kind = state.x, state.x_prev, state.v, state.kind
        torque = evaluate_torque(law.program, law.params, law.memory, omega, t, dt)
        kick_dt = 0.5 * dt if step == 0 else dt  # v_{1/2} = v_0 + Δt/2 a_0 starts the leapfrog
        if parts > 0:
            count, total_torque, inertia, omega, psi = parallel_step(
                web, state, f, layout, work, switched, data, omega, psi, torque, kick_dt, dt
            )
        else:
            count, total_torque, inertia, omega, psi = serial_step(
                web, state, f, nodes, bar_runs, switched, data, omega, psi, torque, kick_dt, dt
            )
        switches += count
        if stuck > 0:  # the last step's sticks, now that the forces after them are known
            dissipated += stick_step_correction(
                state, f, stuck, omega_before, omega_after, total_torque, dt
            )
            stuck = 0
        if step > 0 and count > 0:
            omega, psi = switch_impulses(
                web, state, f, switched, count, data, omega, psi, total_torque, inertia, dt
            )
        if step % record.history_every == 0 and rows < history.shape[0]:  # x_n is now in x_prev
            omega_n, moment, kinetic = momentum_and_energy(
                x_prev, v, f, web.mass, kind, omega, total_torque, inertia, dt
            )
            strain, largest, slack = bar_diagnostics(
                x_prev, web.bars, web.rest_length, web.axial_stiffness
            )
            row = history[rows]
            row[H_TIME] = t
            row[H_OMEGA] = omega_n
            row[H_TORQUE] = torque
            row[H_KINETIC] = kinetic
            row[H_STRAIN] = strain
            row[H_MOMENTUM] = moment
            row[H_IMPULSE] = impulse + (kick_dt - 0.5 * dt) * torque  # trapezoidal ∫M dt to t_n
            row[H_MAX_TENSION] = largest
            row[H_SLACK] = slack
            row[H_TIP_RADIUS] = _tip_radius(x_prev, web.tip_nodes)
            row[H_CONTACT] = _count_contact(kind)
            row[H_SWITCHES] = switches
            row[H_DISSIPATED] = dissipated
            switches = 0
            rows += 1
            total = kinetic + strain
            if (
                not math.isfinite(total)
                or total > record.energy_bound
                or not math.isfinite(omega_n)
            ):
                status = STATUS_DIVERGED
                break
        if end:
            break
        impulse += kick_dt * torque
        if radius2 > 0.0:
            omega_before = omega
            omega, lost, stuck = stick(
                x, v, web.mass, kind, state.hub_xy, state.stuck, state.stuck_velocity,
                inertia, omega, psi, radius2,
            )  # fmt: skip
            omega_after = omega
            dissipated += lost
    hub = Hub(omega, psi, impulse, dissipated, stuck, omega_before, omega_after)
    return status, local, hub, rows, frames
