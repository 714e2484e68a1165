"""Curve fit (mode a) and closed-loop fit (mode b) against trajectories of known laws."""

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.spinweb.case import load_case
from workbench.spinweb.design.closed_loop import ClosedLoopOptions, fit_closed_loop
from workbench.spinweb.design.curve_fit import fit_curve, trapezoid_weights
from workbench.spinweb.design.families import family
from workbench.spinweb.design.least_squares import minimise
from workbench.spinweb.design.pipeline import fit_law, nominal_reference
from workbench.spinweb.design.reference import from_simulation, spool_rates
from workbench.spinweb.parameters import WebParameters


def _worst_error(parameters, truth):
    return max(abs(parameters[name] / value - 1) for name, value in truth.items())


def test_curve_fit_recovers_the_known_mk_power_law(power_reference, truth):
    fit = fit_curve(family("mk-power"), power_reference)
    assert fit.status == "ok"
    assert _worst_error(fit.parameters, truth) < 1e-3
    assert fit.fit_error < 1e-6  # the law reproduces its own torque samples


def test_closed_loop_fit_recovers_the_law_from_a_perturbed_start(power_reference, truth):
    start = [1.2 * truth["torque_max"], 0.8 * truth["exponent"]]
    fit = fit_closed_loop(family("mk-power"), power_reference, start)
    assert _worst_error(fit.parameters, truth) < 1e-3
    assert fit.cost <= fit.start_cost
    # the profile is a minimum: both ±1 % neighbours cost more
    for profile in fit.sensitivity.values():
        assert min(profile["cost_minus"], profile["cost_plus"]) > fit.cost


def test_pipeline_closed_loop_mode_recovers_both_parameters(power_reference, truth):
    outcome = fit_law(power_reference, "mk-power", "closed-loop")
    assert _worst_error(outcome.final.parameters, truth) < 1e-3
    assert outcome.validation.metrics["omega_rms_error"] < 1e-6


def test_closed_loop_fit_is_never_worse_than_its_start(power_reference):
    """A law that cannot follow the trajectory (MK-law to an MK power-law run), capped."""
    mk = family("mk")
    curve = fit_curve(mk, power_reference)
    options = ClosedLoopOptions(max_evaluations=3, samples=50)
    fit = fit_closed_loop(mk, power_reference, list(curve.parameters.values()), options)
    assert fit.cost <= fit.start_cost
    assert fit.fit_error == pytest.approx(fit.cost**0.5)


def test_minimise_returns_the_best_point_it_evaluated():
    """Rosenbrock residuals, one iteration: the result is the best evaluated point."""
    seen = []

    def residuals(theta):
        r = np.array([10 * (theta[1] - theta[0] ** 2), 1 - theta[0]])
        seen.append(float(r @ r))
        return r

    found = minimise(residuals, [-1.2, 1.0], [-5, -5], [5, 5], max_evaluations=1)
    assert found.start_cost == pytest.approx(24.2)
    assert found.cost == min(seen) <= found.start_cost
    assert found.evaluations == len(seen)


def test_curve_fit_of_the_mk_law_equals_linear_least_squares(power_reference):
    """M = M̂ d with d = 1 − ω/ω₀ is linear in M̂: M̂ = Σ w d M* / Σ w d²."""
    omega_0 = power_reference.parameters.omega_0
    d = 1 - power_reference.omega / omega_0
    w = trapezoid_weights(power_reference.t)
    expected = np.sum(w * d * power_reference.torque) / np.sum(w * d * d)
    fit = fit_curve(family("mk"), power_reference)
    assert fit.parameters["torque_max"] == pytest.approx(expected, rel=1e-8)


def test_curve_fit_recovers_a_modified_mk_law(web_parameters):
    law = family("mk-modified").law_for([2500.0, 0.9], web_parameters)
    reference = nominal_reference(law, web_parameters)
    fit = fit_curve(family("mk-modified"), reference)
    assert fit.parameters["torque_max"] == pytest.approx(2500.0, rel=1e-6)
    assert fit.parameters["omega_f"] == pytest.approx(0.9, rel=1e-6)


def test_spool_law_fitted_to_a_simulated_spool_run():
    truth = {"torque_max": 500.0, "release_time": 60.0, "ramp_time": 5.0}
    case = load_case(
        {
            "model": {"kind": "spool-coiled"},
            "law": {"name": "spool-hedgepeth", **truth, "slow_rate": 0.3, "fast_rate": 1.5},
            "simulation": {"t_end": 400.0},
        }
    )
    rates = {"slow_rate": 0.3, "fast_rate": 1.5, "rate_gain": 1.0}
    reference = from_simulation(case.run(), WebParameters(), "spool", rates)
    fit = fit_curve(family("spool"), reference)
    for name, value in truth.items():
        assert fit.parameters[name] == pytest.approx(value, rel=1e-3)
    with pytest.raises(InputError, match="hub-coiled"):
        fit_law(reference, "mk", "curve")


def test_bad_inputs_are_one_line_input_errors(power_reference):
    with pytest.raises(InputError, match="unknown law 'bogus'") as error:
        family("bogus")
    assert "\n" not in str(error.value)
    with pytest.raises(InputError, match="parameters.exponent: must be finite"):
        family("mk-power").build([3000.0, float("nan")], power_reference)
    with pytest.raises(InputError, match="--mode"):
        fit_law(power_reference, "mk", "sideways")


def test_spool_rates_read_off_a_pay_out():
    """L = 1 + 0.5 t to t = 60 s, then 2 m/s to L = 61 m: half the travel (31 m) at 60 s."""
    t = np.linspace(0.0, 75.0, 751)
    length = np.where(t <= 60, 1 + 0.5 * t, 31 + 2.0 * (t - 60))
    rates = spool_rates(t, length, np.gradient(length, t))
    assert rates["slow_rate"] == pytest.approx(0.5, rel=1e-9)
    assert rates["fast_rate"] == pytest.approx(2.0, rel=1e-9)
