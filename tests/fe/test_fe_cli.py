"""``workbench fe`` end to end on a small web: JSON figures, case overrides, bad input."""

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from workbench.cli import app

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
SMALL = ["--set", "parameters.side_length=30", "--t-end", "1.0"]


def test_fe_json_reports_the_run(tmp_path):
    frames = tmp_path / "web.html"
    result = CliRunner().invoke(
        app, ["fe", str(CASES / "fe-arms.toml"), *SMALL, "--json", "--frames", str(frames)]
    )
    assert result.exit_code == 1, result.output  # 1 s is far from a deployment: it fails
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    for key in ("status", "steps", "dt", "wall_seconds", "element_updates_per_second",
                "omega_min", "omega_final", "torque_peak", "angular_momentum_error",
                "max_tension"):  # fmt: skip
        assert key in summary
    assert summary["fe_status"] == "ok" and summary["status"] == "fail"
    omega_f = 0.3 * math.pi  # rad/s, fe-arms.toml
    shortfall = summary["verdicts"]["final_omega"]
    assert not shortfall["pass"]
    assert shortfall["value"] == pytest.approx(abs(summary["omega_final"] / omega_f - 1), rel=1e-9)
    assert shortfall["value"] == pytest.approx(0.1426, abs=1e-4)
    # judged up to the FE run's own end, not the web's t_f = 200 s
    assert summary["verdicts"]["reaches_final_time"]["pass"]
    assert summary["unmeasured"] == ["final_angle", "final_angle_rate", "residual_oscillation"]
    assert summary["verdicts"]["final_angle"]["measured"] is False
    assert "not measured on the fe: final_angle" in summary["message"]
    c = (180e9 / 1540.0) ** 0.5
    assert summary["dt"] == 0.9 * 2.5 / c  # Δt = 0.9 L/c: the case files run undamped
    assert summary["steps"] * summary["dt"] >= 1.0
    assert summary["angular_momentum_error"] < 1e-6
    assert frames.stat().st_size > 10_000


def test_fe_law_option_switches_the_law():
    result = CliRunner().invoke(app, ["fe", str(CASES / "fe-arms.toml"), *SMALL, "--law", "none",
                                      "--json"])  # fmt: skip
    assert result.exit_code == 1, result.output  # unpowered for 1 s: ω is far from ω_f
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["torque_peak"] == 0.0
    assert summary["status"] == "fail" and not summary["verdicts"]["final_omega"]["pass"]


def test_fe_meets_requirements_it_states_and_exits_0():
    """The same 1 s run judged against ω_f = 1.08 rad/s (it ends at 1.0769 rad/s)."""
    args = ["fe", str(CASES / "fe-arms.toml"), *SMALL, "--set", "requirements.omega_f=1.08"]
    result = CliRunner().invoke(app, [*args, "--json", "--no-store"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["status"] == "pass"
    margin = summary["verdicts"]["final_omega"]["margin"]
    assert margin == pytest.approx(0.01 - abs(summary["omega_final"] / 1.08 - 1), rel=1e-9)
    assert summary["omega_final"] == pytest.approx(1.0769, abs=1e-4)


def test_fe_bad_key_is_one_line_input_error():
    result = CliRunner().invoke(app, ["fe", str(CASES / "fe-yoyo.toml"), "--set", "fe.mesh=3"])
    assert result.exit_code == 2
    assert "[fe].mesh" in result.output


def test_fe_compare_json_reports_the_analytical_figures(tmp_path):
    """``--compare FILE --json`` on the consistency case's first 14 s: the analytical switch time
    and final ω are the analytical model's own (run here directly), the FE switch time is where
    the FE tip first reaches the analytical tip radius √(r² + L_max²) at the switch."""
    from workbench.spinweb.case import load_case

    figure = tmp_path / "compare.html"
    case = CASES / "fe-consistency.toml"
    args = ["fe", str(case), "--t-end", "14", "--compare", str(figure), "--json", "--no-store"]
    result = CliRunner().invoke(app, args)
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    analytical = load_case(case).physics.run()
    frame = analytical.to_dataframe()
    assert summary["analytical_switch_time"] == pytest.approx(analytical.straight_time, rel=1e-12)
    at_end = float(frame.omega[frame.t <= 14.0 + 1e-9].iloc[-1])
    assert summary["analytical_omega_final"] == pytest.approx(at_end, rel=1e-3)
    assert 0 < summary["fe_switch_time"] < 14.0
    assert 0 < summary["analytical_max_omega_difference"] < 1
    # the star web's gap (0.24 ω₀) is far outside the 2 % agreement
    assert summary["analytical_agreement"] == "differ"
    assert summary["comparison"].startswith("differ")
    assert figure.stat().st_size > 10_000
