"""Laws designed to the requirements of web cases 1 and 2, re-simulated independently."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from workbench.cli import app
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.case import load_case
from workbench.spinweb.design.designer import DesignOptions, design_law
from workbench.spinweb.design.families import family
from workbench.spinweb.design.pipeline import reference_from_case
from workbench.spinweb.fe.claims import LAWS
from workbench.spinweb.models import HUB_COILED, SPOOL_COILED, hub_coiled_initial_state
from workbench.spinweb.requirements import case_requirements, evaluate, trajectory_of_simulation
from workbench.spinweb.spool_locked import continue_locked
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def optimum():
    """name -> (case dict, optimal reference) for web cases 1 and 2 (each solved once)."""
    cases = {}
    for name in ("web-case1", "web-case2"):
        data = read_toml(CASES / f"{name}.toml")
        cases[name] = data, reference_from_case(data, name)
    return cases


@pytest.fixture(scope="module")
def designs(optimum):
    """(case, law) -> design for effort, for both MK-type families on both cases."""
    out = {}
    for name, (data, reference) in optimum.items():
        for law in ("mk-power", "mk-modified"):
            out[name, law] = design_law(reference, law, case_requirements(data))
    return out


@pytest.mark.parametrize("name", ["web-case1", "web-case2"])
@pytest.mark.parametrize("law", ["mk-power", "mk-modified"])
def test_a_designed_law_meets_every_requirement_in_an_independent_event_simulation(
    optimum, designs, name, law
):
    data, reference = optimum[name]
    design = designs[name, law]
    assert design.status == "pass", design.message
    p = reference.parameters
    built = family(law).law_for(list(design.parameters.values()), p)
    x0, regime = hub_coiled_initial_state(p)
    options = SimulationOptions(t_end=p.final_time, rtol=1e-10, atol=1e-10, max_step=0.1)
    run = simulate(HUB_COILED, p.constants(), built, x0, regime, options)
    verdicts = evaluate(trajectory_of_simulation(run), case_requirements(data))
    assert verdicts.passed, verdicts.message
    # least effort puts the law on a limit: some requirement is met with under 2 % to spare
    relative = [
        item.margin / abs(item.limit) for item in verdicts.items if item.measured and item.limit
    ]
    assert min(relative) < 0.02


@pytest.mark.parametrize("law", ["mk-power", "mk-modified"])
def test_the_fe_claims_run_the_case_1_designs(designs, law):
    """The FE claims (workbench/spinweb/fe/claims.py, issue 15 item 5) carry these designs,
    rounded to six figures."""
    settings = LAWS[law]
    for name, value in designs["web-case1", law].parameters.items():
        assert settings[f"law.{name}"] == pytest.approx(value, rel=1e-5)


def test_closeness_is_bought_by_the_requirements(optimum, designs):
    """Thesis Fig. 4.6: how close can the power law come to the optimal torque history?

    With the requirements met, ω_min and the final rate are both active, so the two parameters
    sit at one vertex and the closeness design is the effort design; without the requirements
    the power law comes much closer to M*(t), and then fails ω_min and ω_f."""
    data, reference = optimum["web-case1"]
    effort = designs["web-case1", "mk-power"]
    options = DesignOptions(objective="closeness")
    closest = design_law(reference, "mk-power", case_requirements(data), options)
    assert closest.status == "pass", closest.message
    assert closest.closeness <= effort.closeness * (1 + 1e-3)
    assert closest.effort_ratio >= effort.effort_ratio * (1 - 1e-3)
    free = design_law(
        reference,
        "mk-power",
        case_requirements(data),
        DesignOptions(objective="closeness", enforce_requirements=False),
    )
    assert free.closeness < 0.6 * closest.closeness
    assert free.status == "fail"
    assert {"omega_min", "final_omega"} <= {item.name for item in free.verdicts.failing}


def test_an_unreachable_requirement_set_fails_and_names_the_binding_requirement(optimum):
    """The MK-law drives ω towards ω₀ (Eq. 4.1): it cannot end within 1 % of ω_f < ω₀."""
    data, reference = optimum["web-case1"]
    result = design_law(reference, "mk", case_requirements(data))
    assert result.status == "fail"
    assert [b.requirement for b in result.bindings] == ["final_omega"]
    binding = result.bindings[0]
    assert binding.together > 0.1 and binding.alone > 0.1  # ω(t_f) > 10 % off, whatever M̂
    assert result.verdicts["final_omega"].value == pytest.approx(binding.together + 0.01, rel=0.05)


def test_design_command_exits_1_on_fail_with_the_binding_in_json(tmp_path):
    db = f"sqlite:///{tmp_path / 'runs.db'}"
    runner = CliRunner()
    case = str(CASES / "web-case1.toml")
    failed = runner.invoke(app, ["design", case, "--law", "mk", "--json", "--db", db])
    assert failed.exit_code == 1, failed.output
    summary = json.loads(failed.stdout.splitlines()[-1])
    assert summary["status"] == "fail"
    assert summary["bindings"][0]["requirement"] == "final_omega"
    assert summary["verdicts"]["final_omega"]["pass"] is False
    passed = runner.invoke(app, ["design", case, "--law", "mk-modified", "--json", "--db", db])
    assert passed.exit_code == 0, passed.output
    summary = json.loads(passed.stdout.splitlines()[-1])
    assert summary["status"] == "pass"
    assert all(v["pass"] for v in summary["verdicts"].values() if v["measured"])
    assert math.isfinite(summary["effort_ratio"]) and summary["effort_ratio"] > 1
    assert np.isclose(summary["parameters"]["omega_f"], 0.9425 * 0.99, rtol=2e-3)


def test_the_fe_correction_ends_with_an_fe_run_that_passes(optimum, designs):
    """The modified MK-law designed on the analytical model ends about 9 % low on the FE web
    (fe-arms.toml, run to t_f = 200 s); rounds of two candidates about the root of the line
    fitted to the (analytical, FE) final rates move its set point until the FE web ends within
    1 % of ω_f (measured: 0.861; 0.927, 0.894; 0.960, 0.968; 0.919, 0.960; 0.964, 0.944 rad/s:
    the FE final rate scatters about its trend)."""
    from workbench.spinweb.design.fe_correction import correct_on_fe

    _, reference = optimum["web-case1"]
    design = designs["web-case1", "mk-modified"]
    correction = correct_on_fe(design, reference, CASES / "fe-arms.toml")
    first, last = correction.runs[0], correction.runs[-1]
    assert not first.verdicts.passed
    assert first.omega_final < 0.95 * reference.parameters.omega_f
    assert correction.passed, correction.message
    assert abs(last.omega_final / reference.parameters.omega_f - 1) <= 0.01
    assert correction.corrected.parameters["omega_f"] > design.parameters["omega_f"]
    assert correction.summary()["analytical_parameters"] == design.parameters


#: Requirements a spool-hedgepeth schedule can meet (paying out at 0.3 then 1.5 m/s): the case's
#: ω_min, ω_f ± 1 % and t_f = 200 s, with the arm tolerances of the locked arms' free swing.
SPOOL_REQUIREMENTS = """
[requirements]
final_angle_tolerance = 0.06
final_angle_rate_tolerance = 0.08
residual_amplitude = 0.1
"""


def test_the_spool_law_designed_by_the_command_meets_its_requirements_when_re_simulated(
    spool_case,
):
    """``design --law spool`` on a spool physics case (its run is the reference); least effort
    puts ω(t_f) on the band's lower edge, 0.99 ω_f.  Measured: M̂ = 531.0 N m, t_r = 145.80 s,
    t_ramp = 1.73 s."""
    path = spool_case
    path.write_text(path.read_text() + SPOOL_REQUIREMENTS)
    args = ["design", str(path), "--law", "spool", "--json", "--no-store"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.splitlines()[-1])
    assert summary["status"] == "pass" and summary["law"] == "spool"
    data = read_toml(path)
    data["law"] = {"name": "spool-hedgepeth", **summary["fixed"], **summary["parameters"]}
    case = load_case(data)
    x0, regime = case.initial_state()
    options = SimulationOptions(t_end=200.0, rtol=1e-10, atol=1e-10, max_step=0.02)
    constants = case.parameters.constants()
    spool = simulate(SPOOL_COILED, constants, case.law, x0, regime, options)
    run = continue_locked(spool, case.law, constants, options)
    req = case_requirements(data)
    verdicts = evaluate(trajectory_of_simulation(run), req)
    assert verdicts.passed, verdicts.message
    assert verdicts["deployed"].value < 200.0
    assert run.omega[-1] == pytest.approx(0.99 * req.omega_f, rel=1e-3)
