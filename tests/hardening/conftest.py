"""The dashboard app of the hardening tests (one per process: Dash keeps pages globally), on a
temporary store and a private cache folder."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def dashboard(tmp_path_factory):
    """The Dash app (pages imported) on a fresh store; (app, store URL)."""
    from app.main import create_app

    url = f"sqlite:///{tmp_path_factory.mktemp('dashboard') / 'runs.db'}"
    return create_app(url, cache_dir=tmp_path_factory.mktemp("cache")), url
