"""Issue 16, item 4 (secrets): a store URL is never a job option, never hashed into a run key,
never stored with a run and never shown with its password; the dashboard runs jobs only on its
own store and lets no input name a file on the server."""

from __future__ import annotations

import inspect
import json

import pytest
from hostile import WEB_CASE1, YOYO, cli
from sqlalchemy import create_engine, text

from workbench.errors import InputError
from workbench.jobs import job_module, run_job
from workbench.jobs.launch import launch
from workbench.store import RUN_KINDS, RunRecord, open_store
from workbench.store.engine import mask_passwords
from workbench.tomlfile import read_toml

SECRET = "s3cr3t-Passw0rd"
URL = f"postgresql://bob:{SECRET}@db.example.org:5432/runs"


def test_no_job_takes_the_store_as_an_option():
    for kind in RUN_KINDS:
        module = job_module(kind)
        assert "db" not in getattr(module, "OPTIONS", {}), kind
        if getattr(module, "READS_STORE", False):
            assert "store_url" in inspect.signature(module.execute).parameters
    record = run_job("simulate", YOYO, {"db": "sqlite:////tmp/elsewhere.db"})
    assert record.status == "invalid" and "store is not a job option" in record.message


def test_the_store_url_is_not_in_the_run_key_or_the_stored_options(tmp_path):
    one, two = (f"sqlite:///{tmp_path / name}" for name in ("one.db", "two.db"))
    first = launch("simulate", YOYO, {}, db=one).record
    second = launch("simulate", YOYO, {}, db=two).record
    assert first.key == second.key and first.options == second.options == {}
    raw = create_engine(one).connect().execute(text("SELECT options, message FROM runs")).all()
    assert all("sqlite" not in json.dumps(list(row)) for row in raw)


def test_a_password_is_masked_in_everything_shown_or_stored(tmp_path):
    url = f"sqlite:///{tmp_path / 'runs.db'}"
    store = open_store(url)
    record = RunRecord(
        kind="simulate",
        case_name="old",
        case=read_toml(YOYO),
        options={"db": URL},  # as runs stored before the fix carried it
        status="invalid",
        message=f"--db {URL}: cannot open the database",
    )
    run_id = store.save(record)
    raw = create_engine(url).connect().execute(text("SELECT options, message FROM runs")).one()
    assert SECRET not in json.dumps(list(raw))
    loaded = store.load(run_id)
    assert SECRET not in json.dumps(loaded.options) + loaded.message
    assert SECRET not in store.query()["message"][0]
    shown, _ = cli("show", run_id, "--db", url, "--json")
    assert shown.exit_code == 0 and SECRET not in shown.stdout
    assert mask_passwords(URL) == "postgresql://bob:***@db.example.org:5432/runs"


#: The Run page's current case, as far as the request reads it: a physics case (simulate fits).
PHYSICS = {"kind": "physics"}


def test_the_run_page_refuses_a_db_option(dashboard):
    from app.pages.run import run_request

    with pytest.raises(InputError, match="options.db"):
        run_request("simulate", [], [], json.dumps({"db": "sqlite:////tmp/other.db"}), PHYSICS)


def test_the_design_action_passes_no_store_url(dashboard, monkeypatch):
    from app import design_action

    monkeypatch.setattr(design_action, "stored_solve", lambda current: "a" * 32)
    kind, options = design_action.design_request("mk-power", "effort", {"kind": "web-ocp"})
    assert kind == "design" and options == {
        "law": "mk-power",
        "objective": "effort",
        "solve_run_id": "a" * 32,
    }


def test_no_dashboard_input_names_a_file_on_the_server(dashboard):
    from app import casework

    data = read_toml(YOYO)
    data["law"] = {"name": "tabulated", "file": "/etc/passwd"}
    error = casework.validate_case(data)
    assert error is not None and "[law].file" in str(error) and "server" in str(error)
    record = run_job("simulate", data, {}, files=False)
    assert record.status == "invalid" and "[law].file" in record.message
    design = run_job("design", WEB_CASE1, {"fe_case": "/etc/passwd"}, files=False)
    assert design.status == "invalid" and "options.fe_case: names a file" in design.message
