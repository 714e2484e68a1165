"""The commands store their runs: run ids, reuse by key, --force, --no-store, runs and show,
batch from the command line, and one-line errors for stores and schedulers that cannot be used."""

import json
from pathlib import Path

from typer.testing import CliRunner

from workbench.cli import app
from workbench.spinweb.case import load_case
from workbench.store import open_store

ROOT = Path(__file__).resolve().parents[2]
MK = str(ROOT / "problems" / "cases" / "web-mk.toml")
runner = CliRunner()


def _simulate(*args):
    result = runner.invoke(app, ["simulate", MK, "--t-end", "20", "--json", *args])
    return result, (json.loads(result.stdout) if result.exit_code == 0 else None)


def test_simulate_stores_its_run_and_reuses_it_for_the_same_key(store_url):
    first, summary = _simulate("--db", store_url)
    assert first.exit_code == 0, first.output
    run_id = summary["run_id"]
    assert f"run id: {run_id}" in first.stderr
    stored = open_store(store_url).load(run_id)
    reference = load_case(MK, settings={"simulation.t_end": 20.0}).run()
    assert stored.metrics["omega_final"] == reference.omega[-1] == summary["omega_final"]
    assert stored.case["simulation"]["t_end"] == 20.0 and stored.kind == "simulate"
    assert len(stored.trajectories["simulation"]) == len(reference.t)
    second, again = _simulate("--db", store_url)
    assert again == summary and "stored result reused" in second.stderr
    forced, recomputed = _simulate("--db", store_url, "--force")
    assert recomputed["run_id"] != run_id and recomputed["omega_final"] == summary["omega_final"]
    other, changed = _simulate("--db", store_url, "--set", "torque_max=2500")
    assert changed["run_id"] not in (run_id, recomputed["run_id"])
    skipped, unstored = _simulate("--db", store_url, "--no-store")
    assert unstored["run_id"] is None and open_store(store_url).count() == 3


def test_runs_lists_and_show_prints_a_stored_run(store_url, tmp_path):
    _, summary = _simulate("--db", store_url)
    listed = runner.invoke(app, ["runs", "--db", store_url, "--kind", "simulate", "--json"])
    assert listed.exit_code == 0, listed.output
    rows = json.loads(listed.stdout)
    assert [row["run_id"] for row in rows] == [summary["run_id"]]
    assert rows[0]["omega_final"] == summary["omega_final"] and rows[0]["case_name"] == "web-mk"
    none = runner.invoke(app, ["runs", "--db", store_url, "--kind", "solve", "--json"])
    assert json.loads(none.stdout) == []
    shown = runner.invoke(
        app,
        ["show", summary["run_id"][:8], "--db", store_url, "--json", "--csv-dir", str(tmp_path)],
    )
    assert shown.exit_code == 0, shown.output
    record = json.loads(shown.stdout)
    assert record["metrics"]["torque_peak"] == summary["torque_peak"]
    assert record["payload"]["summary"]["events"] == summary["events"]
    assert (tmp_path / "simulation.csv").read_text().startswith("t,omega,alpha")
    table = runner.invoke(app, ["show", summary["run_id"], "--db", store_url])
    assert "omega_final" in table.stdout and summary["run_id"] in table.stdout
    missing = runner.invoke(app, ["show", "0000000000", "--db", store_url])
    assert missing.exit_code == 2 and "no such run" in missing.stderr


def test_a_store_that_cannot_be_opened_is_one_line_before_anything_runs():
    url = "postgresql+psycopg://nobody@127.0.0.1:1/none"
    for args in (["simulate", MK, "--db", url], ["runs", "--db", url]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and "cannot open the database" in lines[0]


def test_batch_command_runs_a_sweep_and_names_an_unreachable_scheduler(tmp_path, store_url):
    sweep = tmp_path / "small.toml"
    sweep.write_text(
        f'command = "simulate"\ncase = "{MK}"\n[[axis]]\nparameter = "simulation.t_end"\n'
        "values = [5.0, 10.0]\n"
    )
    far = runner.invoke(
        app, ["batch", str(sweep), "--db", store_url, "--scheduler", "tcp://127.0.0.1:9"]
    )
    assert far.exit_code == 2 and "cannot reach the scheduler" in far.stderr
    assert len(far.stderr.strip().splitlines()) == 1
    done = runner.invoke(app, ["batch", str(sweep), "--db", store_url, "--workers", "1", "--json",
                               "--quiet"])  # fmt: skip
    assert done.exit_code == 0, done.output
    points = json.loads(done.stdout)
    assert [p["status"] for p in points] == ["ok", "ok"]
    store = open_store(store_url)
    assert store.load(points[1]["run_id"]).metrics["t_end"] == 10.0
    rerun = runner.invoke(app, ["batch", str(sweep), "--db", store_url, "--json", "--quiet"])
    assert [p["status"] for p in json.loads(rerun.stdout)] == ["stored", "stored"]
    assert store.count() == 2
