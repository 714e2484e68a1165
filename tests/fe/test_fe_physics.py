"""Physics of the FE loop against analytic references (issue 6 tests 2–5)."""

import math

import numpy as np
import pytest
from fe_chains import NO_TORQUE, chain_model, coiled_web

from workbench.spinweb.fe.elements import bar_forces
from workbench.spinweb.fe.kernel import Web
from workbench.spinweb.fe.simulate import simulate
from workbench.spinweb.fe.torque_codes import OP_CONSTANT, CompiledLaw


def test_no_compression_bar_carries_no_force():
    """Eq. 3.65: a shortened bar gives zero nodal force; a stretched one gives EA ε."""
    model = chain_model(0.0, 1.0, 1, fix_first=False)
    ea = model.material.axial_stiffness
    web, every_bar = Web.of(model), np.array([[0, 1]])
    f = np.zeros((2, 3))
    taut, switched = np.zeros(1, dtype=bool), np.zeros(1, dtype=np.int64)
    for strain, expected in [(-0.01, 0.0), (-0.5, 0.0), (0.002, 0.002 * ea), (-0.01, 0.0)]:
        x = np.array([[0.0, 0.0, 0.0], [1.0 + strain, 0.0, 0.0]])
        was_taut = taut[0]
        count = bar_forces(web, x, np.zeros((2, 3)), f, taut, every_bar, 0, 2, switched)
        assert f[0, 0] == pytest.approx(expected, rel=1e-12, abs=0.0)
        assert f[1, 0] == pytest.approx(-expected, rel=1e-12, abs=0.0)
        assert taut[0] == (strain > 0) and count == int(taut[0] != was_taut)


def test_compressed_bar_lets_nodes_pass_unhindered():
    """Two nodes closing on each other through a slack bar keep their velocities exactly."""
    model = chain_model(0.0, 1.0, 1, fix_first=False)
    v = np.array([[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]])
    model = type(model)(**{**model.__dict__, "velocities": v})
    result = simulate(model, NO_TORQUE, 1.0e-3, history_every=1)
    assert np.array_equal(result.final_velocities, v)
    assert result.history.max_tension.max() == 0.0
    assert result.history.slack_fraction.min() == 1.0


def test_wave_speed_matches_sqrt_e_over_rho():
    """Fixed–fixed pre-tensioned bar: the fundamental period gives c = 2 L f within 2%."""
    length, n = 10.0, 40
    model = chain_model(0.0, length, n, fix_last=True, prestrain=1e-3)
    rest = np.arange(n + 1) * length / n
    x = model.positions.copy()
    amplitude = 0.1 * 1e-3 * length / math.pi  # keeps every bar in tension
    x[:, 0] += amplitude * np.sin(math.pi * rest / length)
    model = type(model)(**{**model.__dict__, "positions": x})
    c = model.material.wave_speed
    period = 2 * length / c
    result = simulate(model, NO_TORQUE, 0.8 * period, snapshot_every=1, max_snapshots=10**6)
    # midpoint displacement about the uniformly stretched state
    u = result.snapshots[:, n // 2, 0].astype(float) - (1.0 + 1e-3) * length / 2
    times = result.snapshot_times
    k = np.flatnonzero((u[:-1] > 0) & (u[1:] <= 0))[0]
    quarter = times[k] + (times[k + 1] - times[k]) * u[k] / (u[k] - u[k + 1])
    measured = 2 * length / (4 * quarter)
    assert measured == pytest.approx(c, rel=0.02)
    assert result.history.slack_fraction.max() == 0.0


def test_spinning_radial_chain_tension():
    """T(ρ) = m_tip ω² R + ρ_ca A ω² (R² − ρ²)/2 within 1% after the start-up transient."""
    omega, tip_mass, root, tip = 1.0, 1.0, 1.0, 11.0
    model = chain_model(root, tip, 10, tip_mass=tip_mass, omega0=omega, damping_beta=1e-4)
    result = simulate(model, NO_TORQUE, 1.0)
    assert result.status == "ok"
    x = result.final_positions
    d = np.linalg.norm(np.diff(x, axis=0), axis=1)
    tension = model.material.axial_stiffness * (d - model.rest_length) / model.rest_length
    radius_tip = np.hypot(x[-1, 0], x[-1, 1])
    rho = 0.5 * (np.hypot(x[:-1, 0], x[:-1, 1]) + np.hypot(x[1:, 0], x[1:, 1]))
    mu = model.material.mass_per_length()
    analytic = tip_mass * omega**2 * radius_tip + mu * omega**2 * (radius_tip**2 - rho**2) / 2
    assert np.max(np.abs(tension / analytic - 1.0)) < 0.01


@pytest.mark.parametrize("contact", [True, False])
def test_undamped_web_keeps_energy_and_angular_momentum(contact):
    """M = 0, no damping, Δt = 0.9 L/c: over 2 s of the coiled web (thousands of slack–taut
    switches, cables hitting and sticking to the hub) the energy never rises by more than 0.1%
    above any earlier value (inelastic contact may only remove it) and H is constant to 1e-6.

    Without the switch impulses of the kernel this run gains +0.45% (contact) and +0.69% (no
    contact) over its running minimum, growing to +3% and +9% by 5 s.
    """
    model = coiled_web(contact=contact)
    result = simulate(model, NO_TORQUE, 2.0, history_every=20)
    h = result.history
    assert result.status == "ok"
    assert h.switches.sum() > 10 * model.n_bars  # the lightly loaded cables do switch
    assert (h.contact_nodes.max() > 0) == contact  # contact really happened
    energy = (h.kinetic_energy + h.strain_energy).to_numpy()
    rise = energy - np.minimum.accumulate(energy)
    assert rise.max() < 1e-3 * energy[0]
    assert energy[0] == pytest.approx(model.initial_energy(), rel=1e-9)
    drift = np.abs(h.angular_momentum - h.angular_momentum.iloc[0]).max()
    assert drift / h.angular_momentum.iloc[0] < 1e-6
    assert h.angular_momentum.iloc[0] == pytest.approx(model.initial_angular_momentum(), rel=1e-12)


def test_torque_impulse_balances_angular_momentum():
    """With a constant torque, H(t) − H(0) = ∫ M dt to 1e-6."""
    model = coiled_web()
    torque = 200.0
    law = CompiledLaw.from_ops("constant", [(OP_CONSTANT, (torque,))])
    result = simulate(model, law, 1.5, history_every=20)
    h = result.history
    gain = h.angular_momentum - h.angular_momentum.iloc[0]
    expected = torque * h.t.iloc[-1]  # rows hold H and ∫M dt at t_n
    assert h.torque_impulse.iloc[-1] == pytest.approx(expected, rel=1e-12)
    assert np.abs(gain - h.torque_impulse).max() / h.angular_momentum.iloc[0] < 1e-6
    assert gain.iloc[-1] > 0.05 * h.angular_momentum.iloc[0]  # the torque is not negligible


def test_numba_loop_equals_numpy_step_through_contact():
    """The compiled loop and the independent numpy step give the same trajectory, with contact.

    A spinning chain thrown at the hub: its inner nodes hit the surface and stick within the
    compared span (short: the slack–taut switching amplifies round-off differences quickly).
    """
    from workbench.spinweb.fe.kernel import CONTACT, FREE
    from workbench.spinweb.fe.numpy_step import new_state, numpy_step

    model = chain_model(6.4, 9.4, 12, tip_mass=0.5, fix_first=False, omega0=1.0,
                        hub_inertia=2000.0, prestrain=1e-4)  # fmt: skip
    v = model.velocities.copy()
    v[:, 0] -= 8.0  # towards the hub
    model = type(model)(**{**model.__dict__, "velocities": v, "hub_radius": 6.3})
    result = simulate(model, NO_TORQUE, 0.03, history_every=10)
    dt, steps = result.dt, result.steps
    state = new_state(model)
    for step in range(steps):
        numpy_step(state, model, 0.0, dt, step)
    assert np.count_nonzero(result.final_kind == CONTACT) >= 1  # contact happened
    assert np.array_equal(state["kind"], result.final_kind)
    free = result.final_kind == FREE
    assert np.abs(state["x"][free] - result.final_positions[free]).max() < 1e-9
    assert state["omega"] == pytest.approx(result.history.omega.iloc[-1], rel=1e-12)
    h = result.history
    assert np.abs(h.angular_momentum - h.angular_momentum.iloc[0]).max() < 1e-9 * abs(
        h.angular_momentum.iloc[0]
    )


def test_unstable_step_is_reported_as_diverged():
    """Δt above the Courant limit 2L/c: the run stops with status "diverged" and its step."""
    model = chain_model(0.0, 10.0, 10, fix_last=True, prestrain=1e-3)
    x = model.positions.copy()
    x[5, 1] += 1e-4  # seed the unstable modes
    model = type(model)(**{**model.__dict__, "positions": x})
    dt = 3.0 * 1.0 / model.material.wave_speed
    result = simulate(model, NO_TORQUE, 2000 * dt, dt=dt, history_every=1)
    assert result.status == "diverged"
    assert 0 < result.steps < 2000
    assert f"step {result.steps}" in result.message
