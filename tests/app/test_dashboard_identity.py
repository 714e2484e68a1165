"""Names and identity in the browser: legends of the Trajectories and Laws pages name runs by
their labels, never by a bare run id; the Runs grid shows each run's label, law and verdict;
every field of web case 1's form shows its schema unit and help, closed sets are dropdowns of
the schema's choices; an edited case downloads as TOML that the CLI loads to the same data, and
saves under a new name that the case choice lists."""

from __future__ import annotations

import re

from conftest import PATIENCE, screenshot
from dashboard_seed import load_run
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from test_dashboard_workflows import (
    choose_case,
    field,
    figure_data,
    open_page,
    set_text,
    wait_until,
)

from app import casework
from app.labels import run_label
from app.run_table import verdict_text
from workbench.laws import LAWS
from workbench.numbers import case_json
from workbench.spinweb.case import load_case
from workbench.spinweb.patterns import PATTERNS
from workbench.store import open_store
from workbench.tomlfile import read_toml

CASE1 = "cases/web-case1.toml"
SAVED_NAME = "web-case1-low-omega"
RUN_ID = re.compile(r"(?<![0-9a-z])[0-9a-f]{8}(?![0-9a-z])")
FORM_ROWS = """
    return [...document.querySelectorAll('#case-form div.field')].map((row) => [
        row.querySelector('label').textContent,
        (row.querySelector('.field-unit') || {}).textContent || '',
        row.title,
    ]);
"""


def _open_case1(duo) -> None:
    open_page(duo, "/")
    choose_case(duo, CASE1)
    duo.wait_for_contains_text("#case-status", "web-case1 (web-ocp) is valid", timeout=PATIENCE)


def _session_case(duo) -> dict | None:
    return duo.driver.execute_script(
        "return JSON.parse(window.sessionStorage.getItem('current-case'))"
    )


def _choices(duo, section: str, label: str) -> list[str]:
    """The options of the form's dropdown ``section``.``label`` (opened, read, closed)."""
    row = f"//fieldset[legend='{section}']//div[@class='field'][label[text()='{label}']]"
    duo.driver.find_element(By.XPATH, f"{row}//div[contains(@class, 'dash-dropdown')]").click()
    option = "//label[contains(@class, 'dash-dropdown-option')]"
    options = wait_until(lambda: duo.driver.find_elements(By.XPATH, option))
    texts = [element.text.strip() for element in options]
    duo.driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ESCAPE)
    return texts


def test_legends_of_trajectories_and_laws_never_show_a_run_id(browser, seeded):
    url, ids = seeded
    runs = [ids[name] for name in ("design", "fit", "yoyo", "web-mk")]
    open_page(browser, f"/trajectories?runs={','.join(runs)}")
    traces = wait_until(lambda: figure_data(browser, "trajectory-figure"), timeout=PATIENCE)
    names = {trace["name"] for trace in traces}
    assert not [name for name in names if RUN_ID.search(name)]
    for run_id in runs:
        assert any(name.startswith(run_label(load_run(url, run_id))) for name in names)
    open_page(browser, f"/laws?runs={ids['fit']},{ids['design']}")
    traces = wait_until(lambda: figure_data(browser, "laws-figure"), timeout=PATIENCE)
    names = {trace["name"] for trace in traces}
    assert names and not [name for name in names if RUN_ID.search(name)]
    assert f"{run_label(load_run(url, ids['design']))} · closed_loop" in names
    assert browser.get_logs() == []


def test_runs_grid_shows_label_law_and_verdict_with_the_run_id_as_detail(browser, seeded):
    url, ids = seeded
    open_page(browser, "/runs")
    for name in ("design", "fit", "yoyo"):
        record = load_run(url, ids[name])
        row = f'#runs-grid .ag-row[row-id="{ids[name]}"]'
        browser.wait_for_element(f'{row} [col-id="label"]', timeout=PATIENCE)
        cells = {
            column: browser.find_element(f'{row} [col-id="{column}"]').text
            for column in ("label", "law", "verdict", "run_id")
        }
        payload = record.payload
        assert cells == {
            "label": run_label(record),
            "law": payload.get("law") or "",
            "verdict": verdict_text(payload.get("verdict"), payload.get("verdicts"), record.status),
            "run_id": ids[name],
        }
    design_verdict = browser.find_element(
        f'#runs-grid .ag-row[row-id="{ids["design"]}"] [col-id="verdict"]'
    ).text
    assert design_verdict.startswith(load_run(url, ids["design"]).payload["verdict"] + " · ")
    headers = browser.driver.execute_script(
        "return [...document.querySelectorAll('#runs-grid .ag-header-cell[col-id]')]"
        ".map((cell) => cell.getAttribute('col-id'))"
    )
    columns = [name for name in headers if not name.startswith("ag-Grid-")]  # the tick column
    assert columns[0] == "label" and "run_id" in columns
    screenshot(browser, "runs-grid")
    assert browser.get_logs() == []


def test_every_field_of_web_case1_shows_its_schema_unit_and_help(browser):
    _open_case1(browser)
    assert browser.find_element("#case-save-status").text == ""
    rows = browser.driver.execute_script(FORM_ROWS)
    fields = casework.editable_fields(casework.read_catalogue_case(CASE1))
    sections = list(dict.fromkeys(f.section for f in fields))  # one fieldset per section
    fields.sort(key=lambda f: sections.index(f.section))
    assert rows == [[f.label, f"[{f.doc.unit}]", f.doc.help] for f in fields]
    assert all(re.fullmatch(r"\[.+\]", unit) for _, unit, _ in rows)
    assert dict((label, unit) for label, unit, _ in rows)["omega_min"] == "[rad/s]"
    # closed sets are dropdowns of the registries' names
    assert _choices(browser, "model", "pattern") == sorted(PATTERNS)
    assert _choices(browser, "ocp", "guess_law") == sorted(LAWS)
    screenshot(browser, "cases-web-case1")
    assert browser.get_logs() == []


def test_an_edited_case_downloads_as_toml_and_saves_under_a_new_name(browser, seeded):
    url, _ = seeded
    target = browser.download_folder / "web-case1.toml"
    target.unlink(missing_ok=True)
    _open_case1(browser)
    value, _ = field(browser, "omega_min")
    set_text(value, "0.2")
    edited = casework.apply_edits(
        casework.read_catalogue_case(CASE1), {"parameters/omega_min/value": ("0.2", False)}
    )
    wait_until(lambda: (_session_case(browser) or {}).get("data") == case_json(edited))
    assert _session_case(browser)["valid"]
    browser.find_element("#case-download-button").click()
    wait_until(lambda: target.exists() and target.stat().st_size > 0, timeout=PATIENCE)
    assert read_toml(target) == case_json(edited)
    assert load_case(target).parameters.omega_min == 0.2
    name = browser.find_element("#case-save-name")
    name.send_keys(SAVED_NAME)
    browser.find_element("#case-save").click()
    browser.wait_for_contains_text("#case-save-status", f"saved as {SAVED_NAME}", timeout=PATIENCE)
    browser.wait_for_contains_text("#case-choice", f"saved: {SAVED_NAME}", timeout=PATIENCE)
    wait_until(lambda: field(browser, "name")[0].get_attribute("value") == SAVED_NAME)
    store = open_store(url)
    saved = dict((name, case_hash) for case_hash, name in store.saved_cases())
    definition = store.case_definitions([saved[SAVED_NAME]])[saved[SAVED_NAME]]
    store.close()
    assert definition["case"]["name"] == SAVED_NAME
    assert definition["parameters"]["omega_min"]["value"] == 0.2
    assert _session_case(browser)["label"] == f"saved:{saved[SAVED_NAME]}"
    # a second save under a shipped case's name is refused with a one-line error
    name.send_keys(Keys.CONTROL, "a")
    name.send_keys("web-case1")
    browser.find_element("#case-save").click()
    browser.wait_for_contains_text("#case-save-status", "'web-case1' is taken", timeout=PATIENCE)
    screenshot(browser, "cases-saved-case")
    assert browser.get_logs() == []
