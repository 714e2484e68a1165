"""Validation metrics against conservation laws and known behaviour of the model."""

import numpy as np
import pytest

from workbench.laws import make_law
from workbench.spinweb.design.families import family
from workbench.spinweb.design.figures import law_comparison_figure
from workbench.spinweb.design.validation import TORQUE_END_SHARE, validate
from workbench.spinweb.requirements import RequirementsSection, resolve


def test_a_law_validated_against_its_own_trajectory(power_reference, truth):
    law = family("mk-power").law_for(list(truth.values()), power_reference.parameters)
    report = validate(law, power_reference)
    metrics = report.metrics
    assert metrics["hub_reversal"] == 0.0
    assert metrics["omega_rms_error"] < 1e-6
    assert metrics["torque_squared_ratio"] == pytest.approx(1.0, rel=1e-4)
    assert metrics["omega_min"] == pytest.approx(power_reference.omega.min(), rel=1e-4)
    # ∫ M ω dt by the trapezoid on the samples vs the simulator's integrated torque work
    run = report.run
    keep = np.concatenate([[True], np.diff(run.t) > 0])
    work = np.interp(power_reference.final_time, run.t[keep], run.torque_work[keep])
    assert metrics["energy_supplied"] == pytest.approx(work, rel=1e-3)


def test_the_known_law_fails_the_case_1_requirements_and_passes_its_own(power_reference, truth):
    """M̂ = 3 kN m, γ = 1.5 dips below ω_min = π/20 and ends 27 % off ω_f = 3π/10 at 200 s."""
    parameters = power_reference.parameters
    law = family("mk-power").law_for(list(truth.values()), parameters)
    report = validate(law, power_reference)
    assert report.status == "fail"
    assert [item.name for item in report.verdicts.failing] == ["omega_min", "final_omega"]
    dip = report.verdicts["omega_min"]
    assert dip.value == pytest.approx(power_reference.omega.min(), rel=1e-4)
    assert dip.limit == pytest.approx(np.pi / 20) and dip.margin == pytest.approx(-0.0349, abs=1e-4)
    end = power_reference.omega[-1]
    off = report.verdicts["final_omega"].value
    assert off == pytest.approx(abs(end - 0.3 * np.pi) / (0.3 * np.pi), rel=1e-6)
    assert off == pytest.approx(0.2715, abs=1e-4)
    assert "omega_min (value 0.12216" in report.message
    # the same run against requirements it meets: ω ≥ 0.12 rad/s, ω_f its own final rate
    own = resolve(RequirementsSection(omega_min=0.12, omega_f=float(end)), parameters)
    passed = validate(law, power_reference, own)
    assert passed.status == "pass" and passed.verdicts.failing == []
    assert passed.verdicts["omega_min"].margin == pytest.approx(dip.value - 0.12, rel=1e-9)


def test_too_weak_an_mk_law_reverses_the_hub(power_reference):
    law = make_law("mk", torque_max=500.0, omega_0=power_reference.parameters.omega_0)
    report = validate(law, power_reference)
    metrics = report.metrics
    assert metrics["hub_reversal"] == 1.0 and metrics["omega_min"] < 0
    assert report.status == "fail"
    assert report.message.startswith("the simulation ended hub_reversed")
    assert report.verdicts["hub_reversal"].value == pytest.approx(metrics["omega_min"], rel=1e-9)


def test_torque_switched_off_early_leaves_an_undamped_arm_oscillation(power_reference):
    """M = 3 kN m until t = 12 s (arms just straight, still swinging), then none."""
    law = make_law("tabulated", times=[0.0, 12.0, 12.5], torques=[3000.0, 3000.0, 0.0])
    metrics = validate(law, power_reference).metrics
    # |M| falls through TORQUE_END_SHARE of its 3 kN m peak at 12.5 - 0.5 * share s; the run's
    # output samples find it to their spacing (about 0.01 s here)
    crossing = 12.5 - 0.5 * TORQUE_END_SHARE
    assert metrics["torque_end_time"] == pytest.approx(crossing, abs=0.01)
    assert metrics["residual_alpha_amplitude"] > 0.05
    assert metrics["residual_decays"] == 0.0  # no damping: a harmonic oscillator


def test_figure_shows_the_optimum_and_each_law_side_by_side(power_reference):
    law = make_law("mk", torque_max=3000.0, omega_0=power_reference.parameters.omega_0)
    run = validate(law, power_reference).run
    fig = law_comparison_figure(power_reference, {"mk": run})
    names = [trace.name for trace in fig.data]
    assert names.count("mk") == 4 and len(fig.data) == 8  # M(t), ω(t), α(t), M(ω) each
    torque_trace = fig.data[4]
    assert np.array_equal(torque_trace.y, run.torque)
