"""The control-law parameter table: CSV, JSON and xlsx round trips; the export command."""

import json

import pandas as pd
import pytest
from typer.testing import CliRunner

from workbench.cli import app
from workbench.errors import InputError
from workbench.spinweb.design.pipeline import fit_law, fit_record
from workbench.spinweb.design.table import (
    SCHEMA_VERSION,
    read_table,
    table_from_records,
    write_table,
)
from workbench.store import open_store


@pytest.fixture(scope="module")
def records(power_reference):
    """Two fit records of the synthetic trajectory (curve fits: milliseconds each)."""
    out = []
    for law in ("mk", "mk-power"):
        outcome = fit_law(power_reference, law, "curve")
        out.append(fit_record(outcome, {"case": {"name": "synthetic"}}, {"law": law}, {}))
    return out


def test_table_has_one_row_per_case_and_law_with_units(records):
    table = table_from_records(records)
    assert list(table["law"]) == ["mk", "mk-power"]
    power = table.iloc[1]
    assert power["torque_max"] == pytest.approx(3000.0, rel=1e-6)
    assert power["torque_max_unit"] == "N m" and power["exponent_unit"] == "1"
    assert power["omega_0"] == records[1].payload["fixed"]["omega_0"]
    assert table.iloc[0]["exponent_unit"] == "" and pd.isna(table.iloc[0]["exponent"])
    assert power["omega_min"] == records[1].metrics["omega_min"]


@pytest.mark.parametrize("fmt", ["csv", "json"])
def test_written_tables_read_back_to_the_same_table(records, tmp_path, fmt):
    table = table_from_records(records)
    path = write_table(table, tmp_path / f"laws.{fmt}", fmt)
    pd.testing.assert_frame_equal(read_table(path), table, check_exact=True)


def test_xlsx_reads_back_to_excel_precision(records, tmp_path):
    """Excel keeps 15 significant digits, so the spreadsheet agrees to 1e-14 relative."""
    table = table_from_records(records)
    path = write_table(table, tmp_path / "laws.xlsx", "xlsx")
    pd.testing.assert_frame_equal(read_table(path), table, check_exact=False, rtol=1e-14)


def test_json_carries_the_schema_version_and_latex_every_row(records, tmp_path):
    table = table_from_records(records)
    document = json.loads(write_table(table, tmp_path / "t.json", "json").read_text())
    assert document["schema_version"] == SCHEMA_VERSION
    assert document["units"]["torque_max"] == "N m"
    latex = write_table(table, tmp_path / "t.tex", "latex").read_text()
    assert latex.count(r"\\") == 1 + len(table)
    with pytest.raises(InputError, match="--format"):
        write_table(table, tmp_path / "t.doc", "doc")


def test_export_command_reads_fit_runs_from_the_store(records, tmp_path):
    url = f"sqlite:///{tmp_path / 'runs.db'}"
    store = open_store(url)
    ids = [store.save(record) for record in records]
    stored = [store.load(run_id) for run_id in ids]
    store.close()
    out = tmp_path / "laws.csv"
    runner = CliRunner()
    result = runner.invoke(app, ["export", "--format", "csv", "--out", str(out), "--db", url])
    assert result.exit_code == 0, result.output
    exported = read_table(out)
    assert set(exported["fit_run_id"]) == set(ids)
    expected = table_from_records(sorted(stored, key=lambda r: ids.index(r.run_id)))
    exported = exported.set_index("fit_run_id").loc[ids].reset_index()
    pd.testing.assert_frame_equal(exported[expected.columns], expected, check_exact=True)
    bad = runner.invoke(app, ["export", "--format", "pdf", "--out", str(out), "--db", url])
    assert bad.exit_code == 2 and "--format" in bad.output
