"""The results store on SQLite and on a real PostgreSQL server: round trip, queries, run keys,
concurrent writers, interrupted runs, bad URLs and a full disk."""

import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from sqlalchemy import create_engine, event, inspect, text

from workbench.errors import InputError
from workbench.store import StoreError, open_store, run_key
from workbench.store.engine import head_revision

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from writer import sample_record  # noqa: E402


def _writer(url: str, count: int, tag: str, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(HERE / "writer.py"), url, str(count), tag, *extra])


def _table_counts(url: str) -> dict[str, int]:
    engine = create_engine(url)
    with engine.connect() as connection:
        counts = {
            table: connection.execute(text(f"SELECT count(*) FROM {table}")).scalar_one()
            for table in ("runs", "metrics", "trajectories", "cases")
        }
    engine.dispose()
    return counts


def test_a_record_comes_back_as_saved(any_store_url):
    store = open_store(any_store_url)
    record = sample_record("a", 7)
    record.metrics["not_a_number"] = math.nan
    record.trajectories["second"] = pd.DataFrame({"k": np.arange(3), "x": [0.5, np.nan, 2.0]})
    run_id = store.save(record)
    assert record.run_id == run_id and record.key == run_key(
        "simulate", record.case, record.options
    )
    child = sample_record("a", 8)
    child.parent = run_id
    child_id = store.save(child)
    loaded = store.load(run_id)
    for name in ("kind", "case_name", "case", "options", "status", "message", "payload", "timings"):
        assert getattr(loaded, name) == getattr(record, name), name
    assert loaded.metrics["index"] == 7.0 and math.isnan(loaded.metrics["not_a_number"])
    assert loaded.metrics["omega_final"] == record.metrics["omega_final"]  # bit for bit
    for name, frame in record.trajectories.items():
        pd.testing.assert_frame_equal(loaded.trajectories[name], frame, check_dtype=False)
        assert list(loaded.trajectories[name].dtypes.astype(str))[:2] != ["object", "object"]
    assert loaded.created == record.created and loaded.software_version == record.software_version
    assert store.load(child_id).parent == run_id
    assert store.load(run_id[:8]).run_id == run_id  # a unique prefix is enough
    with pytest.raises(InputError, match="no such run"):
        store.load("ffffffffffff")


def test_query_filters_orders_and_pivots_metrics(any_store_url):
    store = open_store(any_store_url)
    ids = [store.save(sample_record("q", i)) for i in range(5)]
    failed = sample_record("other", 9)
    failed.kind, failed.status = "solve", "infeasible"
    failed.metrics = {"objective": 3.5}
    store.save(failed)
    frame = store.query(kind="simulate", order_by="created", descending=False)
    assert list(frame.run_id) == ids
    assert {"run_id", "kind", "status", "case_name", "created", "key", "index"} <= set(frame)
    assert list(frame["index"]) == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert "objective" not in frame  # only metrics present in the returned rows
    page = store.query(kind="simulate", order_by="created", descending=False, limit=2, offset=1)
    assert list(page.run_id) == ids[1:3]
    assert list(store.query(status="infeasible").objective) == [3.5]
    assert list(store.query(case="case-other").run_id) == [failed.run_id]
    assert set(store.query(run_ids=ids[:2]).run_id) == set(ids[:2])
    assert store.count() == 6 and store.count(kind="solve") == 1 and store.count(case="case-q") == 5
    assert store.query(kind="fit").empty
    with pytest.raises(InputError, match="order_by"):
        store.query(order_by="nonsense")


def test_query_sorts_and_filters_by_law_verdict_and_label(any_store_url):
    """Law (payload, else options), verdict (payload, else status) and label (case, law, kind)
    sort and filter in the database."""
    store = open_store(any_store_url)
    runs = {}
    for name, case, payload, options in (
        ("power-pass", "b", {"law": "mk-power", "verdict": "pass"}, {}),
        ("mk-fail", "b", {"law": "mk", "verdict": "fail"}, {}),
        ("modified-robust", "a", {"verdict": "pass"}, {"law": "mk-modified"}),
        ("plain", "a", {}, {}),
    ):
        record = sample_record(case, len(runs))
        record.payload, record.options = payload, {**record.options, **options}
        runs[name] = store.save(record)
    by_law = store.query(order_by="law", descending=False)
    order = ("plain", "mk-fail", "modified-robust", "power-pass")  # "" < mk < mk-modified < ...
    assert list(by_law.run_id) == [runs[name] for name in order]
    by_verdict = store.query(order_by="verdict", descending=True)
    assert list(by_verdict.run_id)[-1] == runs["mk-fail"]  # "pass" > "ok" > "fail"
    assert list(by_verdict.run_id)[0] in (runs["power-pass"], runs["modified-robust"])
    by_label = store.query(order_by="label", descending=False)
    order = ("plain", "modified-robust", "mk-fail", "power-pass")  # case a before b, then law
    assert list(by_label.run_id) == [runs[name] for name in order]
    assert list(store.query(law="mk-modified").run_id) == [runs["modified-robust"]]
    assert store.count(verdict="pass") == 2 and store.count(verdict="ok") == 1
    assert store.count(case="case-b", verdict="fail") == 1 and store.count(law="none") == 0


def test_find_key_returns_finished_runs_only(any_store_url):
    store = open_store(any_store_url)
    record = sample_record("k", 1)
    key = run_key(record.kind, record.case, record.options)
    assert store.find_key(key) is None
    record.status = "timeout"
    store.save(record)
    assert store.find_key(key) is None  # an unfinished run is recomputed
    record.status = "ok"
    run_id = store.save(record)
    assert store.find_key(key) == run_id
    other = sample_record("k", 2)
    assert run_key(other.kind, other.case, other.options) != key


def test_the_schema_is_migrated_to_the_newest_revision_on_open(any_store_url):
    open_store(any_store_url).close()
    open_store(any_store_url).close()  # second open: nothing to do, nothing breaks
    engine = create_engine(any_store_url)
    with engine.connect() as connection:
        assert connection.execute(text("SELECT version_num FROM alembic_version")).scalar_one() == (
            head_revision()
        )
        tables = set(inspect(connection).get_table_names())
    engine.dispose()
    assert {"cases", "runs", "metrics", "trajectories"} <= tables


def test_two_processes_writing_at_once_lose_nothing(any_store_url):
    # both start on an empty database: the schema migration itself is raced too
    writers = [_writer(any_store_url, 25, tag) for tag in ("left", "right")]
    assert [writer.wait(timeout=120) for writer in writers] == [0, 0]
    store = open_store(any_store_url)
    assert store.count() == 50
    for tag in ("left", "right"):
        frame = store.query(case=f"case-{tag}", order_by="created", descending=False)
        assert sorted(frame["index"]) == [float(i) for i in range(25)]
    for run_id in store.query().run_id:
        loaded = store.load(run_id)
        index = int(loaded.metrics["index"])
        assert len(loaded.trajectories["simulation"]) == 50 + index
        assert loaded.trajectories["simulation"].omega.iloc[-1] == loaded.metrics["omega_final"]
    assert _table_counts(any_store_url) == {
        "runs": 50,
        "metrics": 100,
        "trajectories": 50,
        "cases": 50,
    }
    if any_store_url.startswith("sqlite"):
        with store.engine.connect() as connection:
            assert connection.exec_driver_sql("PRAGMA integrity_check").scalar_one() == "ok"


def test_a_run_killed_in_the_middle_of_saving_leaves_no_row(any_store_url):
    store = open_store(any_store_url)
    kept = store.save(sample_record("kept", 3))
    before = _table_counts(any_store_url)
    writer = _writer(any_store_url, 1, "killed", "kill")
    assert writer.wait(timeout=60) == -signal.SIGKILL
    assert _table_counts(any_store_url) == before
    store = open_store(any_store_url)  # the store opens and writes as before
    assert store.query(case="case-killed").empty
    assert store.load(kept).metrics["index"] == 3.0
    store.save(sample_record("after", 1))
    assert store.count() == 2


def test_a_full_disk_gives_one_line_and_keeps_what_was_stored(tmp_path):
    url = f"sqlite:///{tmp_path / 'small.db'}"
    store = open_store(url)
    kept = store.save(sample_record("kept", 2))
    with store.engine.connect() as connection:
        pages = connection.exec_driver_sql("PRAGMA page_count").scalar_one()

    @event.listens_for(store.engine, "connect")
    def _cap(dbapi_connection, _record):  # SQLite's own file-size cap: a real SQLITE_FULL
        dbapi_connection.execute(f"PRAGMA max_page_count = {pages + 1}")

    store.engine.dispose()
    big = sample_record("big", 1)
    big.trajectories["simulation"] = pd.DataFrame({"x": np.random.default_rng(0).random(200_000)})
    with pytest.raises(StoreError, match="disk full") as error:
        store.save(big)
    assert "\n" not in str(error.value) and "not stored" in str(error.value)
    assert _table_counts(url) == {"runs": 1, "metrics": 2, "trajectories": 1, "cases": 1}
    assert open_store(url).load(kept).metrics["index"] == 2.0


@pytest.mark.parametrize(
    ("url", "expected"),
    [
        ("postgresql+psycopg://nobody@127.0.0.1:1/none", "cannot open the database"),
        ("nosuchdialect://x/y", "not a usable database URL"),
        ("sqlite:////no/such/folder/runs.db", "does not exist"),
    ],
)
def test_a_database_that_cannot_be_used_gives_one_line(url, expected):
    with pytest.raises(InputError, match=expected) as error:
        open_store(url)
    assert "\n" not in str(error.value) and str(error.value).startswith("--db ")


def test_the_environment_variable_chooses_the_store(tmp_path, monkeypatch):
    monkeypatch.setenv("WORKBENCH_DB", str(tmp_path / "env.db"))
    store = open_store()
    store.save(sample_record("env", 1))
    assert (tmp_path / "env.db").exists() and store.count() == 1
    with store.engine.connect() as connection:
        assert connection.exec_driver_sql("PRAGMA journal_mode").scalar_one() == "wal"
    assert os.environ["WORKBENCH_DB"].endswith("env.db")
