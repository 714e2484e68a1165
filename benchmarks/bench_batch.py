"""Batch and store benchmark (issue 7).

1. Trajectory storage, Parquet blob against rows: save + load time and bytes per run, for a
   simulate record and a larger (solve-sized) record, in SQLite files side by side.
2. A 40-point simulate sweep (MK-law web, deployment time × M̂) on a LocalCluster with 1 and with
   2 workers: wall time, speed-up (target ≥ 1.7 on 2 cores), and the per-task overhead of the
   store and the scheduler (target < 20 ms): the sweep's wall time with 1 worker minus the job
   time measured inside the job processes, per point; also a store.save alone, a no-op task
   round trip alone, and the client's CPU time per point.

Clusters are started and warmed (job processes started, job modules imported) before timing;
each timed sweep recomputes every point (``force``); the fastest of ``--repeats`` sweeps counts.
Run: ``.venv/bin/python benchmarks/bench_batch.py [--points 40] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from sqlalchemy import create_engine, text

from workbench.batch import load_sweep, run_sweep
from workbench.batch.tasks import warm_up
from workbench.jobs import run_job
from workbench.store import open_store

ROOT = Path(__file__).resolve().parents[1]
MK_CASE = ROOT / "problems" / "cases" / "web-mk.toml"


def _sweep_file(folder: Path, points: int) -> Path:
    torques = max(points // 4, 1)
    path = folder / "bench.toml"
    path.write_text(
        f'name = "bench"\ncommand = "simulate"\ncase = "{MK_CASE}"\n'
        '[[axis]]\nparameter = "simulation.t_end"\nvalues = [120.0, 150.0, 180.0, 200.0]\n'
        f'[[axis]]\nparameter = "law.torque_max"\nstart = 2000.0\nstop = 6000.0\nnum = {torques}\n'
    )
    return path


def _rows_store(path: Path):
    engine = create_engine(f"sqlite:///{path}")
    with engine.begin() as connection:
        connection.execute(text("PRAGMA journal_mode = WAL"))
        connection.execute(
            text(
                "CREATE TABLE IF NOT EXISTS trajectory_values (run_id TEXT, name TEXT, "
                "row INTEGER, column TEXT, value REAL, PRIMARY KEY (run_id, name, row, column))"
            )
        )
    return engine


def _rows_save(engine, run_id: str, frames: dict[str, pd.DataFrame]) -> None:
    with engine.begin() as connection:
        for name, frame in frames.items():
            numeric = frame.select_dtypes("number")
            long = numeric.reset_index(names="row").melt(id_vars="row", var_name="column")
            rows = [
                {"run_id": run_id, "name": name, "row": int(r), "column": c, "value": float(v)}
                for r, c, v in long.itertuples(index=False)
            ]
            connection.execute(
                text(
                    "INSERT INTO trajectory_values VALUES (:run_id, :name, :row, :column, :value)"
                ),
                rows,
            )


def _rows_load(engine, run_id: str) -> dict[str, pd.DataFrame]:
    with engine.connect() as connection:
        rows = connection.execute(
            text("SELECT name, row, column, value FROM trajectory_values WHERE run_id = :r"),
            {"r": run_id},
        ).all()
    table = pd.DataFrame(rows, columns=["name", "row", "column", "value"])
    return {
        name: group.pivot(index="row", columns="column", values="value")
        for name, group in table.groupby("name")
    }


def trajectory_storage(folder: Path, repeats: int = 10) -> None:
    record = run_job("simulate", MK_CASE, {})
    large = record.__class__(**{**vars(record)})
    rng = np.random.default_rng(0)
    large.trajectories = {
        f"phase{k}": pd.DataFrame(rng.random((1400, 10)), columns=[f"c{i}" for i in range(10)])
        for k in range(2)
    }
    print("trajectory storage (SQLite, WAL, synchronous=FULL), mean of", repeats, "runs:")
    for label, item in (("simulate record", record), ("2 × 1400 × 10 floats", large)):
        rows_n = sum(len(f) for f in item.trajectories.values())
        blob_store = open_store(f"sqlite:///{folder / f'blob-{rows_n}.db'}")
        rows_engine = _rows_store(folder / f"rows-{rows_n}.db")
        blob_save, blob_load, rows_save, rows_load = [], [], [], []
        for k in range(repeats):
            item.run_id = item.key = None
            start = time.perf_counter()
            run_id = blob_store.save(item)
            blob_save.append(time.perf_counter() - start)
            start = time.perf_counter()
            blob_store.load(run_id)
            blob_load.append(time.perf_counter() - start)
            start = time.perf_counter()
            _rows_save(rows_engine, f"r{k}", item.trajectories)
            rows_save.append(time.perf_counter() - start)
            start = time.perf_counter()
            _rows_load(rows_engine, f"r{k}")
            rows_load.append(time.perf_counter() - start)
        blob_store.close()
        rows_engine.dispose()
        size = {kind: sum(p.stat().st_size for p in folder.glob(f"{kind}-{rows_n}.db*"))
                for kind in ("blob", "rows")}  # fmt: skip
        ms = statistics.mean
        print(
            f"  {label} ({rows_n} rows): Parquet blob save {ms(blob_save) * 1e3:.1f} ms (whole "
            f"run), load {ms(blob_load) * 1e3:.1f} ms, {size['blob'] / repeats / 1e3:.0f} kB/run; "
            f"rows save {ms(rows_save) * 1e3:.1f} ms (trajectories only), load "
            f"{ms(rows_load) * 1e3:.1f} ms, {size['rows'] / repeats / 1e3:.0f} kB/run; "
            f"rows/blob save {ms(rows_save) / ms(blob_save):.1f}×, "
            f"load {ms(rows_load) / ms(blob_load):.1f}×"
        )


def _noop(x):
    return x


def sweep_on(workers: int, sweep, folder: Path, repeats: int) -> dict:
    from distributed import Client, LocalCluster, as_completed

    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.CRITICAL,
    )  # fmt: skip
    with cluster, Client(cluster) as client:
        client.run(warm_up)
        scratch = open_store(f"sqlite:///{folder / f'warm-{workers}.db'}")
        run_sweep(sweep, scratch, client=client, show_progress=False)  # import the job modules
        best = None
        for k in range(repeats):  # the fastest of a few runs: the machine is shared
            store = open_store(f"sqlite:///{folder / f'sweep-{workers}-{k}.db'}")
            start, cpu = time.perf_counter(), time.process_time()
            report = run_sweep(sweep, store, client=client, show_progress=False, force=True)
            wall, cpu = time.perf_counter() - start, time.process_time() - cpu
            assert report.status == "ok", report.message
            if best is None or wall < best[0]:
                best = (wall, cpu, store, report)
        wall, cpu, store, report = best
        job = sum(store.load(r).timings["simulate"] for r in report.run_ids.values())
        start = time.perf_counter()
        futures = [client.submit(_noop, i, pure=False) for i in range(200)]
        for _ in as_completed(futures):
            pass
        round_trip = (time.perf_counter() - start) / 200
    saves = []
    records = [store.load(r) for r in report.run_ids.values()]
    for record in records:
        record.run_id = None
        start = time.perf_counter()
        scratch.save(record)
        saves.append(time.perf_counter() - start)
    return {"wall": wall, "job": job, "round_trip": round_trip, "save": statistics.mean(saves),
            "points": len(report.run_ids), "client_cpu": cpu}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3, help="timed sweeps per worker count")
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        trajectory_storage(folder)
        sweep = load_sweep(_sweep_file(folder, args.points))
        one = sweep_on(1, sweep, folder, args.repeats)
        two = sweep_on(2, sweep, folder, args.repeats)
    n = one["points"]
    overhead = (one["wall"] - one["job"]) / n
    print(
        f"{n}-point simulate sweep, fastest of {args.repeats} (job time inside the job processes "
        f"{one['job']:.2f} s with 1 worker, {two['job']:.2f} s with 2):"
    )
    print(f"  1 worker : {one['wall']:.2f} s")
    print(f"  2 workers: {two['wall']:.2f} s")
    print(f"  speed-up 2 vs 1 worker: {one['wall'] / two['wall']:.2f}× (target ≥ 1.7×)")
    print(
        f"  diagnostic: the same jobs took {two['job'] / one['job']:.2f}× as long with 2 workers "
        f"(CPU contention); at equal job times the speed-up would be "
        f"{one['wall'] / two['wall'] * two['job'] / one['job']:.2f}×"
    )
    print(
        f"  per-task overhead of store + scheduler (1 worker, wall − job time, per point): "
        f"{overhead * 1e3:.1f} ms (target < 20 ms); for scale, one store.save on its own (Parquet "
        f"encoding + its own transaction; the sweep encodes on the workers and writes arrivals "
        f"in one transaction) {one['save'] * 1e3:.1f} ms, a no-op task round trip "
        f"{one['round_trip'] * 1e3:.1f} ms"
    )
    print(
        f"  client CPU per point (scheduler client, unpickling, store writes): "
        f"{one['client_cpu'] / n * 1e3:.1f} ms with 1 worker, {two['client_cpu'] / n * 1e3:.1f} ms "
        f"with 2 (the client shares the 2 cores with the workers)"
    )
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
