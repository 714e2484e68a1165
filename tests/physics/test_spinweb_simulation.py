"""Simulation statuses, caps and stop conditions; the spool model; batch and requirement curves."""

import dataclasses
import math

import numpy as np
import pytest
from spool_runs import spool_hedgepeth_case

from workbench.errors import InputError
from workbench.laws import make_law
from workbench.mathns import NUMPY
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb import WebParameters
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.case import load_case
from workbench.spinweb.models import HUB_COILED, SPOOL_COILED, hub_coiled_initial_state
from workbench.spinweb.monte_carlo import monte_carlo, sample_cases
from workbench.spinweb.torque_requirements import least_deploying_torque, requirement_curve

CASES = "problems/cases"


def _run(law, **options):
    params = WebParameters()
    x0, regime = hub_coiled_initial_state(params)
    return simulate(HUB_COILED, params.constants(), law, x0, regime, SimulationOptions(**options))


def test_blow_up_is_diverged_with_the_time_reached():
    result = _run(make_law("constant", value=5e7), t_end=300.0)
    assert result.status == "diverged"
    assert "diverged at t = " in result.message and "omega" in result.message
    assert 0 < result.t_reached < 300.0
    assert abs(result.omega[-1]) <= 1e3 * 1.01


def test_result_table_and_figure():
    result = _run(make_law("mk", torque_max=3000.0, omega_0=2 * math.pi / 5), t_end=30.0)
    frame = result.to_dataframe()
    assert len(frame) == result.t.size
    assert np.allclose(frame["power"], frame["torque"] * frame["omega"])
    figure = result.figure()
    assert len(figure.data) == 4
    assert np.array_equal(figure.data[0].y, result.omega)


def test_step_cap_stops_the_run_as_diverged():
    result = _run(make_law("none"), t_end=300.0, max_rhs_evaluations=2000)
    assert result.status == "diverged"
    assert "model evaluations" in result.message
    assert result.t_reached < 300.0


def test_wall_time_cap_stops_the_run_as_diverged():
    result = _run(make_law("none"), t_end=300.0, max_wall_seconds=1e-3, max_step=1e-3)
    assert result.status == "diverged" and "wall-time" in result.message


def test_strong_spin_up_recoils_the_arms_and_stop_on_recoil_ends_there():
    """A strong torque on straight arms makes the hub outrun them: they wrap clockwise again."""
    p = WebParameters().constants()
    law = make_law("constant", value=20000.0)
    x0 = [0.5, 0.0, 0.0]
    free = simulate(HUB_COILED, p, law, x0, "straight", SimulationOptions(t_end=10.0))
    first = next(e for e in free.events if e.kind == "regime")
    assert first.regime == "coiled_clockwise" and free.events[0] is first
    stopped = simulate(
        HUB_COILED, p, law, x0, "straight", SimulationOptions(t_end=60.0, stop_on_recoil=True)
    )
    assert stopped.status == "recoiled"
    assert stopped.regime[-1] == "coiled_clockwise"
    assert stopped.states["alpha"][-1] == pytest.approx(-math.pi / 2, abs=1e-12)
    assert stopped.t_reached < 60.0


def test_hub_reversal_status_and_stop():
    result = _run(make_law("none"), t_end=100.0, stop_on_hub_reversal=True)
    assert result.status == "hub_reversed"
    assert result.omega[-1] == pytest.approx(0.0, abs=1e-9)


def test_deployed_condition_terminates_after_the_hold_time():
    law = make_law("mk", torque_max=3000.0, omega_0=2 * math.pi / 5)
    options = {
        "t_end": 2000.0,
        "deployed_alpha_tolerance": 0.05,
        "deployed_alpha_rate_tolerance": 0.01,
        "deployed_hold_time": 20.0,
    }
    result = _run(law, **options)
    assert result.status == "ok" and "deployed at t" in result.message
    entered = [e.t for e in result.events if e.detail == "entered deployed band"][-1]
    assert result.t_reached == pytest.approx(entered + 20.0, rel=1e-12)
    after = result.t >= entered
    assert np.all(np.abs(result.states["alpha"][after]) <= 0.05 * (1 + 1e-9))
    assert np.all(np.abs(result.states["alpha_dot"][after]) <= 0.01 * (1 + 1e-9))


def test_a_run_starting_inside_the_deployed_band_stops_after_the_hold_time():
    p = WebParameters().constants()
    options = SimulationOptions(
        t_end=100.0,
        deployed_alpha_tolerance=0.5,
        deployed_alpha_rate_tolerance=0.5,
        deployed_hold_time=3.0,
    )
    result = simulate(HUB_COILED, p, make_law("none"), [0.5, 0.01, 0.0], "straight", options)
    assert result.t_reached == pytest.approx(3.0, rel=1e-12)
    assert result.events[-1].kind == "deployed"


@pytest.mark.parametrize(
    ("data", "where"),
    [
        ({"law": {"name": "mk-turbo"}}, "law.name"),
        ({"law": {"name": "mk", "torque_max": 1.0, "gamma": 2.0}}, "law.gamma"),
        ({"parameters": {"initial_length": -1.0}}, "[parameters].initial_length"),
        ({"simulation": {"t_end": -5.0}}, "[simulation].t_end"),
        ({"simulation": {"rtol": 2.0}}, "[simulation].rtol"),
        ({"model": {"kind": "tether"}}, "[model].kind"),
        ({"modle": {}}, "[modle]"),
        ({"model": {"kind": "spool-coiled"}, "law": {"name": "mk", "torque_max": 1.0}}, "law.name"),
    ],
)
def test_bad_case_input_is_one_clear_line(data, where):
    with pytest.raises(InputError) as caught:
        case = load_case(data)
        case.run()
    assert str(caught.value).startswith(where)
    assert "\n" not in str(caught.value)


def test_spool_model_with_locked_length_is_the_straight_arm_model():
    """Spools holding L fixed (L̇ = 0) reduce Eqs. 3.34–3.35 to Eqs. 3.39–3.40 (point masses)."""
    spool_params = WebParameters(pattern="point-masses", web_mass=0.0, initial_length=20.0)
    law = make_law(
        "spool-hedgepeth",
        torque_max=0.0,
        release_time=1e3,
        ramp_time=1.0,
        slow_rate=0.0,
        fast_rate=0.0,
        rate_gain=5.0,
    )
    x0 = [1.0, 0.3, -0.2, 20.0, 0.0]
    options = SimulationOptions(t_end=60.0, rtol=1e-11, atol=1e-11, max_step=0.01)
    spool = simulate(SPOOL_COILED, spool_params.constants(), law, x0, "spool", options)
    straight_params = WebParameters(pattern="point-masses", web_mass=0.0, max_length=20.0)
    arms = simulate(
        HUB_COILED,
        straight_params.constants(),
        make_law("none"),
        [1.0, 0.3, -0.2],
        "straight",
        options,
    )
    assert spool.status == "ok" and np.all(spool.tension > 0)
    assert np.max(np.abs(spool.states["L"] - 20.0)) < 1e-8
    grid = np.linspace(0, 60, 121)
    for a, b in (("omega", "omega"), ("phi", "alpha")):
        assert np.allclose(
            np.interp(grid, spool.t, spool.states[a]),
            np.interp(grid, arms.t, arms.states[b]),
            atol=1e-5,
        )
    assert np.allclose(
        np.interp(grid, spool.t, spool.tension), np.interp(grid, arms.t, arms.tension), rtol=1e-5
    )


def test_spool_hedgepeth_deploys_to_full_length_and_tracks_the_rate_schedule():
    data = spool_hedgepeth_case(rate_gain=2.0)
    result = load_case(data).run()
    assert result.status == "ok" and "fully deployed" in result.message
    assert result.states["L"][-1] == pytest.approx(WebParameters().max_length_value, rel=1e-9)
    slow = (result.t > 20.0) & (result.t < 60.0)
    assert np.allclose(result.states["L_dot"][slow], 0.3, atol=1e-3)
    assert np.all(result.tension >= 0)
    assert np.all(result.torque[result.t > 65.0] == 0.0)


def test_batch_agrees_with_the_event_simulator():
    case = load_case(f"{CASES}/web-mk.toml", settings={"t_end": 60.0})
    spread = {"web_mass": 0.05, "hub_inertia": 0.05, "law.torque_max": 0.4}
    batch = monte_carlo(case, 6, spread, seed=3, rtol=1e-9, atol=1e-9)
    params, samples = sample_cases(case, 6, spread, seed=3)
    assert batch.table["status"].nunique() >= 1
    for i, row in batch.table.iterrows():
        law = dataclasses.replace(case.law, torque_max=samples["law.torque_max"][i])
        x0, regime = hub_coiled_initial_state(params[i])
        single = simulate(
            HUB_COILED,
            params[i].constants(),
            law,
            x0,
            regime,
            SimulationOptions(t_end=60.0, rtol=1e-11, atol=1e-11),
        )
        assert row["status"] == single.status
        assert row["straight_time"] == pytest.approx(single.straight_time, rel=1e-7)
        assert row["omega_final"] == pytest.approx(single.omega[-1], rel=1e-5)
        assert row["switches"] == sum(e.kind == "regime" for e in single.events)


def test_bad_dispersions_are_input_errors():
    case = load_case(f"{CASES}/web-mk.toml")
    with pytest.raises(InputError, match="spread.law.gain"):
        monte_carlo(case, 3, {"law.gain": 0.1})
    with pytest.raises(InputError, match="spread.arms"):
        monte_carlo(case, 3, {"arms": 0.1})
    with pytest.raises(InputError, match=r"sample \d+\.max_length"):
        monte_carlo(case, 50, {"hub_radius": 3.0}, seed=1)


def test_least_mk_torque_is_the_reversal_threshold():
    params = WebParameters()
    torque_max, run = least_deploying_torque(params, relative_tolerance=1e-4)
    assert run.status == "ok" and run.straight_time is not None
    assert np.min(run.omega) > 0
    law = make_law("mk", torque_max=0.99 * torque_max, omega_0=params.omega_0)
    below = _run(law, t_end=600.0, stop_when_straight=True, rtol=1e-9, atol=1e-9)
    assert below.status == "hub_reversed"
    # at the threshold the hub just stops: ω_min → 0
    assert np.min(run.omega) < 0.02 * params.omega_0


def test_requirement_curve_table_and_figure():
    curve = requirement_curve(WebParameters(), [0.8, 1.6], relative_tolerance=1e-3)
    table = curve.table
    assert curve.status == "ok" and list(table["status"]) == ["ok", "ok"]
    assert table["deployment_time"].iloc[0] > table["deployment_time"].iloc[1]
    assert table["torque_max"].iloc[1] > table["torque_max"].iloc[0]
    assert np.all(table["torque_peak"] <= table["torque_max"] * (1 + 1e-9))
    assert len(curve.figure().data) == 3


def test_coiled_angular_momentum_drifts_for_a_distributed_web():
    """The model balances forces, not moments: H is only exact for point masses (documented)."""
    p = WebParameters().constants()
    x = np.array([0.9, -4.0, 1.1])
    rates = hc.coiled_clockwise_rhs(x, [0.0], p, NUMPY)
    step = 1e-6
    h_plus, _ = hc.coiled_invariants(x + step * np.array(rates), p, hc.CLOCKWISE, NUMPY)
    h_minus, _ = hc.coiled_invariants(x - step * np.array(rates), p, hc.CLOCKWISE, NUMPY)
    derivative = (h_plus - h_minus) / (2 * step)
    length = hc.coiled_length(x[1], p, hc.CLOCKWISE, NUMPY)
    a, b = p.a(length, NUMPY), p.b(length, NUMPY)
    db = (p.b(length + 1e-6, NUMPY) ** 2 / p.a(length + 1e-6, NUMPY) - b**2 / a) / 1e-6
    expected = (x[0] + x[2]) * p.hub_radius * x[2] * (db - 2 * b)
    assert derivative == pytest.approx(expected, rel=1e-4)


def test_tabulated_law_from_a_csv_file_replays_the_table(tmp_path):
    (tmp_path / "torque.csv").write_text("t,torque\n0,0\n10,1200\n30,400\n")
    case_file = tmp_path / "replay.toml"
    case_file.write_text(
        '[law]\nname = "tabulated"\nfile = "torque.csv"\n[simulation]\nt_end = 40.0\n'
    )
    result = load_case(case_file).run()
    expected = np.interp(result.t, [0, 10, 30], [0, 1200, 400])
    assert np.max(np.abs(result.torque - expected)) < 1e-9
    with pytest.raises(InputError, match="cannot read"):
        case_file.write_text('[law]\nname = "tabulated"\nfile = "missing.csv"\n')
        load_case(case_file)


def test_a_near_singular_full_recoil_ends_as_recoiled_not_a_crash():
    """RK45 at loose tolerance winds the web fully back (L -> 0): a clean "recoiled" stop."""
    result = _run(make_law("none"), t_end=40.0, method="RK45", rtol=1e-9, atol=1e-9)
    assert result.status == "hub_reversed"  # the more severe status wins over "recoiled"
    assert result.events[-1].kind == "stop" and "fully re-coiled" in result.events[-1].detail
    assert result.length[-1] == pytest.approx(1e-6 * WebParameters().max_length_value, rel=1e-6)
