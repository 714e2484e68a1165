"""Issue 16, item 4 (reach): the served dashboard checks the Host header, sends frame and CSP
headers, needs a login off loopback, keeps its cache private and runs at most ``workers`` jobs
at once, queueing the others and saying so."""

from __future__ import annotations

import base64
import os
import stat
import threading
import time

import pytest
from dash import Dash, html
from hostile import cli

from app import jobqueue
from app.cache import private_folder
from app.security import PasswordCheck, host_name, secure

PASSWORD = "correct horse battery"


def test_a_foreign_host_header_is_refused(dashboard):
    client = dashboard[0].server.test_client()
    assert client.get("/", headers={"Host": "127.0.0.1:8050"}).status_code == 200
    assert client.get("/", headers={"Host": "localhost"}).status_code == 200
    rebinding = client.get("/", headers={"Host": "attacker.example:8050"})
    assert rebinding.status_code == 400 and b"host not allowed" in rebinding.data
    assert host_name("[::1]:8050") == "::1" and host_name("Example.org") == "example.org"


def test_every_response_forbids_framing_and_carries_a_content_security_policy(dashboard):
    client = dashboard[0].server.test_client()
    for path in ("/", "/_dash-layout", "/_dash-dependencies"):
        headers = client.get(path).headers
        assert headers["X-Frame-Options"] == "DENY"
        policy = headers["Content-Security-Policy"]
        assert "frame-ancestors 'none'" in policy and "object-src 'none'" in policy
        assert "script-src 'self'" in policy and "'unsafe-inline'" not in policy.split(";")[1]


def _login(password: str) -> dict:
    token = base64.b64encode(f"workbench:{password}".encode()).decode()
    return {"Authorization": f"Basic {token}"}


def test_with_a_password_every_request_logs_in():
    check = PasswordCheck.of(PASSWORD)
    assert PASSWORD.encode() not in check.digest + check.salt  # kept hashed only
    app = Dash(__name__)
    app.layout = html.Div("hello")
    client = secure(app, ("dashboard.example",), check).server.test_client()
    host = {"Host": "dashboard.example"}
    assert client.get("/", headers=host).status_code == 401
    assert client.get("/", headers={**host, **_login("wrong")}).status_code == 401
    assert client.get("/", headers={**host, **_login(PASSWORD)}).status_code == 200


def test_serve_off_loopback_needs_auth_and_a_password_from_the_environment(monkeypatch):
    monkeypatch.delenv("WORKBENCH_PASSWORD", raising=False)
    result, _ = cli("serve", "--host", "0.0.0.0")
    assert result.exit_code == 2 and "--auth" in result.stderr
    result, _ = cli("serve", "--host", "0.0.0.0", "--auth")
    assert result.exit_code == 2 and "WORKBENCH_PASSWORD" in result.stderr
    monkeypatch.setenv("WORKBENCH_PASSWORD", "short")
    result, _ = cli("serve", "--host", "0.0.0.0", "--auth")
    assert result.exit_code == 2 and "at least 12 characters" in result.stderr
    result, _ = cli("serve", "--host", "0.0.0.0", "--auth", "--debug")
    assert result.exit_code == 2 and "--debug" in result.stderr


def test_the_cache_folder_is_private_and_not_predictable(tmp_path):
    first, second = private_folder(None), private_folder(None)
    assert first != second
    for folder in (first, second):
        assert stat.S_IMODE(folder.stat().st_mode) == 0o700 and folder.stat().st_uid == os.getuid()
    given = tmp_path / "cache"
    given.mkdir(mode=0o777)
    os.chmod(given, 0o777)
    assert stat.S_IMODE(private_folder(given).stat().st_mode) == 0o700


def test_a_launch_beyond_the_workers_queues_and_says_so(dashboard):
    jobqueue.configure(1)
    held, release, told = threading.Event(), threading.Event(), []

    def first_job():
        with jobqueue.worker_slot(told.append):
            held.set()
            release.wait(30)

    worker = threading.Thread(target=first_job)
    worker.start()
    assert held.wait(30)
    threading.Timer(1.0, release.set).start()
    start = time.monotonic()
    with jobqueue.worker_slot(told.append) as slot:
        waited = time.monotonic() - start
    worker.join(30)
    assert slot == 0 and waited >= 0.5
    assert told == ["queued: all 1 workers are busy; the job starts when one is free"]
    jobqueue.configure(None)
    assert jobqueue.workers() == (os.cpu_count() or 1)


@pytest.mark.parametrize("host", ["127.0.0.1", "::1", "localhost"])
def test_loopback_hosts_need_no_login(host):
    from app.security import is_loopback

    assert is_loopback(host) and not is_loopback("0.0.0.0") and not is_loopback("10.0.0.2")
