"""Issue 16, items 3 and 5: one-line errors instead of tracebacks.  A path that is not a readable
UTF-8 TOML file, a bad CLI option, a too deeply nested file: exit 2.  A crash inside a job: its
own message and location, exit 1, stored with status "error".  A store failure is not bad
input (exit 3)."""

from __future__ import annotations

import json
import os

import pytest
from hostile import BRACHISTOCHRONE, YOYO, assert_one_line_error, cli
from served import upload_body

from workbench.errors import InputError, JobCrashed, StoreError, SystemFailure
from workbench.store import open_store
from workbench.tomlfile import read_toml

#: Each command that reads a case file, with the options it needs besides the case.
READERS = [
    ("solve", ()),
    ("simulate", ()),
    ("fe", ()),
    ("fit", ("--law", "mk-power")),
    ("design", ("--law", "mk-power")),
    ("robust", ("--law", "mk-power")),
    ("batch", ()),
]


def bad_paths(tmp_path):
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00 not text")
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 600 + "]" * 600 + "\n")
    tables = tmp_path / "tables.toml"
    tables.write_text("[" + ".".join(["a"] * 100) + "]\nx = 1\n")
    fifo = tmp_path / "pipe.toml"  # reading it would block for ever
    os.mkfifo(fifo)
    return {
        "a directory": (folder, "is a directory"),
        "not UTF-8": (binary, "not a UTF-8 text file"),
        "missing": (tmp_path / "missing.toml", "file not found"),
        "a pipe": (fifo, "not a regular file"),
        "nested arrays": (deep, "nested deeper than"),
        "nested tables": (tables, "nested deeper than"),
    }


@pytest.mark.parametrize(("command", "extra"), READERS, ids=[c for c, _ in READERS])
def test_every_case_reader_refuses_a_bad_path_in_one_line(tmp_path, command, extra):
    store = f"sqlite:///{tmp_path / 'runs.db'}"
    for path, problem in bad_paths(tmp_path).values():
        arguments = [command, str(path), *extra] + ([] if command == "batch" else ["--db", store])
        result, seconds = cli(*arguments)
        assert_one_line_error(result, 2, problem)
        assert seconds < 30
    assert open_store(store).count() == 0


@pytest.mark.parametrize(
    "arguments",
    [
        ("solve", str(BRACHISTOCHRONE), "--bogus"),
        ("solve", str(BRACHISTOCHRONE), "--max-seconds", "soon"),
        ("solve",),
        ("serve", "--port", "0"),
        ("robust", str(YOYO)),  # --law missing
    ],
)
def test_a_usage_error_is_one_line_with_exit_2(arguments):
    result, _ = cli(*arguments)
    line = assert_one_line_error(result, 2, "--help")
    assert "╭" not in result.stderr and "Usage:" not in result.stderr
    assert len(line) < 300


def test_a_crash_inside_a_job_is_its_own_message_exit_1_and_stored_as_error(tmp_path, monkeypatch):
    from workbench.spinweb.cases import PhysicsCase

    def crash(self):
        return {}["summary"]  # the KeyError a crash used to hide behind

    monkeypatch.setattr(PhysicsCase, "run", crash)
    store = f"sqlite:///{tmp_path / 'runs.db'}"
    result, _ = cli("simulate", str(YOYO), "--db", store)
    line = assert_one_line_error(result, 1, "simulate job", "KeyError", "(at test_errors.py:")
    assert "run id:" in line
    runs = open_store(store).query()
    assert list(runs["status"]) == ["error"] and "KeyError" in runs["message"][0]


def test_an_output_path_that_is_a_directory_is_one_line(tmp_path):
    result, _ = cli("simulate", str(YOYO), "--no-store", "--csv", str(tmp_path))
    assert_one_line_error(result, 2, str(tmp_path))


def test_store_failures_are_not_bad_input():
    assert issubclass(StoreError, SystemFailure) and not issubclass(StoreError, InputError)
    assert not issubclass(JobCrashed, InputError)


def _upload(dashboard, text: str) -> str:
    client = dashboard[0].server.test_client()
    dependencies = json.loads(client.get("/_dash-dependencies").data)
    reply = client.post("/_dash-update-component", json=upload_body(dependencies, text))
    assert reply.status_code == 200  # never a 500
    return json.dumps(reply.get_json()["response"]["case-status"]["children"])


def test_an_oversize_or_deeply_nested_upload_gets_its_message(dashboard):
    from app.pages import cases

    assert "max_size" not in repr(cases.layout())  # the browser hands every file over
    assert "larger than 64 kB" in _upload(dashboard, "x = 1\n" + "#" * 100_000)
    assert "nested deeper than" in _upload(dashboard, "x = " + "[" * 5000 + "]" * 5000)


def test_a_run_page_option_of_the_wrong_type_is_shown_and_not_stored(dashboard):
    from app.launch import launch_job

    current = {"data": read_toml(BRACHISTOCHRONE), "label": "brachistochrone"}
    run_id, record = launch_job("solve", current, {"mesh_tol": "abc"}, None)
    assert run_id is None and record.status == "invalid" and "mesh_tol" in record.message
    assert "ValueError" not in record.message
    assert open_store(dashboard[1]).count() == 0


def test_a_full_disk_when_the_store_opens_is_a_system_failure(tmp_path, monkeypatch):
    import sqlite3

    from sqlalchemy.exc import OperationalError

    from workbench.store import engine

    def full(_engine):
        raise OperationalError(
            "CREATE TABLE", {}, sqlite3.OperationalError("database or disk is full")
        )

    monkeypatch.setattr(engine, "migrate", full)
    result, _ = cli("runs", "--db", f"sqlite:///{tmp_path / 'runs.db'}")
    assert_one_line_error(result, 3, "disk full", "free disk space")
