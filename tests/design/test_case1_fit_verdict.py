"""The closed-loop MK power-law fitted to the web case 1 optimum fails its requirements."""

import math
from pathlib import Path

import pytest

from workbench.jobs.registry import run_job

CASE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "web-case1.toml"


@pytest.mark.slow
def test_closed_loop_mk_power_fit_of_case_1_fails_omega_min_and_final_omega():
    """It dips to ω = 0.149 < ω_min = π/20 rad/s and ends at ω(200 s) = 0.852 vs ω_f = 0.3π."""
    record = run_job("fit", CASE, {"law": "mk-power"})
    assert record.status == "fail" and record.payload["verdict"] == "fail"
    verdicts = record.payload["verdicts"]
    failing = [name for name, item in verdicts.items() if not item["pass"]]
    assert failing == ["omega_min", "final_omega"]
    assert verdicts["omega_min"]["value"] == pytest.approx(0.149, abs=1e-3)
    assert verdicts["omega_min"]["limit"] == pytest.approx(math.pi / 20)
    assert record.metrics["margin_omega_min"] == pytest.approx(0.149 - math.pi / 20, abs=1e-3)
    final_omega = 0.3 * math.pi * (1 - verdicts["final_omega"]["value"])
    assert final_omega == pytest.approx(0.852, abs=1e-3)
    assert final_omega == pytest.approx(
        record.metrics["final_omega_error"] + record.trajectories["optimal"]["omega"].iloc[-1],
        rel=1e-9,
    )
    assert f"omega_min (value {verdicts['omega_min']['value']:.6g} rad/s" in record.message
