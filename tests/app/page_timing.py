"""Timing of the dashboard's pages in a real browser, shared by the page tests and
``benchmarks/bench_dashboard.py``: the URL each page is opened on, the element that shows its
content is there, headless Chromium options, and the seconds from navigation to that element."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"

#: An element each page shows once its callbacks have filled it.
READY = {
    "/": "#case-form fieldset",
    "/run": "#run-case",
    "/runs": "#runs-grid .ag-row .ag-cell",
    "/trajectories": "#trajectory-table",
    "/laws": ".robust-panel .js-plotly-plot",
    "/web": "#web-animation .scatterlayer .trace",
    "/export": "#export-table",
}


def page_query(path: str, ids: dict) -> str:
    """Each page opened on runs it can show (the Cases and Run pages need none)."""
    runs = {
        "/trajectories": f"{ids['yoyo']},{ids['web-mk']}",
        "/laws": f"{ids['fit']},{ids['robust']}",
        "/web": ids["fe"],
        "/export": ids["fit"],
    }
    return f"?runs={runs[path]}" if path in runs else ""


def chrome_options(headless: bool = False):
    """Chromium at 1400 x 1000 (``headless`` adds the flags dash.testing adds itself)."""
    from selenium import webdriver

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    options.add_argument("--window-size=1400,1000")
    if headless:
        for flag in ("--headless", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu"):
            options.add_argument(flag)
    return options


def have_chromium() -> bool:
    return Path(CHROMIUM).exists() and shutil.which("chromedriver") is not None


def render_seconds(driver, url: str, path: str, timeout: float = 30.0) -> float:
    """Seconds from ``driver.get(url)`` until the page's READY element exists."""
    start = time.perf_counter()
    driver.get(url)
    WebDriverWait(driver, timeout, poll_frequency=0.02).until(
        lambda browser: browser.find_elements(By.CSS_SELECTOR, READY[path])
    )
    return time.perf_counter() - start
