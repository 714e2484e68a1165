"""Every page opens in a real browser without a console error, by a full page load and by in-app
navigation; a screenshot of each is kept and the seconds from navigation to the page's drawn
content (1,000+ stored runs) both ways are written to tests/artifacts/page_render_seconds.json."""

from __future__ import annotations

import json
import os

import pytest
from conftest import ARTIFACTS, screenshot
from page_timing import page_query, page_seconds, render_seconds

from app.layout import PAGES


@pytest.mark.parametrize("path,title", PAGES)
def test_page_opens_without_console_error(browser, seeded, path, title):
    url = browser.server_url + path + page_query(path, seeded[1])
    render_seconds(browser.driver, url, path, timeout=20)
    assert browser.find_element("h2").text == title
    screenshot(browser, f"page-{title.lower()}")
    assert browser.get_logs() == []


def test_pages_by_navigation_and_reload(browser, seeded):
    """Each page reached in-app (no reload: ``page_seconds`` checks) and by reloads, twice each
    way; the seconds are reported, not asserted."""
    seconds = page_seconds(browser.driver, browser.server_url, PAGES, seeded[1], timeout=20)
    assert browser.get_logs() == []
    assert {title: sorted(ways) for title, ways in seconds.items()} == {
        title: ["navigate", "reload"] for _, title in PAGES
    }
    report = {
        title: {
            f"{way}_{visit}": value
            for way, values in ways.items()
            for visit, value in zip(("first_visit", "revisit"), values, strict=True)
        }
        for title, ways in seconds.items()
    }
    report["load_average"] = os.getloadavg()[0]
    (ARTIFACTS / "page_render_seconds.json").write_text(json.dumps(report, indent=1))
