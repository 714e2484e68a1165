"""The fit and robust commands: JSON output and one-line errors for bad input."""

import json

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


def test_fit_prints_the_spool_law_fitted_to_its_simulated_run(runner, spool_case):
    result = runner.invoke(
        app, ["fit", str(spool_case), "--law", "spool", "--mode", "curve", "--json", "--no-store"]
    )
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["law"] == "spool"
    assert summary["parameters"]["release_time"] == pytest.approx(60.0, rel=1e-3)
    assert summary["fit_error"] < 1e-3
    assert set(summary["validation"]) >= {"omega_min", "hub_reversal", "energy_supplied"}


def test_robust_prints_success_rate_interval_and_margins(runner, tmp_path):
    case = tmp_path / "mk.toml"
    case.write_text(MK_CASE)
    args = ["robust", str(case), "--law", "mk", "--samples", "6", "--seed", "3"]
    args += ["--margin-samples", "2", "--workers", "1", "--json", "--no-store"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    low, high = summary["ci95"]
    assert 0 <= low <= summary["success_rate"] <= high <= 1
    assert len(summary["margins"]["delay"]) == 6 and len(summary["margins"]["scale"]) == 9
    assert summary["parameters"]["torque_max"] == 3000.0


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
