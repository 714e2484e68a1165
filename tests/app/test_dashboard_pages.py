"""Every page opens in a real browser without a console error; a screenshot of each is kept."""

from __future__ import annotations

import pytest
from conftest import screenshot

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
    browser.driver.get(browser.server_url + path + _query(path, seeded[1]))
    browser.wait_for_text_to_equal("h2", title, timeout=15)
    browser.wait_for_element(READY[path], timeout=20)
    screenshot(browser, f"page-{title.lower()}")
    assert browser.get_logs() == []
