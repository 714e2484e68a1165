"""The fit and robust commands: JSON output and one-line errors for bad input."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from workbench.cli import app

MK_CASE = """
[case]
name = "mk-demo"
[model]
kind = "hub-coiled"
[parameters]
final_time = 20.0
[law]
name = "mk"
torque_max = 3000.0
"""


@pytest.fixture
def runner():
    return CliRunner()


#: Requirements the spool run meets: its own final rate (0.334 rad/s at full deployment,
#: 78.7 s) and arm tolerances above its final |φ| = 0.0517 rad, |φ̇| = 0.0110 rad/s.
SPOOL_REQUIREMENTS = """
[requirements]
omega_f = 0.334
final_angle_tolerance = 0.06
final_angle_rate_tolerance = 0.02
residual_amplitude = 0.1
"""


def _fit_spool(runner, case):
    args = ["fit", str(case), "--law", "spool", "--mode", "curve", "--json", "--no-store"]
    result = runner.invoke(app, args)
    return result, json.loads(result.stdout.strip().splitlines()[-1])


def test_fit_prints_the_spool_law_fitted_to_its_simulated_run(runner, spool_case):
    """Against the web's defaults (ω_f = 3π/10, |φ(t_f)| ≤ 0.01 rad) the fitted law fails."""
    result, summary = _fit_spool(runner, spool_case)
    assert result.exit_code == 1, result.output
    assert summary["law"] == "spool"
    assert summary["parameters"]["release_time"] == pytest.approx(60.0, rel=1e-3)
    assert summary["fit_error"] < 1e-3
    assert set(summary["validation"]) >= {"omega_min", "hub_reversal", "energy_supplied"}
    verdicts = summary["verdicts"]
    assert summary["status"] == summary["verdict"] == "fail"
    failing = [name for name, item in verdicts.items() if not item["pass"]]
    assert failing == ["final_omega", "final_angle", "final_angle_rate", "residual_oscillation"]
    angle = verdicts["final_angle"]
    assert angle["value"] == pytest.approx(abs(summary["validation"]["final_alpha"]), rel=1e-9)
    assert angle["value"] == pytest.approx(0.0517, abs=1e-4)
    assert angle["margin"] == pytest.approx(0.01 - angle["value"], rel=1e-12)
    assert verdicts["final_omega"]["value"] == pytest.approx(1 - 0.334 / (0.3 * np.pi), abs=1e-3)
    assert "final_angle (value 0.051706 rad" in summary["message"]


def test_fit_exits_0_when_the_case_requirements_are_met(runner, spool_case):
    spool_case.write_text(spool_case.read_text() + SPOOL_REQUIREMENTS)
    result, summary = _fit_spool(runner, spool_case)
    assert result.exit_code == 0, result.output
    assert summary["status"] == "pass"
    assert all(item["pass"] for item in summary["verdicts"].values())
    assert summary["verdicts"]["final_angle"]["margin"] == pytest.approx(0.06 - 0.0517, abs=1e-4)


#: What the 20 s MK-law run meets on every one of its 6 dispersed samples (seed 3): ω_min
#: 0.114–0.150 rad/s, ω(t_f) 0.543–0.597 rad/s, |α(t_f)| ≤ 0.303 rad, |α̇(t_f)| ≤ 0.053 rad/s.
MK_REQUIREMENTS = """
[requirements]
omega_min = 0.1
omega_f = 0.57
final_omega_tolerance = 0.06
final_angle_tolerance = 0.35
final_angle_rate_tolerance = 0.06
"""
#: The 95 % Wilson interval of 0 and 6 successes in 6 runs: z²/(n + z²) and n/(n + z²).
Z2 = 1.959963984540054**2


def _robust(runner, case, *extra):
    args = ["robust", str(case), "--law", "mk", "--samples", "6", "--seed", "3"]
    args += ["--margin-samples", "2", "--workers", "1", "--json", "--no-store", *extra]
    result = runner.invoke(app, args)
    return result, json.loads(result.stdout.strip().splitlines()[-1])


def test_robust_prints_success_rate_interval_and_margins(runner, tmp_path):
    """At t_f = 20 s the arms still swing: no sample meets the web's requirements, exit 1."""
    case = tmp_path / "mk.toml"
    case.write_text(MK_CASE)
    result, summary = _robust(runner, case)
    assert result.exit_code == 1, result.output
    low, high = summary["ci95"]
    assert 0 <= low <= summary["success_rate"] <= high <= 1
    assert len(summary["margins"]["delay"]) == 6 and len(summary["margins"]["scale"]) == 9
    assert summary["parameters"]["torque_max"] == 3000.0
    assert summary["status"] == "fail" and summary["target"] == 0.95
    assert summary["success_rate"] == 0.0 and high == pytest.approx(Z2 / (6 + Z2), rel=1e-9)
    assert summary["criteria"]["final_angle_tolerance"] == 0.01
    assert summary["criteria"]["omega_min"] == pytest.approx(np.pi / 20)
    assert "lower bound 0.000 < target 0.95" in summary["message"]
    success = summary["verdicts"]["success_probability"]
    assert success["pass"] is False and success["limit"] == 0.95
    assert success["margin"] == pytest.approx(low - 0.95, abs=1e-15)


def test_robust_exits_0_when_the_lower_bound_reaches_the_target(runner, tmp_path):
    """Every sample meets MK_REQUIREMENTS; 6 runs bound the rate below by 0.610 ≥ 0.6."""
    case = tmp_path / "mk.toml"
    case.write_text(MK_CASE + MK_REQUIREMENTS)
    result, summary = _robust(runner, case, "--target", "0.6")
    assert result.exit_code == 0, result.output
    assert summary["status"] == "pass" and summary["success_rate"] == 1.0
    assert summary["ci95"][0] == pytest.approx(6 / (6 + Z2), rel=1e-9)
    assert "lower bound 0.610 ≥ target 0.6" in summary["message"]
    success = summary["verdicts"]["success_probability"]
    assert success["pass"] is True and success["value"] == summary["ci95"][0]


@pytest.mark.parametrize(
    ("args", "where"),
    [
        (["fit", "CASE", "--law", "bogus"], "--law: unknown law 'bogus'"),
        (["fit", "CASE", "--law", "mk", "--mode", "sideways"], "--mode"),
        (["robust", "CASE", "--law", "mk", "--samples", "-3"], "--samples"),
        (
            ["robust", "CASE", "--law", "mk", "--set", "torque_max=nan"],
            "torque_max: must be finite",
        ),
        (["robust", "CASE", "--law", "spool"], "hub-coiled"),
        (["fit", "CASE", "--law", "spool"], "runs on the spool-coiled model"),
        (["design", "CASE", "--law", "spool", "--fe", "CASE"], "--fe: the FE web has no spools"),
        (["design", "CASE", "--law", "spool", "--robust", "0.9"], "--robust: the Monte-Carlo"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(runner, tmp_path, args, where):
    case = tmp_path / "mk.toml"
    case.write_text(MK_CASE)
    args = [str(case) if a == "CASE" else a for a in args] + ["--no-store"]
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and where in lines[0]
