"""The runs table is served in blocks by the store: the rows of a page are those of the full,
sorted and filtered table (pandas on a full dump as the reference); the time of a block with
1,000 stored runs is reported against the full dump it avoids (no wall-clock assertion)."""

from __future__ import annotations

import json
import time

import pytest
from conftest import ARTIFACTS

from app.run_table import PAGE_SIZE, runs_block
from workbench.store import RunRecord, open_store

RUNS = 1000


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    store = open_store(f"sqlite:///{tmp_path_factory.mktemp('paging') / 'runs.db'}")
    for index in range(RUNS):
        store.save(
            RunRecord(
                kind=("simulate", "solve", "fit", "fe")[index % 4],
                case_name=f"case-{index % 7}",
                case={"case": {"name": f"case-{index % 7}"}},
                options={"index": index},
                status=("ok", "diverged", "optimal")[index % 3],
                message=f"run {index}",
                metrics={"omega_min": 0.001 * index, "torque_peak": float(index % 11)},
            )
        )
    yield store
    store.close()


def _request(start, sort, filters=None):
    return {
        "startRow": start,
        "endRow": start + PAGE_SIZE,
        "sortModel": sort,
        "filterModel": filters or {},
    }


@pytest.mark.parametrize("column,direction", [("case_name", "asc"), ("created", "desc")])
def test_a_block_is_the_slice_of_the_sorted_filtered_table(store, column, direction):
    filters = {"kind": {"filterType": "text", "type": "equals", "filter": "simulate"}}
    block = runs_block(_request(PAGE_SIZE, [{"colId": column, "sort": direction}], filters), store)
    full = store.query()
    expected = full[full["kind"] == "simulate"]
    ascending = direction == "asc"
    expected = expected.sort_values([column, "run_id"], ascending=[ascending, True])
    assert block["rowCount"] == len(expected) == RUNS // 4
    page = expected.iloc[PAGE_SIZE : 2 * PAGE_SIZE]
    assert [row["run_id"] for row in block["rowData"]] == list(page["run_id"])
    assert [row["omega_min"] for row in block["rowData"]] == pytest.approx(list(page["omega_min"]))


def test_block_time_with_1000_runs_is_reported(store):
    request = _request(10 * PAGE_SIZE, [{"colId": "created", "sort": "desc"}])
    runs_block(request, store)
    repeats = 5
    start = time.perf_counter()
    for _ in range(repeats):
        block = runs_block(request, store)
    block_seconds = (time.perf_counter() - start) / repeats
    start = time.perf_counter()
    for _ in range(repeats):
        dump = store.query().to_dict("records")
    dump_seconds = (time.perf_counter() - start) / repeats
    assert len(block["rowData"]) == PAGE_SIZE and len(dump) == RUNS
    figures = {
        "runs": RUNS,
        "block_seconds": block_seconds,
        "full_dump_seconds": dump_seconds,
        "ratio": dump_seconds / block_seconds,
    }
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / "runs_block_timing.json").write_text(json.dumps(figures, indent=1))
    print(
        f"\nruns table block of {PAGE_SIZE} rows with {RUNS} runs: {block_seconds * 1e3:.1f} ms; "
        f"full dump {dump_seconds * 1e3:.1f} ms (x{figures['ratio']:.1f})"
    )


def test_run_columns_without_metrics_are_those_of_the_full_query(store):
    """The pickers' query (metrics=False) gives the same runs and run columns, no metrics."""
    full = store.query(kind="fit", limit=40, offset=5)
    runs_only = store.query(kind="fit", limit=40, offset=5, metrics=False)
    assert "omega_min" in full and "omega_min" not in runs_only
    assert list(runs_only.columns) == list(full.columns[: len(runs_only.columns)])
    assert runs_only.equals(full[runs_only.columns])
