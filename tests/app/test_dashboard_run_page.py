"""The Run page (issue 18): only the kinds the case fits, the job's options as fields with their
defaults, "fit or design to this solve" from a stored solve, live nested progress, and the run
states (a failed job stays on the page with a link to its stored run)."""

from __future__ import annotations

from conftest import PATIENCE, screenshot
from dashboard_seed import DESIGN_DEMO, load_run
from selenium.webdriver.common.by import By
from test_dashboard_workflows import choose_case, open_page, set_text, wait_until

from app.casework import RUN_KINDS_FOR
from app.job_forms import option_fields
from app.launch import STATES


def open_case_on_run_page(duo, label: str, name: str) -> None:
    open_page(duo, "/")
    choose_case(duo, label)
    duo.wait_for_contains_text("#case-status", f"{name} (", timeout=PATIENCE)
    duo.find_element("#nav-run").click()
    duo.wait_for_contains_text("#run-case", name, timeout=PATIENCE)


def offered_kinds(duo) -> list[str]:
    labels = duo.driver.find_elements(By.CSS_SELECTOR, "#run-kind label")
    return [label.text.strip() for label in labels]


def choose_kind(duo, kind: str) -> None:
    duo.driver.find_element(
        By.XPATH, f"//*[@id='run-kind']//label[normalize-space()='{kind}']"
    ).click()
    duo.wait_for_contains_text("#run-options-hint", f"{kind} options", timeout=PATIENCE)


def option_row(duo, name: str):
    xpath = f"//div[contains(@class, 'option-field')][label[text()='{name}']]"
    return duo.driver.find_element(By.XPATH, xpath)


def shown_value(duo, name: str):
    """What the option field ``name`` shows: a dropdown's text, a checkbox's state, an input's
    text."""
    row = option_row(duo, name)
    dropdowns = row.find_elements(By.CSS_SELECTOR, ".dash-dropdown")
    if dropdowns:
        return dropdowns[0].text.strip()
    boxes = row.find_elements(By.CSS_SELECTOR, "input[type='checkbox']")
    if boxes:
        return boxes[0].is_selected()
    return row.find_element(By.TAG_NAME, "input").get_attribute("value")


def expected_value(default):
    """What a field shows for a default: a bool as its checkbox, None as blank, else its text."""
    if isinstance(default, bool):
        return default
    return "" if default is None else str(default)


def status(duo) -> str:
    return duo.find_element("#run-status").text


def final_status(duo, timeout: float = 300) -> str:
    """The status line once the job ended (failed or done; done also leaves the page)."""

    def ended():
        if "/run" not in duo.driver.current_url:
            return "left the page"
        text = status(duo)
        return text if text.split(":")[0] in ("failed", "done") else None

    return wait_until(ended, timeout=timeout)


def test_a_web_ocp_case_offers_its_kinds_and_their_defaults(browser):
    open_case_on_run_page(browser, "cases/web-case1.toml", "web-case1")
    wait_until(lambda: offered_kinds(browser) == list(RUN_KINDS_FOR["web-ocp"]))
    assert "fe" not in offered_kinds(browser)
    for kind in ("solve", "fit", "design", "robust"):
        choose_kind(browser, kind)
        fields = option_fields(kind)
        assert fields, kind
        for field in fields:
            wait_until(lambda f=field: shown_value(browser, f.name) == expected_value(f.default))
            help_text = option_row(browser, field.name).find_element(By.CLASS_NAME, "field-help")
            assert help_text.text == field.help
    choose_kind(browser, "fit")
    screenshot(browser, "run")
    wait_until(lambda: browser.driver.current_url.endswith("/run?kind=fit"))
    browser.driver.get(browser.server_url + "/run?kind=robust")  # the session keeps the case
    browser.wait_for_contains_text("#run-options-hint", "robust options", timeout=PATIENCE)
    checked = browser.driver.find_element(By.CSS_SELECTOR, "#run-kind input:checked")
    assert checked.get_attribute("value") == "robust"
    assert browser.get_logs() == []


def test_the_run_page_without_a_case_offers_no_kind(browser):
    open_page(browser, "/run")
    browser.wait_for_contains_text("#run-case", "No current case", timeout=PATIENCE)
    assert offered_kinds(browser) == []
    screenshot(browser, "run-empty")
    browser.find_element("#run-launch").click()
    expected = "failed: not run: choose a case on the Cases page"
    wait_until(lambda: status(browser) == expected)
    assert browser.get_logs() == []


def test_a_fit_to_a_stored_solve_is_stored_with_that_solve(browser, seeded):
    url, ids = seeded
    solve = ids["demo-solve"]
    open_page(browser, f"/run?solve={solve[:8]}")
    browser.wait_for_contains_text("#run-case", DESIGN_DEMO, timeout=PATIENCE)
    wait_until(lambda: offered_kinds(browser) == list(RUN_KINDS_FOR["web-ocp"]))
    checked = browser.driver.find_element(By.CSS_SELECTOR, "#run-kind input:checked")
    assert checked.get_attribute("value") == "design"
    assert shown_value(browser, "solve_run_id") == solve  # the full id of the prefix
    choose_kind(browser, "fit")
    wait_until(lambda: shown_value(browser, "solve_run_id") == solve)
    browser.find_element("#run-launch").click()
    wait_until(lambda: "/laws?runs=" in browser.driver.current_url, timeout=300)
    record = load_run(url, browser.driver.current_url.split("runs=")[1])
    assert record.kind == "fit" and record.case_name == DESIGN_DEMO
    assert record.options["solve_run_id"] == solve and record.parent == solve
    assert browser.get_logs() == []


def test_a_solve_links_to_a_fit_or_design_to_it(browser, seeded):
    _, ids = seeded
    open_page(browser, f"/trajectories?runs={ids['demo-solve']}")
    link = browser.driver.find_element(By.LINK_TEXT, "Fit or design a law to this solve")
    assert link.get_attribute("href").endswith(f"/run?solve={ids['demo-solve']}")


def test_progress_of_the_solve_inside_a_fit_is_live(browser, seeded):
    url, _ = seeded
    open_case_on_run_page(browser, "cases/web-case1.toml", "web-case1")
    choose_kind(browser, "fit")
    mode = option_row(browser, "mode").find_element(By.CSS_SELECTOR, ".dash-dropdown")
    mode.click()
    option = "//label[contains(@class, 'dash-dropdown-option')][normalize-space()='curve']"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, option))
    browser.driver.find_element(By.XPATH, option).click()
    browser.find_element("#run-launch").click()
    seen: list[str] = []

    def finished():
        if "/laws?runs=" in browser.driver.current_url:
            return True
        text = status(browser)
        if text and (not seen or seen[-1] != text):
            seen.append(text)
        return False

    wait_until(finished, timeout=300, step=0.1)
    states = {text.split(":")[0] for text in seen}
    assert states <= set(STATES) and "running" in states, seen
    assert any(text.startswith("running: fit: solve · mesh pass") for text in seen), seen
    assert len([text for text in seen if text.startswith("running")]) > 1, seen
    record = load_run(url, browser.driver.current_url.split("runs=")[1])
    assert record.kind == "fit" and record.options == {"mode": "curve"}
    assert browser.get_logs() == []


def test_a_failed_job_stays_on_the_run_page_with_its_stored_run(browser, seeded):
    url, _ = seeded
    open_case_on_run_page(browser, "cases/web-case2.toml", "web-case2")
    wait_until(lambda: shown_value(browser, "solver") == "ipopt")
    budget = option_row(browser, "max_seconds").find_element(By.TAG_NAME, "input")
    set_text(budget, "0.01")
    browser.find_element("#run-launch").click()
    text = final_status(browser)
    assert text.startswith("failed: solve not_converged: time budget of 0.01 s"), text
    assert "/run" in browser.driver.current_url
    link = browser.driver.find_element(By.CSS_SELECTOR, "#run-status a")
    run_id = link.get_attribute("href").split("runs=")[1]
    record = load_run(url, run_id)
    assert record.kind == "solve" and record.status == "not_converged"
    assert record.options == {"max_seconds": 0.01}
    assert link.text == f"open the stored failed run {run_id[:8]}"
    screenshot(browser, "run-failed")
    assert browser.get_logs() == []
