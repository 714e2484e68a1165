"""Timing of the dashboard's pages in a real browser, shared by the page tests and
``benchmarks/bench_dashboard.py``: the URL each page is opened on, what shows that its content is
drawn, headless Chromium options, and the seconds until then, two ways:

- *reload*: ``driver.get(url)``, a full page load (Dash's renderer, its scripts and plotly.js are
  evaluated again, from the browser cache after the first time);
- *navigate*: in-app navigation in an app loaded once, as a user moves between pages: a click on
  the page's top-bar link, or, for a page opened on runs (``?runs=...``), the same history push
  and ``_dashprivate_pushstate`` event that a ``dcc.Link`` to that URL sends (what the Runs
  page's "Compare selected runs" link does).
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"

#: CSS selectors that all match once a page shows its content: its heaviest visible element
#: (plots with their traces drawn, tables with their rows, equations drawn as MathML), not a
#: container.
READY = {
    "/": ("#case-form fieldset", "#case-equations math"),
    "/run": ("#run-case:not(:empty)", "#run-options-hint:not(:empty)"),
    "/runs": ("#runs-grid .ag-row .ag-cell", "#runs-count:not(:empty)"),
    "/trajectories": ("#trajectory-table", "#trajectory-figure g.trace"),
    "/compare": (
        "#compare-table tbody tr",
        "#compare-overlay g.trace",
        "#compare-difference g.trace",
    ),
    "/evidence": ("#evidence-costates g.trace", "#evidence-mesh g.trace"),
    "/laws": ("#laws-figure g.trace", ".robust-panel .js-plotly-plot g.trace"),
    "/web": ("#web-animation g.trace", "#web-omega g.trace"),
    "/export": ("#export-table tbody tr",),
}

#: True once every READY selector matches and every plot of the page has drawn all its traces.
IS_READY = """
const selectors = arguments[0];
if (!selectors.every((selector) => document.querySelector(selector))) return false;
return [...document.querySelectorAll('#_pages_content .dash-graph')].every((graph) => {
    const plot = graph.querySelector('.js-plotly-plot');
    if (!plot || !plot._fullData) return false;
    const visible = plot._fullData.filter((trace) => trace.visible === true).length;
    return plot.querySelectorAll('g.trace').length >= visible;
});
"""

#: What a dcc.Link to arguments[0] does on a click (dash-core-components' Link).
PUSH_URL = """
window.history.pushState({}, '', arguments[0]);
window.dispatchEvent(new CustomEvent('_dashprivate_pushstate'));
window.scrollTo(0, 0);
"""

#: A path that is no page: the app is loaded there once before in-app navigation starts, so
#: that every page's first visit is a navigation (Dash shows its 404 text there).
NO_PAGE = "/no-such-page"


def page_query(path: str, ids: dict) -> str:
    """Each page opened on runs it can show (the Cases and Run pages need none)."""
    runs = {
        "/trajectories": f"{ids['yoyo']},{ids['web-mk']}",
        "/compare": f"{ids['design']},{ids['demo-solve']}",
        "/evidence": ids["solve"],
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


def _wait_ready(driver, path: str, start: float, timeout: float) -> float:
    WebDriverWait(driver, timeout, poll_frequency=0.02).until(
        lambda browser: browser.execute_script(IS_READY, list(READY[path]))
    )
    return time.perf_counter() - start


def render_seconds(driver, url: str, path: str, timeout: float = 30.0) -> float:
    """Reload: seconds from ``driver.get(url)`` until the page's content is drawn."""
    start = time.perf_counter()
    driver.get(url)
    return _wait_ready(driver, path, start, timeout)


def open_app(driver, server_url: str, timeout: float = 30.0) -> None:
    """Load the app once, on no page, for the in-app navigations that follow."""
    driver.get(server_url + NO_PAGE)
    WebDriverWait(driver, timeout, poll_frequency=0.02).until(
        lambda browser: browser.find_elements(By.CSS_SELECTOR, "#_pages_content h1")
    )


def navigate_seconds(driver, path: str, query: str = "", timeout: float = 30.0) -> float:
    """Navigate: seconds from the in-app navigation to ``path + query`` (top-bar link click, or
    a dcc.Link's history push when the page is opened on runs) until its content is drawn.
    The app must be loaded (``open_app``) and showing another page."""
    if query:
        start = time.perf_counter()
        driver.execute_script(PUSH_URL, path + query)
    else:
        link = driver.find_element(By.CSS_SELECTOR, f".topbar a[href='{path}']")
        start = time.perf_counter()
        link.click()
    return _wait_ready(driver, path, start, timeout)


def clear_cache(driver) -> None:
    """Empty the browser's HTTP cache (Chromium's DevTools protocol)."""
    driver.execute_cdp_cmd("Network.clearBrowserCache", {})


def page_seconds(driver, server_url: str, pages, ids: dict, timeout: float = 30.0) -> dict:
    """{title: {"navigate": [first, revisit], "reload": [first, revisit]}} of every page in
    ``pages`` ((path, title) in top-bar order), in one browser, each way from an empty cache:
    the app loaded once and every page visited twice in order by in-app navigation (a page
    reload in between is an error), then every page reloaded twice."""
    seconds: dict[str, dict[str, list[float]]] = {title: {} for _, title in pages}
    clear_cache(driver)
    open_app(driver, server_url, timeout)
    driver.execute_script("window.pageTimingLoad = true")
    for _ in range(2):
        for path, title in pages:
            visit = navigate_seconds(driver, path, page_query(path, ids), timeout)
            seconds[title].setdefault("navigate", []).append(visit)
    if not driver.execute_script("return window.pageTimingLoad === true"):
        raise RuntimeError("an in-app navigation reloaded the page")
    clear_cache(driver)
    for path, title in pages:
        url = server_url + path + page_query(path, ids)
        seconds[title]["reload"] = [render_seconds(driver, url, path, timeout) for _ in range(2)]
    return seconds
