"""The decomposition steps (issue 15, item 2): each switches on the effect it names."""

import pytest

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.decomposition import (
    CASES,
    WEB_CABLE_STIFFNESS,
    Step,
    figure,
    run_step,
    steps,
    table,
)


def _model(step):
    return load_case(CASES / step.case, settings=step.settings).model()


def test_steps_switch_on_one_effect_each():
    """Flexible arms get the default web's cable EA (the fe-arms model's own, a second route);
    only the contact step sticks at the hub radius; the last step is the real web."""
    consistency, flexible, contact, real = steps()
    web_cable = _model(real).material.axial_stiffness
    assert WEB_CABLE_STIFFNESS == pytest.approx(web_cable, rel=1e-12)
    assert _model(flexible).material.axial_stiffness == pytest.approx(web_cable, rel=1e-12)
    assert _model(consistency).material.axial_stiffness > 40 * web_cable
    assert _model(flexible).rest_length[0] == pytest.approx(45.0507 / 19, rel=1e-4)  # ≤ 2.5 m
    radii = [_model(step).hub_radius for step in (consistency, flexible, contact)]
    assert radii == [0.0, 0.0, 6.3]
    assert real.case == "fe-arms.toml" and real.settings == {}


def test_a_step_keeps_angular_momentum_and_fills_the_table_and_figure():
    """The flexible-arms step over its first 12 s: H to 1e-6; one table row, two curves."""
    flexible = steps()[1]
    row = run_step(Step(flexible.label, flexible.case, {**flexible.settings, "fe.t_end": 12.0}))
    assert row.angular_momentum_error < 1e-6
    frame = table([row])
    assert frame.max_omega_difference.iloc[0] == row.comparison.max_omega_difference
    assert frame.analytical_switch_time.iloc[0] == pytest.approx(10.7445, abs=1e-3)
    assert len(figure([row]).data) == 2
