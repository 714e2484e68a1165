"""``workbench serve --db URL`` opens that store and serves the dashboard on localhost."""

from __future__ import annotations

import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager

from workbench.store import open_store


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@contextmanager
def served(store_url: str) -> Iterator[tuple[str, str]]:
    """(base URL, its layout JSON) of ``workbench serve --db store_url`` in a subprocess,
    stopped on exit; AssertionError with the server's stderr when it does not come up."""
    port = _free_port()
    command = [sys.executable, "-m", "workbench", "serve", "--port", str(port), "--db", store_url]
    server = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    base = f"http://127.0.0.1:{port}"
    try:
        layout, deadline = None, time.monotonic() + 90
        while layout is None and time.monotonic() < deadline and server.poll() is None:
            try:
                with urllib.request.urlopen(f"{base}/_dash-layout") as reply:
                    layout = reply.read().decode()
            except OSError:
                time.sleep(0.3)
        assert layout is not None, server.stderr.read() if server.poll() is not None else "timeout"
        yield base, layout
    finally:
        server.terminate()
        server.wait(timeout=10)


def test_serve_uses_the_given_store(tmp_path):
    database = tmp_path / "served.db"
    with served(f"sqlite:///{database}") as (_, layout):
        assert "Spin-web workbench" in layout
        assert open_store(f"sqlite:///{database}").count() == 0  # the store it created is empty


def test_serve_with_a_bad_store_url_is_a_one_line_error(tmp_path):
    command = [sys.executable, "-m", "workbench", "serve", "--db", "nosuchdriver://x"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and result.stderr.startswith("error: ")
