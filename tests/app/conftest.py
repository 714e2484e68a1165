"""One dashboard and one headless Chromium for the browser tests of this folder.

The app runs in a thread (``dash.testing``'s ThreadedRunner) on a temporary store seeded with
real runs and 1,000 small stored runs (``dashboard_seed.seed_store``), so every page is exercised
at the size the issue asks for.  Debian's ``chromium`` and ``chromium-driver`` are used
headless; screenshots of each page go to ``tests/artifacts/`` (git-ignored).
"""

from __future__ import annotations

import os
from pathlib import Path

import dashboard_seed as seed
import pytest
from page_timing import chrome_options, have_chromium

ARTIFACTS = Path(__file__).resolve().parents[1] / "artifacts"
FILLER_RUNS = 1000
#: How long a browser test waits for a condition [s]: generous, so that no test depends on the
#: machine's speed or load (a test waits on what it checks, never sleeps a fixed time).
PATIENCE = 120.0


@pytest.fixture(scope="session")
def seeded(tmp_path_factory):
    """(store URL, {name: run id}) of a temporary store with the seed runs and filler runs."""
    url = f"sqlite:///{tmp_path_factory.mktemp('dashboard') / 'runs.db'}"
    return url, seed.seed_store(url, FILLER_RUNS)


@pytest.fixture(scope="session")
def browser(seeded, tmp_path_factory):
    """A DashComposite (server + headless Chromium) on the seeded store."""
    from dash.testing.application_runners import ThreadedRunner
    from dash.testing.composite import DashComposite

    from app.main import create_app

    os.environ.setdefault("SE_OFFLINE", "true")  # Selenium Manager: use chromium-driver on PATH
    if not have_chromium():
        pytest.fail("chromium and chromium-driver are needed (.ci/apt-packages.d/browser.txt)")
    ARTIFACTS.mkdir(exist_ok=True)
    options = chrome_options()
    downloads = tmp_path_factory.mktemp("downloads")
    app = create_app(seeded[0], cache_dir=tmp_path_factory.mktemp("jobs"))
    with ThreadedRunner() as server:
        with DashComposite(
            server=server,
            browser="Chrome",
            headless=True,
            options=[options],
            download_path=str(downloads),
            percy_run=False,
        ) as duo:
            duo.start_server(app)
            duo.download_folder = downloads
            yield duo


def screenshot(duo, name: str) -> None:
    """The whole page (up to 4,000 px tall) as tests/artifacts/NAME.png."""
    driver = duo.driver
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(1400, min(max(int(height), 1000), 4000))
    driver.save_screenshot(str(ARTIFACTS / f"{name}.png"))
    driver.set_window_size(1400, 1000)
