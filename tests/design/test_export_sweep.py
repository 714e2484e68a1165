"""``workbench export --sweep``: the table of a fit sweep's stored points."""

import pytest
from typer.testing import CliRunner

from workbench.batch.sweep import load_sweep
from workbench.cli import app
from workbench.jobs.launch import launch
from workbench.spinweb.design.table import read_table

SWEEP = """
command = "fit"
case = "spool.toml"
[options]
law = "spool"
mode = "curve"
[[axis]]
parameter = "law.torque_max"
values = [400.0, 600.0]
"""


def export_sweep(sweep_file, out, db):
    return CliRunner().invoke(
        app,
        ["export", "--format", "csv", "--out", str(out), "--sweep", str(sweep_file), "--db", db],
    )


def test_export_of_a_fit_sweep_has_one_row_per_stored_point(tmp_path, spool_case):
    sweep_file = tmp_path / "fits.toml"
    sweep_file.write_text(SWEEP)
    db = f"sqlite:///{tmp_path / 'store.db'}"
    sweep = load_sweep(sweep_file)
    for point in sweep.points:  # stored as `workbench batch` would (same run keys)
        launch("fit", point.case, sweep.options, db=db)
    launch("fit", spool_case, {"law": "spool", "mode": "curve"}, db=db)  # not in the sweep
    out = tmp_path / "laws.csv"
    result = export_sweep(sweep_file, out, db)
    assert result.exit_code == 0, result.output
    table = read_table(out)
    # Each point's simulated reference used its own M̂: the curve fit recovers it.
    assert sorted(table["torque_max"]) == pytest.approx([400.0, 600.0], rel=1e-3)
    # Both fail the web's default requirements and are exported marked as failing: a spool
    # run ends far from ω_f = 3π/10 rad/s (final_omega margin below -0.01 · 0.6).
    assert list(table["verdict"]) == ["fail", "fail"]
    assert all("final_omega" in failing.split(";") for failing in table["failing"])
    assert (table["margin_final_omega"] < -0.006).all()
    assert (table["margin_omega_min"] > 0).all()


def test_export_of_a_sweep_that_is_not_a_fit_sweep_is_one_line(tmp_path, spool_case):
    sweep_file = tmp_path / "sims.toml"
    sweep_file.write_text(
        SWEEP.replace('command = "fit"', 'command = "simulate"').replace(
            '[options]\nlaw = "spool"\nmode = "curve"\n', ""
        )
    )
    result = export_sweep(sweep_file, tmp_path / "x.csv", f"sqlite:///{tmp_path / 's.db'}")
    assert result.exit_code == 2
    assert "has no fitted laws" in result.output
