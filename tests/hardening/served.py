"""A dashboard served as users get it (``workbench serve``: waitress, its own store and cache)
and the requests its pages make, for the fuzz, survival and load tests and
``benchmarks/bench_serve_load.py``."""

from __future__ import annotations

import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from contextlib import contextmanager

from hostile import YOYO, callback_request, upload_contents


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def request(url: str, body: dict | None = None, timeout: float = 120.0) -> tuple[int, bytes, float]:
    """(HTTP status, body, seconds) of a GET, or of a POST of ``body`` as JSON."""
    data = None if body is None else json.dumps(body).encode()
    headers = {} if body is None else {"Content-Type": "application/json"}
    start = time.perf_counter()
    try:
        with urllib.request.urlopen(
            urllib.request.Request(url, data, headers), timeout=timeout
        ) as reply:
            return reply.status, reply.read(), time.perf_counter() - start
    except urllib.error.HTTPError as error:
        return error.code, error.read(), time.perf_counter() - start


@contextmanager
def served_dashboard(store_url: str, workers: int = 2):
    """``workbench serve`` on a free port; yields (base URL, process)."""
    port = free_port()
    command = [sys.executable, "-m", "workbench", "serve", "--port", str(port)]
    command += ["--db", store_url, "--workers", str(workers)]
    log = tempfile.TemporaryFile(mode="w+")  # not a pipe: a full pipe would stall the server
    server = subprocess.Popen(command, stderr=log, text=True, env=dict(os.environ))
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and server.poll() is None:
            try:
                if request(base + "/_dash-layout", timeout=10)[0] == 200:
                    break
            except OSError:
                time.sleep(0.3)
        else:
            log.seek(0)
            raise AssertionError(f"the server did not start: {log.read()[-3000:]}")
        yield base, server
    finally:
        server.terminate()
        server.wait(timeout=30)
        log.close()


def dependencies(base: str) -> list[dict]:
    return json.loads(request(base + "/_dash-dependencies")[1])


def upload_body(dependencies_: list[dict], text: str | bytes, filename: str = "fuzz.toml") -> dict:
    """The Cases page's load callback for an upload of ``text``."""
    return callback_request(
        dependencies_,
        "case-status.children",
        {"case-upload.contents": upload_contents(text)},
        {"case-upload.filename": filename},
    )


def page_bodies(dependencies_: list[dict]) -> list[dict]:
    """What a user opening the Cases and Runs pages makes the server do: render each page and
    fetch the first block of the runs table."""
    pages = [
        callback_request(dependencies_, "_pages_content.children", {
            "_pages_location.pathname": path, "_pages_location.search": ""}, {})
        for path in ("/", "/runs")
    ]  # fmt: skip
    rows = callback_request(
        dependencies_,
        "runs-grid.getRowsResponse",
        {"runs-grid.getRowsRequest": {"startRow": 0, "endRow": 100, "sortModel": []}},
        {},
    )
    return [*pages, rows]


def _jobs(store_url: str, until: float, reported: list[str], failures: list[str]) -> None:
    """Simulations of the yo-yo case, one after the other, each stored (``--force``)."""
    while time.monotonic() < until:
        command = [sys.executable, "-m", "workbench", "simulate", str(YOYO), "--force"]
        done = subprocess.run([*command, "--db", store_url], capture_output=True, text=True)
        ids = [line.split()[2] for line in done.stderr.splitlines() if line.startswith("run id:")]
        if done.returncode != 0 or not ids:
            failures.append(done.stderr[-500:])
        reported.extend(ids)


def run_load(base: str, store_url: str, seconds: float = 60.0, clients: int = 20, jobs: int = 2):
    """``clients`` threads read pages while ``jobs`` job loops store runs for ``seconds``.

    Returns latencies [s] by request, the error responses, the run ids the jobs reported and
    the job failures."""
    bodies = page_bodies(dependencies(base))
    until = time.monotonic() + seconds
    latencies: dict[str, list[float]] = {"index": [], "page": [], "runs table": []}
    errors: list[str] = []
    reported: list[str] = []
    failures: list[str] = []
    lock = threading.Lock()

    def client() -> None:
        while time.monotonic() < until:
            for name, url, body in (
                ("index", base + "/runs", None),
                ("page", base + "/_dash-update-component", bodies[1]),
                ("runs table", base + "/_dash-update-component", bodies[2]),
            ):
                try:
                    status, _, took = request(url, body)
                except OSError as error:
                    status, took = f"{type(error).__name__}: {error}", 0.0
                with lock:
                    latencies[name].append(took)
                    if status != 200:
                        errors.append(f"{name}: {status}")

    threads = [threading.Thread(target=client) for _ in range(clients)]
    threads += [
        threading.Thread(target=_jobs, args=(store_url, until, reported, failures))
        for _ in range(jobs)
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return latencies, errors, reported, failures


def latency_table(latencies: dict[str, list[float]]) -> list[str]:
    """One line per request kind: count, median, 95th percentile and worst [ms]."""
    lines = []
    for name, values in latencies.items():
        ordered = sorted(values)
        p95 = ordered[int(0.95 * (len(ordered) - 1))] if ordered else float("nan")
        lines.append(
            f"{name}: {len(values)} requests, median {1000 * statistics.median(ordered):.0f} ms, "
            f"p95 {1000 * p95:.0f} ms, max {1000 * ordered[-1]:.0f} ms"
        )
    return lines
