"""The decomposition steps (issue 15, item 2): each switches on the effect it names, conserves
H and closes its energy balance."""

import numpy as np
import pytest

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.decomposition import (
    CASES,
    WEB_CABLE_STIFFNESS,
    figure,
    run_step,
    steps,
    table,
)

#: Simulated time of each step in these tests [s]: long enough for the arms to leave the hub,
#: nodes to stick and the law to work (measured: 2-12 s of wall time per step).
T_END = 2.0


def _case(step):
    return load_case(CASES / step.case, settings=step.settings)


def test_steps_switch_on_one_effect_each():
    """(a) has the folded real web's J₀ and station masses (the fe-arms model's own, a second
    route) on stiff chains of its 2.5 m stations; (b) the default web's cable EA; (c) the real
    web with every cable as stiff as the consistency arms; only (d) sticks at the hub radius
    among the consistency steps; the last four are the real web, two of them with contact."""
    cases = [_case(s) for s in steps()]
    consistency, folded, flexible, opening, contact, unstuck, stiff, real, calibrated = cases
    web = real.model()
    web_cable = web.material.axial_stiffness
    arms = consistency.model().material.axial_stiffness
    assert WEB_CABLE_STIFFNESS == pytest.approx(web_cable, rel=1e-12)
    assert flexible.model().material.axial_stiffness == pytest.approx(web_cable, rel=1e-12)
    assert arms > 40 * web_cable
    for case in (opening, stiff):
        model = case.model()
        assert model.material.axial_stiffness == pytest.approx(arms, rel=1e-12)
        assert model.total_inertia() == pytest.approx(web.total_inertia(), rel=1e-12)
    assert flexible.model().rest_length[0] == pytest.approx(45.0507 / 19, rel=1e-4)  # ≤ 2.5 m
    chains, layout = folded.model(), real.folded_web()
    assert chains.total_inertia() == pytest.approx(web.total_inertia(), rel=1e-12)
    assert chains.material.axial_stiffness == pytest.approx(
        consistency.model().material.axial_stiffness, rel=1e-12
    )
    lengths = np.linalg.norm(np.diff(chains.positions[chains.bars], axis=1)[:, 0], axis=1)
    assert np.allclose(lengths, 2.5, rtol=1e-12)
    roots = chains.bars[:: chains.n_bars // 4, 0]
    on_arms = web.mass[layout.arm >= 0].sum() + chains.mass[roots].sum()
    assert chains.mass.sum() == pytest.approx(on_arms, rel=1e-12)
    radii = [case.model().hub_radius for case in (consistency, folded, flexible, contact)]
    assert radii == [0.0, 0.0, 0.0, 6.3]
    assert [case.model().hub_radius for case in (opening, unstuck)] == [0.0, 0.0]
    assert [case.model().hub_radius for case in (stiff, real)] == [6.3, 6.3]
    assert calibrated.model().total_inertia() == web.total_inertia()  # the same FE web
    assert calibrated.physics.parameters.pattern.startswith("fe-calibrated:")


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    """Every step run and stored for ``T_END`` through ``workbench fe`` (one store)."""
    db = f"sqlite:///{tmp_path_factory.mktemp('store') / 'runs.db'}"
    return [run_step(step, db, T_END) for step in steps()]


@pytest.mark.slow
@pytest.mark.parametrize("number", range(9))
def test_each_step_keeps_angular_momentum_and_energy(rows, number):
    """H to 1e-6 of H₀ (the stored summary) and E − E₀ = W − D to 0.1 % of E₀ (the stored
    history, :mod:`workbench.spinweb.fe.energy`); sticking only removes energy, and the switch
    impulses keep up with the switch errors (the debt stays below 1 % of E₀)."""
    row = rows[number]
    assert row.summary["fe_status"] == "ok"
    assert row.summary["angular_momentum_error"] < 1e-6
    assert row.energy.error < 1e-3
    assert row.energy.dissipated > -1e-3 * row.energy.initial_energy
    assert row.energy.largest_debt < 1e-2 * row.energy.initial_energy  # no spurious energy
    # workbench fe's own figures, from the history in memory, equal those of the stored one
    assert row.summary["energy_error"] == pytest.approx(row.energy.error, rel=1e-9)
    assert row.summary["largest_debt"] == pytest.approx(row.energy.largest_debt, rel=1e-9)
    assert float(row.history.t.iloc[-1]) > T_END - 0.05  # the last history row


@pytest.mark.slow
def test_table_and_figure_have_every_step(rows):
    frame = table(rows)
    assert list(frame.step) == [s.label for s in steps()]
    assert frame.angular_momentum_error.iloc[0] == rows[0].summary["angular_momentum_error"]
    assert frame.analytical_switch_time.iloc[0] == pytest.approx(10.7445, abs=1e-3)
    assert len(figure(rows).data) == len(rows) + 1  # the FE runs, two analytical models


@pytest.mark.slow
def test_sticking_loses_what_the_loop_counts(rows):
    """Step (d): the nodes that stick take energy (D, summed by the loop at each stick), and with
    it the balance closes to 1e-4 of the largest E over the stored run."""
    energy = rows[4].energy
    assert energy.dissipated > 1.0  # J
    assert energy.error < 1e-4
