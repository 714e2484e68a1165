"""Test-wide settings: every test run writes its runs to a temporary store, never workbench.db."""

import os
import tempfile
from pathlib import Path

import pytest

_STORE_FOLDER = tempfile.TemporaryDirectory(prefix="workbench-test-store-")
os.environ["WORKBENCH_DB"] = f"sqlite:///{Path(_STORE_FOLDER.name) / 'workbench.db'}"


@pytest.fixture
def store_url(tmp_path) -> str:
    """A fresh SQLite store file for one test."""
    return f"sqlite:///{tmp_path / 'runs.db'}"
