"""Every page opens in a real browser without a console error; a screenshot of each is kept and
the time from navigation to the page's content (1,000+ stored runs) is written to
tests/artifacts/page_render_seconds.json."""

from __future__ import annotations

import json
import os
import time

import pytest
from conftest import ARTIFACTS, screenshot
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from app.layout import PAGES


def _query(path: str, ids: dict) -> str:
    """Each page opened on runs it can show (the Cases and Run pages need none)."""
    runs = {
        "/trajectories": f"{ids['yoyo']},{ids['web-mk']}",
        "/laws": f"{ids['fit']},{ids['robust']}",
        "/web": ids["fe"],
        "/export": ids["fit"],
    }
    return f"?runs={runs[path]}" if path in runs else ""


#: Seconds from navigation to the page's READY element (reported, not asserted).
RENDER_SECONDS: dict[str, float] = {}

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


@pytest.mark.parametrize("path,title", PAGES)
def test_page_opens_without_console_error(browser, seeded, path, title):
    url = browser.server_url + path + _query(path, seeded[1])
    times = []
    for _ in range(2):  # first visit loads the page's scripts, the second is from cache
        start = time.perf_counter()
        browser.driver.get(url)
        WebDriverWait(browser.driver, 20, poll_frequency=0.02).until(
            lambda driver: driver.find_elements(By.CSS_SELECTOR, READY[path])
        )
        times.append(time.perf_counter() - start)
    assert browser.find_element("h2").text == title
    RENDER_SECONDS[title] = {
        "first_visit": times[0],
        "second_visit": times[1],
        "load_average": os.getloadavg()[0],
    }
    (ARTIFACTS / "page_render_seconds.json").write_text(json.dumps(RENDER_SECONDS, indent=1))
    screenshot(browser, f"page-{title.lower()}")
    assert browser.get_logs() == []
