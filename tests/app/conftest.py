"""One dashboard and one headless Chromium for the browser tests of this folder.

The app runs in a thread (``dash.testing``'s ThreadedRunner) on a temporary store seeded with
real runs (``seed.py``) and 1,000 small stored runs, so every page is exercised at the size the
issue asks for.  Debian's ``chromium`` and ``chromium-driver`` are used headless; screenshots of
each page go to ``tests/artifacts/`` (git-ignored).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import dashboard_seed as seed
import pytest

ARTIFACTS = Path(__file__).resolve().parents[1] / "artifacts"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FILLER_RUNS = 1000


def _filler(index: int):
    from workbench.store import RunRecord

    kind = ("simulate", "solve", "fe")[index % 3]
    return RunRecord(
        kind=kind,
        case_name=f"filler-{index % 10}",
        case={"case": {"name": f"filler-{index % 10}"}},
        options={"index": index},
        status=("ok", "diverged")[index % 2],
        message=f"filler run {index}",
        metrics={"omega_min": 0.001 * index},
    )


@pytest.fixture(scope="session")
def seeded(tmp_path_factory):
    """(store URL, {name: run id}) of a temporary store with the seed runs and filler runs."""
    from workbench.store import open_store

    folder = tmp_path_factory.mktemp("dashboard")
    url = f"sqlite:///{folder / 'runs.db'}"
    store = open_store(url)
    for index in range(FILLER_RUNS):
        store.save(_filler(index))
    ids = {
        "yoyo": store.save(seed.simulate_record("yoyo")),
        "web-mk": store.save(seed.simulate_record("web-mk")),
        "fe": store.save(seed.fe_record()),
        "solve": store.save(seed.solve_record()),
    }
    ids["fit"] = store.save(seed.fit_record())
    ids["robust"] = store.save(seed.robust_record())
    store.close()
    return url, ids


@pytest.fixture(scope="session")
def browser(seeded, tmp_path_factory):
    """A DashComposite (server + headless Chromium) on the seeded store."""
    from dash.testing.application_runners import ThreadedRunner
    from dash.testing.composite import DashComposite
    from selenium import webdriver

    from app.main import create_app

    os.environ.setdefault("SE_OFFLINE", "true")  # Selenium Manager: use chromium-driver on PATH
    if not Path(CHROMIUM).exists() or not shutil.which("chromedriver"):
        pytest.fail("chromium and chromium-driver are needed (.ci/apt-packages.d/browser.txt)")
    ARTIFACTS.mkdir(exist_ok=True)
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    options.add_argument("--window-size=1400,1000")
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
