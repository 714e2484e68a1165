"""The main job's summary (``workbench demo``) and FE table mark failing laws with reasons."""

import math

import pytest
from rich.console import Console

from workbench.commands.demo import summary_table
from workbench.jobs.registry import run_job
from workbench.main_job import FE_CASE, MainJobResult, fe_case_with_law, fe_table
from workbench.spinweb.design.pipeline import fit_law, fit_record
from workbench.store import RunRecord


@pytest.fixture(scope="module")
def result(power_reference):
    """The known MK power-law fitted (curve) to its own closed loop on the case-1 web, and
    0.2 s of the FE web under it (a coarse 10 m mesh)."""
    outcome = fit_law(power_reference, "mk-power", "curve")
    fit = fit_record(outcome, {"case": {"name": "synthetic"}}, {"law": "mk-power"}, {})
    case = fe_case_with_law(fit)
    case["fe"] = {**case["fe"], "t_end": 0.2, "mesh_width": 10.0, "history_every": 10}
    fe = run_job("fe", case, {}, source=str(FE_CASE))
    solve = RunRecord("solve", "synthetic", {}, {}, "optimal", "")
    return MainJobResult(solve, [fit], [fe])


def _row(result) -> str:
    console = Console(width=400, record=True)
    console.print(summary_table(result))
    return next(line for line in console.export_text().splitlines() if "mk-power" in line)


def test_a_failing_law_is_printed_as_failing_with_its_requirements(result):
    """It dips to 0.122 < ω_min = π/20 rad/s and ends 27 % off ω_f: FAIL, never "ok"."""
    fit = result.laws[0]
    assert fit.status == "fail"
    assert fit.metrics["margin_omega_min"] == pytest.approx(-0.0349, abs=1e-4)
    row = _row(result)
    assert "FAIL" in row and "omega_min, final_omega" in row
    assert "0.1222" in row  # ω_min [rad/s]


def test_the_fe_verdict_is_in_the_summary_and_the_fe_table(result):
    """0.2 s of FE web from ω₀ = 0.4π rad/s ends far above ω_f = 0.3π rad/s."""
    fe = result.fe_runs[0]
    assert fe.status == "fail" and fe.payload["summary"]["status"] == "ok"
    shortfall = fe.payload["verdicts"]["final_omega"]["value"]
    assert shortfall == pytest.approx(fe.metrics["omega_final"] / (0.3 * math.pi) - 1)
    assert shortfall > 0.2
    assert "FAIL (final_omega)" in _row(result)
    row = fe_table(result).iloc[0]
    assert (row["status"], row["verdict"], row["failing"]) == ("fail", "fail", "final_omega")
