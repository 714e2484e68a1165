"""dcc.Graph draws with the vendored basic plotly.js bundle (app/plotly_bundle.py): the bundle is
the plotly.js version the plotly package writes figures for, and it has every trace type the
pages draw (their figures and animation frames on the seeded store)."""

from __future__ import annotations

import json

import dash
from dash._utils import to_json
from page_timing import navigate_seconds, page_query, render_seconds
from plotly.offline import get_plotlyjs_version
from selenium.webdriver.support.ui import WebDriverWait

from app.layout import PAGES
from app.main import create_app
from app.plotly_bundle import TRACE_TYPES, bundle_version


def trace_types(node) -> set[str]:
    """Trace types of every figure in a layout's JSON (traces and animation frames)."""
    found: set[str] = set()
    if isinstance(node, dict):
        figure = (node.get("props") or {}).get("figure") if "namespace" in node else None
        if isinstance(figure, dict):
            frames = [figure, *(figure.get("frames") or [])]
            found |= {trace.get("type", "scatter") for f in frames for trace in f.get("data", [])}
        for value in node.values():
            found |= trace_types(value)
    elif isinstance(node, list):
        for value in node:
            found |= trace_types(value)
    return found


def test_bundle_is_the_plotly_js_version_of_the_plotly_package():
    assert bundle_version() == get_plotlyjs_version()


def test_every_trace_type_the_pages_draw_is_in_the_bundle(seeded):
    create_app(seeded[0])
    layouts = {page["path"]: page["layout"] for page in dash.page_registry.values()}
    drawn: set[str] = set()
    for path, _ in PAGES:
        query = page_query(path, seeded[1])
        runs = {"runs": query.removeprefix("?runs=")} if query else {}
        drawn |= trace_types(json.loads(to_json(layouts[path](**runs))))
    assert "scatter" in drawn
    assert drawn <= set(TRACE_TYPES)


def test_graphs_load_the_basic_bundle(browser, seeded):
    path = "/trajectories"
    render_seconds(browser.driver, browser.server_url + path + page_query(path, seeded[1]), path)
    plotly = browser.driver.execute_script(
        "return [Plotly.version, Object.keys(Plotly.PlotSchema.get().traces).sort()]"
    )
    assert plotly == [get_plotlyjs_version(), list(TRACE_TYPES)]
    assert browser.get_logs() == []


#: plotly.js loads of this page so far (resource entries of Dash's plotly.js URL).
PLOTLY_LOADS = (
    "return performance.getEntriesByType('resource')"
    ".filter((entry) => entry.name.endsWith('/plotly/package_data/plotly.min.js')).length"
)


def test_plotly_is_preloaded_on_a_page_without_plots_and_loaded_once(browser, seeded):
    driver = browser.driver
    render_seconds(driver, browser.server_url + "/", "/")  # the Cases page: no plot
    assert driver.find_elements("css selector", "#_pages_content .dash-graph") == []
    ready = "return typeof window.Plotly === 'object' && typeof Plotly.react === 'function'"
    WebDriverWait(driver, 20, poll_frequency=0.05).until(lambda d: d.execute_script(ready))
    assert driver.execute_script("return Plotly.version") == get_plotlyjs_version()
    assert driver.execute_script(PLOTLY_LOADS) == 1
    path = "/trajectories"
    navigate_seconds(driver, path, page_query(path, seeded[1]))
    assert driver.execute_script(PLOTLY_LOADS) == 1  # the plot used the preloaded bundle
    assert browser.get_logs() == []
