"""Page latency of the served dashboard under load (issue 16): ``workbench serve`` (waitress)
on a fresh SQLite store, 20 clients reading the Runs page (index, page render, first block of
the runs table) for 60 s while two job loops store yo-yo simulations into the same store.

Printed: requests, median, 95th percentile and worst latency per request kind, error responses,
and the runs the jobs reported against the runs stored.  ``tests/hardening/test_load.py`` runs
the same load and asserts no error and no lost run.

    .venv/bin/python benchmarks/bench_serve_load.py [--seconds 60] [--clients 20] [--jobs 2]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "hardening"))

from served import latency_table, run_load, served_dashboard  # noqa: E402

from workbench.store import open_store  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--clients", type=int, default=20)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        url = f"sqlite:///{Path(folder) / 'runs.db'}"
        with served_dashboard(url) as (base, _server):
            latencies, errors, reported, failures = run_load(
                base, url, args.seconds, args.clients, args.jobs
            )
        stored = open_store(url).count(kind="simulate")
    print(f"{args.clients} clients, {args.jobs} jobs, {args.seconds:g} s, load {os.getloadavg()}")
    print("\n".join(latency_table(latencies)))
    print(f"error responses: {len(errors)}; job failures: {len(failures)}")
    print(f"runs reported by the jobs: {len(reported)}, stored: {stored}")


if __name__ == "__main__":
    main()
