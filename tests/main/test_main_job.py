"""The main job (``workbench demo``): stored runs, lineage, the exported table, idempotence."""

import numpy as np
import pandas as pd
import pytest

from workbench.jobs.registry import run_job
from workbench.laws import make_law
from workbench.main_job import FE_CASE, LAWS, fe_case_with_law, law_table, run_main_job
from workbench.spinweb.design.table import read_table, table_from_records
from workbench.store import open_store


@pytest.fixture(scope="module")
def main_job(tmp_path_factory):
    folder = tmp_path_factory.mktemp("main")
    db = f"sqlite:///{folder / 'main.db'}"
    first = run_main_job(db, folder / "out", fe=False)
    return db, folder, first


def test_every_step_is_stored_with_its_lineage_and_verdict(main_job):
    """The power and modified laws are designed to pass; the MK-law cannot end near ω_f."""
    db, _, result = main_job
    assert result.solve.status == "optimal"
    assert [law.payload["law"] for law in result.laws] == list(LAWS)
    assert [law.status for law in result.laws] == ["fail", "pass", "pass"]
    assert result.laws[0].payload["bindings"][0]["requirement"] == "final_omega"
    store = open_store(db)
    try:
        runs = store.query()
        assert sorted(runs["kind"]) == ["design", "design", "design", "solve"]
        for law in result.laws:
            assert store.load(law.run_id).parent == result.solve.run_id
    finally:
        store.close()


def test_exported_csv_is_the_table_of_the_stored_designs(main_job):
    """The CSV file read back equals the table of the design runs loaded from the store, with
    each law's verdict, failing requirements and margins."""
    db, folder, result = main_job
    written = read_table(folder / "out" / "control_laws.csv")
    store = open_store(db)
    try:
        stored = [store.load(law.run_id) for law in result.laws]
    finally:
        store.close()
    pd.testing.assert_frame_equal(written, table_from_records(stored))
    assert list(written["verdict"]) == ["fail", "pass", "pass"]
    assert "final_omega" in written["failing"].iloc[0].split(";")
    assert written["margin_final_omega"].iloc[0] < 0 < written["margin_final_omega"].iloc[1]
    for row, record in zip(written.to_dict("records"), stored, strict=True):
        assert row["fit_run_id"] == record.run_id
        assert row["margin_omega_min"] == record.metrics["margin_omega_min"]
        for name, value in record.payload["parameters"].items():
            assert row[name] == value  # CSV keeps every digit of a double
    assert list(written["solve_run_id"]) == [result.solve.run_id] * len(LAWS)


def test_rerun_reuses_every_stored_run(main_job):
    db, folder, first = main_job
    again = run_main_job(db, folder / "out", fe=False)
    assert again.reused == 1 + len(LAWS)
    assert again.solve.run_id == first.solve.run_id
    assert [law.run_id for law in again.laws] == [law.run_id for law in first.laws]


def test_designed_law_drives_the_fe_case(main_job):
    """0.2 s of the FE web under the designed MK-law, the hub spun below the law's ω₀.

    The hub torque is the law's M(ω) (to 1e-3: the law sees the leapfrog rate, the history
    records ω at t_n) and the angular momentum grows by ∫M dt.
    """
    _, _, result = main_job
    designed = result.laws[0]  # mk: M = M̂ (1 − ω/ω₀), hundreds of N m at ω = 0.6 rad/s
    table = law_table(designed)
    law = make_law(table.pop("name"), **table)
    for name, value in designed.payload["parameters"].items():
        assert getattr(law, name) == value
    case = fe_case_with_law(designed)
    case["parameters"] = {**case["parameters"], "omega_0": 0.6}  # rad/s, so that M > 0 at once
    case["fe"] = {**case["fe"], "t_end": 0.2, "history_every": 10}
    record = run_job("fe", case, {}, source=str(FE_CASE))
    assert record.status not in {"diverged", "error", "invalid"}, record.message
    history = record.trajectories["history"]
    assert history["t"].iloc[-1] == pytest.approx(0.2, abs=record.payload["dt"])
    expected = law.torque(history["omega"].to_numpy(), history["t"].to_numpy())
    assert history["torque"].iloc[0] == pytest.approx(float(law.torque(0.6, 0.0)), rel=1e-12)
    assert expected.min() > 100.0  # N m: the law acts over the whole run
    np.testing.assert_allclose(history["torque"], expected, rtol=1e-3)
    gained = history["angular_momentum"].iloc[-1] - history["angular_momentum"].iloc[0]
    assert gained == pytest.approx(history["torque_impulse"].iloc[-1], rel=1e-6)
