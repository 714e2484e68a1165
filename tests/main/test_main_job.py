"""The main job (``workbench demo``): stored runs, lineage, the exported table, idempotence."""

import pandas as pd
import pytest

from workbench.jobs.registry import load_job
from workbench.laws import make_law
from workbench.main_job import LAWS, fe_case_with_law, fitted_law_table, run_main_job
from workbench.spinweb.design.table import read_table, table_from_records
from workbench.store import open_store


@pytest.fixture(scope="module")
def main_job(tmp_path_factory):
    folder = tmp_path_factory.mktemp("main")
    db = f"sqlite:///{folder / 'main.db'}"
    first = run_main_job(db, folder / "out", mode="curve", fe=False)
    return db, folder, first


def test_every_step_is_stored_with_its_lineage(main_job):
    db, _, result = main_job
    assert result.solve.status == "optimal"
    assert [fit.payload["law"] for fit in result.fits] == list(LAWS)
    store = open_store(db)
    try:
        runs = store.query()
        assert sorted(runs["kind"]) == ["fit", "fit", "fit", "solve"]
        for fit in result.fits:
            assert store.load(fit.run_id).parent == result.solve.run_id
    finally:
        store.close()


def test_exported_csv_is_the_table_of_the_stored_fits(main_job):
    _, folder, result = main_job
    written = read_table(folder / "out" / "control_laws.csv")
    expected = table_from_records(result.fits)
    pd.testing.assert_frame_equal(written, expected)
    assert list(written["solve_run_id"]) == [result.solve.run_id] * len(LAWS)


def test_rerun_reuses_every_stored_run(main_job):
    db, folder, first = main_job
    again = run_main_job(db, folder / "out", mode="curve", fe=False)
    assert again.reused == 1 + len(LAWS)
    assert again.solve.run_id == first.solve.run_id
    assert [f.run_id for f in again.fits] == [f.run_id for f in first.fits]


def test_fitted_law_drives_the_fe_case(main_job):
    _, _, result = main_job
    fit = result.fits[1]  # mk-power
    table = fitted_law_table(fit)
    law = make_law(table.pop("name"), **table)
    for name, value in fit.payload["parameters"].items():
        assert getattr(law, name) == value
    load_job("fe", fe_case_with_law(fit))  # a valid FE case (InputError otherwise)
