"""Sweeps on a real Dask LocalCluster: completion, lost workers, reruns, time limits, warm
starts, and one-line errors for an unreachable scheduler."""

import math
from pathlib import Path

import pytest
from batch_helpers import ROOT, TWENTY_POINTS, write_sweep
from killer import KillWorkerOnce
from sqlalchemy import text

from workbench.batch import load_sweep, run_sweep, sweep_runs
from workbench.errors import InputError
from workbench.spinweb.case import load_case
from workbench.store import open_store


def _runs_per_key(store) -> dict[str, int]:
    with store.engine.connect() as connection:
        rows = connection.execute(text("SELECT key, count(*) FROM runs GROUP BY key")).all()
    return dict(rows)


def test_a_20_point_sweep_completes_and_a_rerun_computes_nothing(tmp_path, store_url, two_workers):
    sweep = load_sweep(write_sweep(tmp_path, "twenty", TWENTY_POINTS))
    store = open_store(store_url)
    report = run_sweep(sweep, store, client=two_workers, show_progress=False)
    assert report.status == "ok" and report.computed == 20 and report.reused == 0
    assert set(report.statuses.values()) == {"ok"}
    assert _runs_per_key(store) == {p.key: 1 for p in sweep.points}
    for point in sweep.points[::7]:  # each stored run equals the same case simulated here
        stored = store.load(report.run_ids[point.index])
        direct = load_case(point.case).run()
        assert stored.metrics["omega_final"] == direct.omega[-1]
        assert stored.trajectories["simulation"].t.iloc[-1] == point.values["simulation.t_end"]
        assert stored.payload["sweep"]["values"] == point.values
    again = run_sweep(sweep, store, client=None, show_progress=False)  # no cluster needed
    assert again.computed == 0 and again.reused == 20 and again.run_ids == report.run_ids
    assert store.count() == 20
    assert list(sweep_runs(sweep, store).run_id) == [report.run_ids[p.index] for p in sweep.points]


def test_a_sweep_whose_task_kills_its_worker_still_stores_every_point_once(
    tmp_path, store_url, two_workers
):
    sweep = load_sweep(write_sweep(tmp_path, "killed", TWENTY_POINTS.replace("num = 5", "num = 3")))
    marker = tmp_path / "killed-once"
    store = open_store(store_url)
    two_workers.register_plugin(KillWorkerOnce("killed-4-", str(marker)))
    try:
        report = run_sweep(sweep, store, client=two_workers, show_progress=False)
    finally:
        two_workers.unregister_worker_plugin(KillWorkerOnce.name)
    assert marker.exists()  # the worker running point 4 was killed (and restarted by its nanny)
    assert report.status == "ok" and report.computed == 12
    assert _runs_per_key(store) == {p.key: 1 for p in sweep.points}
    assert all(store.load(run_id).status == "ok" for run_id in report.run_ids.values())


def test_points_over_the_time_limit_are_stored_as_timeouts_and_rerun(tmp_path, store_url,
                                                                    two_workers):  # fmt: skip
    body = """
command = "fe"
time_limit = 0.5
[[axis]]
parameter = "fe.t_end"
values = [50.0]
"""
    fe_case = ROOT / "problems" / "cases" / "fe-arms.toml"
    sweep = load_sweep(write_sweep(tmp_path, "slow", body, case=fe_case))
    store = open_store(store_url)
    report = run_sweep(sweep, store, client=two_workers, show_progress=False)
    assert report.status == "incomplete" and set(report.statuses.values()) == {"timeout"}
    record = store.load(report.run_ids[0])
    assert record.message == "stopped at the 0.5 s time limit" and record.timings["worker"] >= 0.5
    again = run_sweep(sweep, store, client=two_workers, show_progress=False)
    assert again.computed == 1 and again.reused == 0  # timeouts are not finished results


def test_solve_points_warm_start_from_their_neighbour(tmp_path, store_url, two_workers):
    body = """
command = "solve"
[options]
mesh_tol = 1e-8
[[axis]]
parameter = "constants.g"
values = [9.80665, 4.0, 1.0]
"""
    case = ROOT / "problems" / "benchmarks" / "brachistochrone.toml"
    sweep = load_sweep(write_sweep(tmp_path, "g", body, case=case))
    store = open_store(store_url)
    report = run_sweep(sweep, store, client=two_workers, show_progress=False)
    assert report.status == "ok", report.message
    records = [store.load(report.run_ids[p.index]) for p in sweep.points]
    assert records[0].parent is None
    assert [r.parent for r in records[1:]] == [report.run_ids[0], report.run_ids[1]]
    # REFERENCES §4: t_f = 1.8016031225 s at g = 9.80665; the descent time scales as 1/sqrt(g)
    assert math.isclose(records[0].metrics["objective"], 1.8016031225, rel_tol=1e-8)
    for point, record in zip(sweep.points, records, strict=True):
        expected = 1.8016031225 * math.sqrt(9.80665 / point.values["constants.g"])
        assert math.isclose(record.metrics["objective"], expected, rel_tol=1e-7)


def test_an_unreachable_scheduler_is_one_line_and_stores_nothing(tmp_path, store_url):
    sweep = load_sweep(write_sweep(tmp_path, "far", TWENTY_POINTS))
    store = open_store(store_url)
    with pytest.raises(InputError, match="cannot reach the scheduler") as error:
        run_sweep(sweep, store, scheduler="tcp://127.0.0.1:9", show_progress=False)
    assert "\n" not in str(error.value) and str(error.value).startswith("--scheduler tcp://")
    assert store.count() == 0
    assert Path(store_url.removeprefix("sqlite:///")).exists()
