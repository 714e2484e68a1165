"""The issue's main workflow end to end in a real browser: open web case 1 on the Cases page,
solve it on the Run page, design two laws to it on the Laws page (mk-power and mk-modified,
least effort, both on the stored solve), compare them with the optimum on the Compare page,
read the verdicts, and download the comparison table and a trajectory CSV, checked against
the store."""

from __future__ import annotations

import numpy as np
import pandas as pd
from conftest import PATIENCE, screenshot
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from test_dashboard_compare import assert_csv_holds_the_stored_histories, downloaded, load
from test_dashboard_workflows import choose_case, figure_data, open_page, wait_until

from app.compare_data import MISSING, column_labels
from app.downloads import trajectory_file_name
from app.figures import figure_name
from app.verdicts import verdict_of

#: A solve of web case 1 (mesh refinement) or a design can take minutes on a loaded machine.
JOB_PATIENCE = 6 * PATIENCE


def run_id_in_url(duo, page: str, other_than: tuple[str, ...] = ()) -> str:
    """The run id of ``/page?runs=ID`` once the browser is there (an id not in ``other_than``)."""

    def landed():
        url = duo.driver.current_url
        if f"/{page}?runs=" not in url:
            return None
        run_id = url.split("runs=")[1].split("&")[0].split(",")[0]
        return run_id if run_id not in other_than else None

    return wait_until(landed, timeout=JOB_PATIENCE, step=0.5)


def design(duo, law: str, before: tuple[str, ...]) -> str:
    """Design ``law`` (least effort) to the current case with the Laws page's action."""
    duo.find_element("#nav-laws").click()
    duo.wait_for_contains_text("#laws-design-case", "web-case1", timeout=PATIENCE)
    duo.find_element("#laws-design-law").click()
    option = f"//label[contains(@class, 'dash-dropdown-option')][normalize-space()='{law}']"
    wait_until(lambda: duo.driver.find_elements(By.XPATH, option))
    duo.driver.find_element(By.XPATH, option).click()
    duo.driver.switch_to.active_element.send_keys(Keys.ESCAPE)  # close the list if still open
    wait_until(lambda: not duo.driver.find_elements(By.XPATH, option))
    assert duo.find_element("#laws-design-law").text.strip() == law
    effort = "//*[@id='laws-design-objective']//input[@value='effort']"
    assert duo.driver.find_element(By.XPATH, effort).is_selected()  # the default objective
    launch = duo.find_element("#laws-design-launch")
    launch.click()
    wait_until(lambda: launch.get_attribute("disabled"), timeout=PATIENCE)
    return run_id_in_url(duo, "laws", before)


def test_solve_design_two_laws_compare_and_take_the_results_away(browser, seeded):
    url, _ = seeded
    open_page(browser, "/")
    choose_case(browser, "cases/web-case1.toml")
    browser.wait_for_contains_text("#case-status", "web-case1 (web-ocp) is valid", timeout=PATIENCE)
    browser.find_element("#nav-run").click()
    browser.wait_for_contains_text("#run-case", "web-case1", timeout=PATIENCE)
    solve_choice = "//input[@type='radio'][@value='solve']"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, solve_choice))
    browser.driver.find_element(By.XPATH, solve_choice).click()
    browser.find_element("#run-launch").click()
    solve_id = run_id_in_url(browser, "trajectories")
    power_id = design(browser, "mk-power", (solve_id,))
    modified_id = design(browser, "mk-modified", (solve_id, power_id))
    solve, power, modified = load(url, solve_id, power_id, modified_id)
    assert solve.kind == "solve" and solve.case_name == "web-case1" and solve.success
    for record, law in ((power, "mk-power"), (modified, "mk-modified")):
        assert record.kind == "design" and record.payload["law"] == law
        assert record.options["solve_run_id"] == solve_id  # designed on the stored solve
    runs = [solve, power, modified]

    open_page(browser, f"/compare?runs={solve_id},{power_id},{modified_id}")
    browser.wait_for_element("#compare-table", timeout=PATIENCE)
    badges = browser.driver.find_elements(By.CSS_SELECTOR, "#compare-verdicts .badge")
    assert [badge.text for badge in badges] == [verdict_of(record) for record in runs]
    assert [verdict_of(record) for record in runs[1:]] == [
        record.payload["verdict"] for record in runs[1:]
    ]
    overlay = wait_until(lambda: figure_data(browser, "compare-overlay"), timeout=PATIENCE)
    # the optimum is drawn once: the solve itself, no dashed copy from either design
    assert not [trace for trace in overlay if trace["name"].startswith("optimal solution")]
    assert {trace["name"].split(" · ")[-1] for trace in overlay} >= {"closed_loop"}
    difference = wait_until(lambda: figure_data(browser, "compare-difference"), timeout=PATIENCE)
    assert len({trace["name"] for trace in difference}) == 2  # each design minus the solve
    screenshot(browser, "main-workflow-compare")

    name = f"{figure_name('compare', runs)}_table.csv"
    table = pd.read_csv(
        downloaded(browser, name, "#compare-table-button"), dtype=str, keep_default_na=False
    )
    labels = column_labels(runs)
    assert list(table.columns) == ["section", "item", "unit", *labels]
    cells = {(row.section, row.item): row for row in table.itertuples(index=False)}
    for position, record in enumerate(runs, start=3):
        assert cells[("run", "run id")][position] == record.run_id
        assert cells[("run", "verdict")][position] == verdict_of(record)
        for key, value in (record.payload.get("parameters") or {}).items():
            assert float(cells[("parameter", key)][position]) == value
        for key, value in record.metrics.items():
            if not key.startswith("margin_"):
                cell = cells[("metric", key)][position]
                assert cell == MISSING if not np.isfinite(value) else float(cell) == value
        for key, entry in (record.payload.get("verdicts") or {}).items():
            margin = next(row for item, row in cells.items() if item[1].startswith(f"{key} margin"))
            assert float(margin[position]) == entry["margin"]
    assert {cells[("parameter", "omega_f")][3], cells[("parameter", "omega_f")][4]} == {MISSING}

    open_page(browser, f"/laws?runs={modified_id}")
    browser.wait_for_element("#laws-trajectories-button", timeout=PATIENCE)
    text = downloaded(
        browser, trajectory_file_name(modified), "#laws-trajectories-button"
    ).read_text()
    assert_csv_holds_the_stored_histories(text, modified, ("closed_loop", "optimal"))
    assert browser.get_logs() == []
