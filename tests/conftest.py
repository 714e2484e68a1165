"""Test-wide settings: the temporary store, the markers that need no marker line, and the one
policy for a missing external piece (Chromium, PostgreSQL, the optional NLP backends).

Every test run writes its runs to a temporary store, never workbench.db.  The markers are
registered in pyproject.toml; README.md ("Tests") says what each means.
"""

import functools
import os
import shutil
import tempfile
from glob import glob
from pathlib import Path

import pytest

_STORE_FOLDER = tempfile.TemporaryDirectory(prefix="workbench-test-store-")
os.environ["WORKBENCH_DB"] = f"sqlite:///{Path(_STORE_FOLDER.name) / 'workbench.db'}"


def missing(piece: str) -> None:
    """The policy: under CI=true a missing piece fails the test, elsewhere it skips it."""
    message = f"{piece} (`make setup` installs it)"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true and {message}", pytrace=False)
    pytest.skip(message)


@functools.cache
def _browser_missing() -> str | None:
    if shutil.which("chromium") and shutil.which("chromedriver"):
        return None
    return "no chromium and chromium-driver (.ci/apt-packages.d/browser.txt)"


@functools.cache
def _postgres_missing() -> str | None:
    if glob("/usr/lib/postgresql/*/bin/pg_ctl"):
        return None
    return "no PostgreSQL server binaries (.ci/apt-packages.d/postgres.txt)"


@functools.cache
def _backends_missing() -> str | None:
    from solvers import BACKENDS

    reasons = [BACKENDS[name].unavailable_reason() for name in ("cyipopt", "pyomo")]
    found = [reason for reason in reasons if reason]
    return f"optional NLP backends missing: {'; '.join(found)}" if found else None


#: Each marker of an external piece and the check that says what is missing (None: present).
EXTERNAL = {
    "browser": _browser_missing,
    "postgres": _postgres_missing,
    "backends": _backends_missing,
}


def pytest_collection_modifyitems(items):
    """Tests that use the Chromium fixture are ``browser``; PostgreSQL variants ``postgres``."""
    for item in items:
        if "browser" in item.fixturenames:
            item.add_marker(pytest.mark.browser)
        params = getattr(item, "callspec", None)
        on_postgres = params is not None and params.params.get("any_store_url") == "postgresql"
        if on_postgres or "postgres_server" in item.fixturenames:
            item.add_marker(pytest.mark.postgres)


def pytest_runtest_setup(item):
    for marker, check in EXTERNAL.items():
        if item.get_closest_marker(marker) is not None:
            reason = check()
            if reason is not None:
                missing(reason)


@pytest.fixture(scope="session")
def missing_piece():
    """:func:`missing`, for a fixture that finds its piece missing only when it starts it."""
    return missing


@pytest.fixture
def store_url(tmp_path) -> str:
    """A fresh SQLite store file for one test."""
    return f"sqlite:///{tmp_path / 'runs.db'}"
