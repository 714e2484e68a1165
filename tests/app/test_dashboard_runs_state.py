"""The Runs and Cases pages in a real browser: the grid's sort, filter and ticks reopen from the
address (checked against the store's own order), sorting by law and verdict, the what-to-do
lines of a grid without rows, and both pages on an empty store (screenshots runs-empty and
cases-empty)."""

from __future__ import annotations

from urllib.parse import parse_qs, urlparse

from conftest import PATIENCE, screenshot
from selenium.webdriver.common.by import By
from test_dashboard_serve import served
from test_dashboard_workflows import open_page, wait_until

from app.layout import NO_MATCH, NO_RUNS_STORED, NO_STORED_CASES
from app.run_table import PAGE_SIZE
from workbench.store import open_store


def grid_column(driver, column: str) -> list[str]:
    """The text of ``column``'s cells of the rendered rows, in row order."""
    script = """
        const rows = [...document.querySelectorAll('#runs-grid .ag-center-cols-container .ag-row')];
        rows.sort((a, b) => +a.getAttribute('row-index') - +b.getAttribute('row-index'));
        return rows.map(r => (r.querySelector(`[col-id="${arguments[0]}"]`) || {}).innerText);
    """
    return driver.execute_script(script, column)


def address(driver) -> dict[str, str]:
    return {key: values[0] for key, values in parse_qs(urlparse(driver.current_url).query).items()}


def first_page(url: str, **query) -> list[str]:
    store = open_store(url)
    try:
        return list(store.query(limit=PAGE_SIZE, metrics=False, **query).run_id)
    finally:
        store.close()


def test_the_runs_view_reopens_from_its_address(browser, seeded):
    url, ids = seeded
    open_page(browser, f"/runs?sort=law&order=desc&kind=fit&runs={ids['fit']}")
    expected = first_page(url, kind="fit", order_by="law", descending=True)
    wait_until(lambda: grid_column(browser.driver, "run_id") == expected, timeout=PATIENCE)
    assert set(grid_column(browser.driver, "kind")) == {"fit"}
    ticked = f'#runs-grid .ag-row[row-id="{ids["fit"]}"].ag-row-selected'
    browser.wait_for_element(ticked, timeout=PATIENCE)
    link = browser.find_element("#runs-compare")
    assert ids["fit"] in link.get_attribute("href")
    # a new sort goes into the address, keeping the filter and the ticks
    browser.driver.find_element(By.CSS_SELECTOR, '.ag-header-cell[col-id="verdict"]').click()
    state = wait_until(lambda: (a := address(browser.driver)).get("sort") == "verdict" and a)
    assert state["order"] == "asc" and state["kind"] == "fit" and state["runs"] == ids["fit"]
    expected = first_page(url, kind="fit", order_by="verdict", descending=False)
    wait_until(lambda: grid_column(browser.driver, "run_id") == expected, timeout=PATIENCE)
    screenshot(browser, "runs-from-address")
    assert browser.get_logs() == []


def test_sorting_by_law_is_the_stores_order(browser, seeded):
    url, _ = seeded
    open_page(browser, "/runs?sort=law&order=asc")
    expected = first_page(url, order_by="law", descending=False)
    wait_until(lambda: grid_column(browser.driver, "run_id") == expected, timeout=PATIENCE)
    laws = grid_column(browser.driver, "law")
    assert laws == sorted(laws)


def test_a_filter_that_matches_nothing_says_what_to_do(browser):
    open_page(browser, "/runs?case=no-such-case")
    text = NO_MATCH.format("case = no-such-case")
    browser.wait_for_contains_text("#runs-notice", text, timeout=PATIENCE)
    assert grid_column(browser.driver, "run_id") == []


def test_the_cases_choice_reopens_from_its_address(browser):
    open_page(browser, "/?case=cases/web-case1.toml")
    browser.wait_for_contains_text("#case-status", "web-case1", timeout=PATIENCE)
    assert address(browser.driver) == {"case": "cases/web-case1.toml"}
    assert browser.driver.find_elements(By.ID, "case-list-notice") == []  # the store has runs


#: Whether the page's lazily loaded plotly bundle (app/assets/preload_plotly.js) has run.
PLOTLY_LOADED = "return typeof (window.Plotly || {}).newPlot === 'function'"


def test_an_empty_store_says_what_to_do_on_runs_and_cases(browser, tmp_path):
    with served(f"sqlite:///{tmp_path / 'empty.db'}") as (base, _):
        browser.driver.get(f"{base}/runs")
        browser.wait_for_contains_text("#runs-notice", NO_RUNS_STORED, timeout=PATIENCE)
        assert grid_column(browser.driver, "run_id") == []
        screenshot(browser, "runs-empty")
        browser.driver.get(f"{base}/")
        browser.wait_for_contains_text("#case-list-notice", NO_STORED_CASES, timeout=PATIENCE)
        browser.wait_for_contains_text("#case-status", "is valid", timeout=PATIENCE)
        screenshot(browser, "cases-empty")
        # Leave the served page only once its plotly bundle has loaded, before the server stops:
        # a request the stop refuses is logged by the browser and surfaced in the next test.
        wait_until(lambda: browser.driver.execute_script(PLOTLY_LOADED), timeout=PATIENCE)
        browser.driver.get("about:blank")
        assert browser.get_logs() == []
