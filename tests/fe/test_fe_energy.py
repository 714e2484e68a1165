"""The energy balance of an FE run (workbench/spinweb/fe/energy.py) on a small chain."""

import pytest
from fe_chains import NO_TORQUE, chain_model

from workbench.spinweb.fe.energy import energy_balance
from workbench.spinweb.fe.simulate import simulate, time_step


def test_a_free_spinning_chain_keeps_its_energy_to_second_order():
    """A prestrained chain spinning with its hub, no torque and no contact: W = 0, D = 0, and
    E(t) = E(0) up to the scheme's error, which falls at least 4-fold when Δt is halved
    (measured: 3.0e-6, 5.9e-8 and 7.2e-9 at Δt, Δt/2, Δt/4; its bars go slack and taut)."""
    model = chain_model(1.0, 11.0, 10, tip_mass=1.0, omega0=1.0, hub_inertia=100.0, prestrain=1e-4)
    dt = time_step(model)
    errors = []
    for refine in (1, 2):
        result = simulate(model, NO_TORQUE, 2.0, history_every=10 * refine, dt=dt / refine)
        balance = energy_balance(result.history)
        assert balance.torque_work == 0.0
        assert balance.dissipated == 0.0
        # the loop's discrete kinetic energy ½ m v₋½·v½ at t = 0, O(Δt) from ½ m v₀²
        assert balance.initial_energy == pytest.approx(model.initial_energy(), rel=1e-6)
        errors.append(balance.error)
    assert errors[0] < 1e-5
    assert errors[1] < errors[0] / 4
