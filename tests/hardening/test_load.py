"""Issue 16, the load test: 20 clients read the served dashboard's pages for 60 s while two jobs
store runs into the same store.  No error response, no lost run; the page latencies are printed
here and by ``benchmarks/bench_serve_load.py``."""

from __future__ import annotations

from served import latency_table, run_load, served_dashboard

from workbench.store import open_store

SECONDS, CLIENTS, JOBS = 60.0, 20, 2


def test_twenty_clients_read_pages_while_two_jobs_run(tmp_path):
    url = f"sqlite:///{tmp_path / 'runs.db'}"
    with served_dashboard(url) as (base, server):
        latencies, errors, reported, failures = run_load(base, url, SECONDS, CLIENTS, JOBS)
        assert server.poll() is None
    print("\n".join(latency_table(latencies)))
    assert errors == [], errors[:10]
    assert failures == [], failures[:3]
    stored = set(open_store(url).query(kind="simulate", metrics=False)["run_id"])
    assert reported and stored == set(reported), "a run the jobs reported is not in the store"
    assert all(len(values) > CLIENTS for values in latencies.values())
