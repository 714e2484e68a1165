"""The Compare page and the take-away in a real browser: the table and the difference plot
against the store, the table and trajectory CSVs downloaded against the store, a shared
Compare URL reopened in a fresh browser, figure file names, the choice kept in the address and
the top-bar links, and the empty pages' what-to-do lines without blank axes."""

from __future__ import annotations

import io
import zipfile

import numpy as np
import pandas as pd
import pytest
from conftest import PATIENCE, screenshot
from page_timing import chrome_options
from selenium import webdriver
from selenium.webdriver.common.by import By
from test_dashboard_workflows import figure_data, open_page, wait_until

from app.compare_data import MISSING, column_labels, difference_frame
from app.downloads import trajectory_file_name
from app.figures import figure_name
from app.labels import run_label
from app.layout import NO_RUNS, NOTHING_TO_DRAW
from workbench.store import open_store


def load(url: str, *run_ids: str) -> list:
    store = open_store(url)
    try:
        return [store.load(run_id) for run_id in run_ids]
    finally:
        store.close()


def table_text(driver, table_id: str) -> list[list[str]]:
    """The header and body cells of a page table, as text."""
    script = """
        const table = document.getElementById(arguments[0]);
        return [...table.querySelectorAll('tr')].map(
            (row) => [...row.cells].map((cell) => cell.textContent));
    """
    return driver.execute_script(script, table_id)


def reference_value(driver) -> str:
    return driver.find_element(By.CSS_SELECTOR, "#compare-reference").text


def downloaded(duo, name: str, click: str):
    """The file ``name`` after clicking ``click`` (any old copy removed first)."""
    target = duo.download_folder / name
    target.unlink(missing_ok=True)
    duo.find_element(click).click()
    wait_until(lambda: target.exists() and target.stat().st_size > 0, timeout=PATIENCE)
    return target


def assert_csv_holds_the_stored_histories(text: str, record, histories: tuple[str, ...]) -> None:
    """A downloaded trajectory CSV holds ``histories`` of the stored ``record``, in that order:
    numbers to 1e-12, text exactly."""
    read = pd.read_csv(io.StringIO(text))
    assert list(dict.fromkeys(read["history"])) == list(histories)
    for history in histories:
        stored = record.trajectories[history]
        part = read[read["history"] == history].reset_index(drop=True)
        assert len(part) == len(stored)
        for name in stored.columns:
            if pd.api.types.is_numeric_dtype(stored[name]):
                close = np.allclose(
                    part[name], stored[name], rtol=1e-12, atol=1e-12, equal_nan=True
                )
                assert close, name
            else:
                assert list(part[name]) == list(stored[name])


def test_compare_table_and_difference_plot_show_the_stored_runs(browser, seeded):
    url, ids = seeded
    design, solve = load(url, ids["design"], ids["demo-solve"])
    open_page(browser, f"/compare?runs={ids['design']},{ids['demo-solve']}&ref={ids['demo-solve']}")
    browser.wait_for_element("#compare-table", timeout=PATIENCE)
    rows = table_text(browser.driver, "compare-table")
    labels = column_labels([design, solve])
    assert rows[0] == ["section", "item", "unit", *labels]
    cells = {(row[0], row[1]): row for row in rows[1:]}
    assert cells[("run", "run id")][3:] == [ids["design"], ids["demo-solve"]]
    for name, value in design.payload["parameters"].items():
        assert cells[("parameter", name)][2:] == [
            design.payload["units"][name],
            f"{value:.6g}",
            MISSING,
        ]
    assert cells[("metric", "objective")][3:] == [MISSING, f"{solve.metrics['objective']:.6g}"]
    assert "nan" not in {cell.lower() for row in rows for cell in row}
    # the difference plot: the design minus the solve on the solve's grid (from the store)
    expected = difference_frame(solve, design)
    traces = wait_until(lambda: figure_data(browser, "compare-difference"), timeout=PATIENCE)
    omega = next(trace for trace in traces if trace["yaxis"] == "y")
    assert np.allclose(omega["x"], expected["t"]) and np.allclose(omega["y"], expected["omega"])
    # one optimum: the solve itself (its phases), no dashed copy from the design
    overlay = wait_until(lambda: figure_data(browser, "compare-overlay"), timeout=PATIENCE)
    assert not [trace for trace in overlay if trace["name"].startswith("optimal solution")]
    # the verdict badges are the stored verdicts
    badges = browser.driver.find_elements(By.CSS_SELECTOR, "#compare-verdicts .badge")
    assert [badge.text for badge in badges] == [design.payload["verdict"], "not judged"]
    screenshot(browser, "compare")
    assert browser.get_logs() == []


def test_downloaded_table_csv_holds_the_store_values(browser, seeded):
    url, ids = seeded
    design, robust = load(url, ids["design"], ids["robust"])
    open_page(browser, f"/compare?runs={ids['design']},{ids['robust']}")
    browser.wait_for_element("#compare-table", timeout=PATIENCE)
    name = browser.driver.execute_script(
        "return document.querySelector('#compare-overlay .js-plotly-plot')"
        "._context.toImageButtonOptions.filename"
    )
    assert name.startswith("compare_web-case1-") and name.endswith("_states")
    target = downloaded(
        browser, f"{name.removesuffix('_states')}_table.csv", "#compare-table-button"
    )
    table = pd.read_csv(target, dtype=str, keep_default_na=False)
    labels = column_labels([design, robust])
    assert list(table.columns) == ["section", "item", "unit", *labels]
    values = {(row.section, row.item): row for row in table.itertuples(index=False)}
    for record, position in ((design, 3), (robust, 4)):
        assert values[("run", "run id")][position] == record.run_id
        for key, value in (record.payload.get("parameters") or {}).items():
            assert float(values[("parameter", key)][position]) == value
        for key, value in record.metrics.items():
            if key.startswith("margin_"):
                continue
            cell = values[("metric", key)][position]
            assert cell == MISSING if not np.isfinite(value) else float(cell) == value
    for key, entry in design.payload["verdicts"].items():
        margin = next(row for item, row in values.items() if item[1].startswith(f"{key} margin"))
        assert float(margin[3]) == entry["margin"] and margin[4] == MISSING
    # the table on the page has the same rows and cells (numbers to 6 digits)
    page = table_text(browser.driver, "compare-table")
    assert [row[:3] for row in page[1:]] == [list(row[:3]) for row in table.itertuples(index=False)]
    assert browser.get_logs() == []


@pytest.mark.parametrize("page", ["trajectories", "compare"])
def test_downloaded_trajectory_csv_is_the_stored_histories(browser, seeded, page):
    url, ids = seeded
    (record,) = load(url, ids["design"])
    runs = ids["design"] if page == "trajectories" else f"{ids['design']},{ids['demo-solve']}"
    open_page(browser, f"/{page}?runs={runs}")
    prefix = "trajectory" if page == "trajectories" else "compare"
    browser.wait_for_element(f"#{prefix}-trajectories-button", timeout=PATIENCE)
    if page == "trajectories":
        target = downloaded(
            browser, trajectory_file_name(record), "#trajectory-trajectories-button"
        )
        text = target.read_text()
    else:
        target = downloaded(browser, "trajectories-2-runs.zip", "#compare-trajectories-button")
        text = zipfile.ZipFile(target).read(trajectory_file_name(record)).decode()
    assert_csv_holds_the_stored_histories(text, record, ("closed_loop", "optimal"))
    assert browser.get_logs() == []


def test_a_shared_compare_url_reopens_the_view_in_a_fresh_browser(browser, seeded):
    url, ids = seeded
    (solve,) = load(url, ids["demo-solve"])
    open_page(browser, f"/compare?runs={ids['design']},{ids['demo-solve']},{ids['web-mk']}")
    browser.wait_for_element("#compare-table", timeout=PATIENCE)
    # choose the second run as the reference: the address follows
    browser.find_element("#compare-reference").click()
    option = f"//*[contains(@class, 'dash-dropdown-option')][contains(., '{run_label(solve)}')]"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, option))
    browser.driver.find_element(By.XPATH, option).click()
    wait_until(lambda: f"ref={ids['demo-solve']}" in browser.driver.current_url)
    shared = browser.driver.current_url
    wait_until(lambda: "Difference from" in browser.find_element("#compare-content").text)
    title = browser.driver.execute_script(
        "return document.querySelector('#compare-difference .js-plotly-plot').layout.title.text"
    )
    table = table_text(browser.driver, "compare-table")
    reference = reference_value(browser.driver)
    fresh = webdriver.Chrome(options=chrome_options(headless=True))
    try:
        fresh.delete_all_cookies()
        fresh.get(shared)
        wait_until(lambda: fresh.find_elements(By.CSS_SELECTOR, "#compare-table tbody tr"))
        assert table_text(fresh, "compare-table") == table
        assert reference_value(fresh) == reference
        assert (
            wait_until(
                lambda: fresh.execute_script(
                    "const p = document.querySelector('#compare-difference .js-plotly-plot');"
                    "return p && p.layout && p.layout.title.text"
                )
            )
            == title
        )
        assert fresh.current_url == shared
    finally:
        fresh.quit()


def test_choices_stay_in_the_address_and_the_top_bar(browser, seeded):
    _, ids = seeded
    open_page(browser, f"/trajectories?runs={ids['yoyo']}")
    browser.wait_for_element("#trajectory-table", timeout=PATIENCE)
    laws = browser.find_element("#nav-laws")
    wait_until(lambda: laws.get_attribute("href").endswith(f"/laws?runs={ids['yoyo']}"))
    assert browser.find_element("#nav-cases").get_attribute("href").endswith("/")
    # a second run picked in the picker: the address and the top-bar links follow
    browser.find_element("#trajectory-runs").click()
    search = browser.driver.find_element(By.CSS_SELECTOR, "input.dash-dropdown-search")
    search.send_keys("web-mk")
    option = "//*[contains(@class, 'dash-dropdown-option')]"
    option += "[contains(., 'web-mk')][contains(., 'simulate')]"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, option))
    browser.driver.find_element(By.XPATH, option).click()
    both = f"runs={ids['yoyo']},{ids['web-mk']}"
    wait_until(lambda: browser.driver.current_url.endswith(f"/trajectories?{both}"))
    wait_until(lambda: laws.get_attribute("href").endswith(f"/laws?{both}"))
    browser.find_element("#nav-compare").click()
    browser.wait_for_element("#compare-table", timeout=PATIENCE)
    assert browser.driver.current_url.endswith(f"/compare?{both}")
    assert browser.get_logs() == []


#: Each page opened on no runs: the element and text that say what to do.
EMPTY = {
    "trajectories": ("#page-notice", NO_RUNS),
    "compare": ("#compare-message", NO_RUNS),
    "laws": ("#page-notice", "no law runs chosen: pick fit, design or robustness runs above"),
    "web": ("#web-notice", "no FE run chosen: choose one above"),
    "export": ("#page-notice", "no fit runs chosen: pick fit runs above"),
}


@pytest.mark.parametrize("page", list(EMPTY))
def test_an_empty_page_says_what_to_do_and_draws_no_axes(browser, page):
    selector, text = EMPTY[page]
    open_page(browser, f"/{page}")
    browser.wait_for_contains_text(selector, text, timeout=PATIENCE)
    assert browser.driver.find_elements(By.CSS_SELECTOR, ".js-plotly-plot") == []
    assert browser.driver.find_elements(By.CSS_SELECTOR, ".dash-graph") == []
    screenshot(browser, f"{page}-empty")
    assert browser.get_logs() == []


def test_runs_with_nothing_to_draw_say_so_without_axes(browser, seeded):
    _, ids = seeded
    open_page(browser, f"/trajectories?runs={ids['robust']}")
    browser.wait_for_contains_text("#trajectory-notice", NOTHING_TO_DRAW, timeout=PATIENCE)
    assert browser.driver.find_elements(By.CSS_SELECTOR, ".js-plotly-plot") == []
    open_page(browser, f"/compare?runs={ids['fe']},{ids['design']}")
    message = browser.find_element("#compare-message").text
    assert "design run" in message and "FE runs compare with fe and simulate runs only" in message
    assert browser.driver.find_elements(By.CSS_SELECTOR, ".js-plotly-plot") == []
    assert browser.get_logs() == []


def test_figures_download_with_meaningful_names_as_png_and_svg(browser, seeded):
    url, ids = seeded
    (record,) = load(url, ids["fe"])
    name = figure_name("web", [record])
    assert name.startswith("web_fe-yoyo-") and name.endswith("-fe")  # case, edits, kind
    open_page(browser, f"/web?runs={ids['fe']}")
    browser.wait_for_element("#web-omega .js-plotly-plot", timeout=PATIENCE)
    names = browser.driver.execute_script(
        """return [...document.querySelectorAll('.js-plotly-plot')].map(
            (plot) => [plot._context.toImageButtonOptions.filename,
                       plot._context.toImageButtonOptions.format,
                       plot._context.displaylogo,
                       plot.querySelectorAll('[data-title="Download plot as SVG"]').length]);"""
    )
    assert sorted(names) == [
        [f"{name}_deployment", "png", False, 1],
        [f"{name}_omega", "png", False, 1],
    ]
    target = browser.download_folder / f"{name}_omega.svg"
    target.unlink(missing_ok=True)
    browser.driver.execute_script(
        "document.querySelector('#web-omega [data-title=\"Download plot as SVG\"]').click()"
    )
    wait_until(lambda: target.exists() and target.stat().st_size > 0, timeout=PATIENCE)
    assert target.read_text().startswith("<svg")
    # the play button sits below the x axis title, clear of every tick label and the slider's time
    overlaps = browser.driver.execute_script(
        """const boxes = (selector) => [...document.querySelectorAll(selector)]
            .map((element) => element.getBoundingClientRect());
        const buttons = boxes('#web-animation .updatemenu-button');
        const texts = boxes('#web-animation .xtick text, #web-animation .ytick text, '
                            + '#web-animation .slider-current-value');
        const overlap = (a, b) => a.left < b.right && b.left < a.right
                                  && a.top < b.bottom && b.top < a.bottom;
        return [buttons.length, texts.length,
                buttons.filter((b) => texts.some((t) => overlap(b, t))).length];"""
    )
    buttons, texts, covering = overlaps
    assert buttons == 2 and texts > 5 and covering == 0
    assert browser.get_logs() == []
