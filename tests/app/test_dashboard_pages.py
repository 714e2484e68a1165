"""Every page opens in a real browser without a console error; a screenshot of each is kept and
the time from navigation to the page's content (1,000+ stored runs) is written to
tests/artifacts/page_render_seconds.json."""

from __future__ import annotations

import json
import os

import pytest
from conftest import ARTIFACTS, screenshot
from page_timing import page_query, render_seconds

from app.layout import PAGES

#: Seconds from navigation to the page's READY element (reported, not asserted).
RENDER_SECONDS: dict[str, float] = {}


@pytest.mark.parametrize("path,title", PAGES)
def test_page_opens_without_console_error(browser, seeded, path, title):
    url = browser.server_url + path + page_query(path, seeded[1])
    # first visit loads the page's scripts, the second is from cache
    times = [render_seconds(browser.driver, url, path, timeout=20) for _ in range(2)]
    assert browser.find_element("h2").text == title
    RENDER_SECONDS[title] = {
        "first_visit": times[0],
        "second_visit": times[1],
        "load_average": os.getloadavg()[0],
    }
    (ARTIFACTS / "page_render_seconds.json").write_text(json.dumps(RENDER_SECONDS, indent=1))
    screenshot(browser, f"page-{title.lower()}")
    assert browser.get_logs() == []
