"""The issue's browser workflows: an invalid parameter shows its message beside the field, a
launched simulation shows its ω(t) and appears in the runs table, two runs compare, an export
downloads with the fitted parameters in it."""

from __future__ import annotations

import time
import unicodedata

import numpy as np
import pytest
from conftest import PATIENCE, screenshot
from dashboard_seed import SPOOL_LAW, case_data
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from workbench.errors import InputError
from workbench.spinweb.case import load_case
from workbench.spinweb.design.table import read_table
from workbench.store import open_store


def open_page(duo, path: str) -> None:
    """Open a page with a fresh session (no current case left over from another test)."""
    duo.driver.get(duo.server_url + path)
    duo.driver.execute_script("window.sessionStorage.clear()")
    duo.driver.get(duo.server_url + path)
    duo.wait_for_element("h2", timeout=PATIENCE)


def field(duo, label: str):
    """The (input, message) pair of the case form's field ``label``."""
    row = duo.driver.find_element(By.XPATH, f"//div[@class='field'][label[text()='{label}']]")
    return row.find_element(By.TAG_NAME, "input"), row.find_element(By.CLASS_NAME, "field-message")


def set_text(element, text: str) -> None:
    element.send_keys(Keys.CONTROL, "a")
    element.send_keys(Keys.DELETE)
    element.send_keys(text, Keys.ENTER)


def wait_until(predicate, timeout: float = PATIENCE, step: float = 0.2):
    """The predicate's first true value, polled every ``step`` seconds for up to ``timeout``
    (generous: a test waits on its condition, never on the machine's speed)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise AssertionError(f"not reached within {timeout} s")


def figure_data(duo, graph_id: str) -> list[dict]:
    """The plotted traces of a dcc.Graph (names and x, y as plain lists)."""
    script = f"""
        const plot = document.querySelector('#{graph_id} .js-plotly-plot');
        if (!plot || !plot._fullData) return null;
        return plot._fullData.map(t => ({{name: t.name, yaxis: t.yaxis || 'y',
                                    x: Array.from(t.x || []), y: Array.from(t.y || [])}}));
    """
    return duo.driver.execute_script(script)


def test_invalid_parameter_shows_the_cli_message_beside_the_field(browser):
    open_page(browser, "/")
    browser.wait_for_element("#case-form fieldset", timeout=PATIENCE)
    value, message = field(browser, "web_mass")
    set_text(value, "-1")
    text = wait_until(lambda: message.text, timeout=PATIENCE)
    data = case_data("yoyo")
    data["parameters"]["web_mass"]["value"] = -1
    with pytest.raises(InputError) as expected:  # the CLI's loader on the same edit
        load_case(data)
    assert text == str(expected.value)
    assert "[parameters].web_mass" in text
    browser.wait_for_contains_text("#case-status", "invalid", timeout=PATIENCE)
    screenshot(browser, "workflow-invalid-parameter")
    set_text(value, "0.0")
    wait_until(lambda: message.text == "", timeout=PATIENCE)
    browser.wait_for_contains_text("#case-status", "is valid", timeout=PATIENCE)
    assert browser.get_logs() == []


def formula_text(duo) -> str:
    """The drawn formulas' text (their MathML's characters, NFKC-normalised, no spaces), one
    formula after another, separated by "|"."""
    script = """
        return [...document.querySelectorAll('#case-equations math')]
            .map((math) => math.textContent).join('|');
    """
    return "".join(unicodedata.normalize("NFKC", duo.driver.execute_script(script)).split())


#: What the page holds of MathML and of MathJax: formulas in the MathML namespace, a fraction
#: drawn taller than a letter (the browser lays MathML out), MathJax's scripts and elements.
MATH_STATE = """
const maths = [...document.querySelectorAll('#case-equations math')];
const height = (selector) => document.querySelector('#case-equations ' + selector)
    .getBoundingClientRect().height;
return {
    mathml: maths.length > 0 && maths.every(
        (math) => math.namespaceURI === 'http://www.w3.org/1998/Math/MathML'),
    fraction_over_letter: height('mfrac') / height('mi'),
    mathjax: performance.getEntriesByType('resource')
        .filter((entry) => /mathjax/i.test(entry.name)).length
        + document.querySelectorAll('mjx-container').length + (window.MathJax ? 1 : 0),
    scripts: document.querySelectorAll('#case-equations script').length,
    pwned: window.pwned === true,
};
"""


def test_equations_are_mathml_and_show_an_edited_value(browser):
    open_page(browser, "/")
    wait_until(lambda: formula_text(browser).endswith("|t=60s"), timeout=PATIENCE)
    state = browser.driver.execute_script(MATH_STATE)
    assert state["mathml"] and state["mathjax"] == 0
    assert state["fraction_over_letter"] > 1.5
    value, _ = field(browser, "t_end")
    set_text(value, "45")
    wait_until(lambda: formula_text(browser).endswith("|t=45s"), timeout=PATIENCE)
    assert "t=60s" not in formula_text(browser)
    assert browser.get_logs() == []


def test_hostile_text_in_a_formula_stays_text(browser):
    open_page(browser, "/")
    wait_until(lambda: formula_text(browser).endswith("|t=60s"), timeout=PATIENCE)
    value, _ = field(browser, "t_end")
    hostile = "</math><script>window.pwned=true</script><img src=x onerror=window.pwned=true>"
    set_text(value, hostile)
    wait_until(lambda: formula_text(browser).endswith("|t=" + "".join(hostile.split())))
    state = browser.driver.execute_script(MATH_STATE)
    assert state["scripts"] == 0 and not state["pwned"]
    assert browser.driver.find_elements(By.CSS_SELECTOR, "#case-equations img") == []
    set_text(value, "60")
    wait_until(lambda: formula_text(browser).endswith("|t=60s"), timeout=PATIENCE)


def choose_case(duo, label: str) -> None:
    """Pick ``label`` in the Cases page's dropdown (typed into its search box)."""
    duo.wait_for_element("#case-form fieldset", timeout=PATIENCE)
    duo.find_element("#case-choice").click()
    duo.find_element("input.dash-dropdown-search").send_keys(label.split(":")[-1].strip()[:12])
    option = "//label[contains(@class, 'dash-dropdown-option')]"
    option += f"[starts-with(normalize-space(), '{label}')]"
    wait_until(lambda: duo.driver.find_elements(By.XPATH, option))
    duo.driver.find_element(By.XPATH, option).click()


def test_a_stored_case_opens_in_the_editor(browser, seeded):
    open_page(browser, "/")
    choose_case(browser, "stored: web-mk")
    browser.wait_for_contains_text("#case-status", "web-mk (physics) is valid", timeout=PATIENCE)
    name, _ = field(browser, "name")
    assert name.get_attribute("value") == "web-mk"
    assert browser.get_logs() == []


def yoyo_omega(t: np.ndarray) -> np.ndarray:
    """REFERENCES §2 yo-yo: ω = ω₀ (c − ω₀² t²)/(c + ω₀² t²), c = 1 + J_hub/(m_c r²)."""
    p = case_data("yoyo")["parameters"]
    omega0, r = p["omega_0"]["value"], p["hub_radius"]["value"]
    c = 1 + p["hub_inertia"]["value"] / (p["corner_mass"]["value"] * r**2)
    return omega0 * (c - omega0**2 * t**2) / (c + omega0**2 * t**2)


def test_launched_simulation_shows_omega_and_enters_the_runs_table(browser):
    open_page(browser, "/")
    browser.wait_for_contains_text("#case-status", "yoyo (physics) is valid", timeout=PATIENCE)
    browser.find_element("#nav-run").click()
    browser.wait_for_contains_text("#run-case", "yoyo", timeout=PATIENCE)
    browser.find_element("#run-launch").click()
    wait_until(lambda: "/trajectories?runs=" in browser.driver.current_url, timeout=PATIENCE)
    run_id = browser.driver.current_url.split("runs=")[1]
    browser.wait_for_contains_text("#trajectory-table", "yoyo", timeout=PATIENCE)
    traces = wait_until(lambda: figure_data(browser, "trajectory-figure"), timeout=PATIENCE)
    omega = next(trace for trace in traces if trace["yaxis"] == "y")
    t, values = np.array(omega["x"]), np.array(omega["y"])
    assert len(t) > 5
    # the plotted ω(t) is the yo-yo's exact despin up to the hub reversal
    assert np.allclose(values, yoyo_omega(t), rtol=1e-6, atol=1e-6)
    screenshot(browser, "workflow-launched-simulation")
    browser.find_element("#nav-runs").click()
    first = '#runs-grid .ag-row[row-index="0"] [col-id="run_id"]'
    browser.wait_for_text_to_equal(first, run_id, timeout=PATIENCE)
    screenshot(browser, "workflow-runs-table")
    assert browser.get_logs() == []


def test_two_runs_compare(browser, seeded):
    ids = seeded[1]
    open_page(browser, "/runs")
    for name in ("yoyo", "web-mk"):
        row = f'#runs-grid .ag-row[row-id="{ids[name]}"]'
        browser.wait_for_element(row, timeout=PATIENCE)
        browser.find_element(f"{row} .ag-selection-checkbox input").click()
    link = browser.find_element("#runs-compare")
    wait_until(lambda: ids["web-mk"] in (link.get_attribute("href") or ""), timeout=PATIENCE)
    link.click()
    browser.wait_for_element("#compare-table tbody tr", timeout=PATIENCE)
    assert ids["yoyo"] in browser.driver.current_url and ids["web-mk"] in browser.driver.current_url
    traces = wait_until(lambda: figure_data(browser, "compare-overlay"), timeout=PATIENCE)
    names = {trace["name"] for trace in traces}
    assert {"yoyo · simulate · simulation", "web-mk · simulate · simulation"} <= names
    screenshot(browser, "workflow-compare")
    assert browser.get_logs() == []


@pytest.mark.parametrize("fmt", ["csv", "xlsx"])
def test_export_downloads_the_fitted_parameters(browser, seeded, fmt):
    url, ids = seeded
    target = browser.download_folder / f"control-laws.{fmt}"
    target.unlink(missing_ok=True)
    open_page(browser, f"/export?runs={ids['fit']}")
    browser.wait_for_element("#export-table", timeout=PATIENCE)
    browser.driver.find_element(By.XPATH, f"//label[normalize-space()='{fmt}']").click()
    browser.find_element("#export-download-button").click()
    wait_until(lambda: target.exists() and target.stat().st_size > 0, timeout=PATIENCE)
    table = read_table(target)
    assert list(table["fit_run_id"]) == [ids["fit"]]
    store = open_store(url)
    fitted = store.load(ids["fit"]).payload["parameters"]
    store.close()
    assert table.loc[0, "fitted"].split(";") == list(fitted)
    tolerance = 0.0 if fmt == "csv" else 1e-14  # CSV round-trips doubles; Excel keeps 15 digits
    for name, value in fitted.items():
        assert table.loc[0, name] == pytest.approx(value, rel=tolerance, abs=0)
        # the curve fit recovers the law that generated its reference run
        assert table.loc[0, name] == pytest.approx(SPOOL_LAW[name], rel=1e-3)
    assert browser.get_logs() == []


def test_a_running_job_shows_progress_and_cancels_without_storing(browser, seeded):
    url, _ = seeded
    store = open_store(url)
    solves_before = store.count(kind="solve", case="web-case1")  # the main workflow stores one
    store.close()
    open_page(browser, "/")
    choose_case(browser, "cases/web-case1.toml")
    browser.wait_for_contains_text("#case-status", "web-case1 (web-ocp) is valid", timeout=PATIENCE)
    browser.find_element("#nav-run").click()
    browser.wait_for_contains_text("#run-case", "web-case1", timeout=PATIENCE)
    solver = "//div[contains(@class, 'option-field')][label[text()='solver']]"
    solver += "//*[contains(@class, 'dash-dropdown')]"
    wait_until(lambda: browser.driver.find_element(By.XPATH, solver).text.strip() == "ipopt")
    launch, cancel = browser.find_element("#run-launch"), browser.find_element("#run-cancel")
    assert cancel.get_attribute("disabled")
    launch.click()
    # the job's first report ("starting solve ...", then the solver's mesh passes)
    status = lambda: browser.find_element("#run-status").text  # noqa: E731
    progress = wait_until(lambda: status().startswith("running: ") and status(), timeout=PATIENCE)
    assert "solve" in progress or "mesh pass" in progress
    wait_until(lambda: launch.get_attribute("disabled") and not cancel.get_attribute("disabled"))
    screenshot(browser, "workflow-running-job")
    cancel.click()
    wait_until(lambda: not launch.get_attribute("disabled"), timeout=PATIENCE)
    wait_until(lambda: status() == "cancelled: the job was stopped; nothing was stored")
    assert "/run" in browser.driver.current_url
    store = open_store(url)
    time.sleep(1.0)
    assert store.count(kind="solve", case="web-case1") == solves_before
    store.close()
    assert browser.get_logs() == []


def test_fe_animation_plays_pauses_and_scrubs_beside_the_stored_omega(browser, seeded):
    url, ids = seeded
    open_page(browser, f"/web?runs={ids['fe']}")
    browser.wait_for_element("#web-animation .scatterlayer .trace", timeout=PATIENCE)
    controls = browser.driver.execute_script(
        """const plot = document.querySelector('#web-animation .js-plotly-plot');
        return {buttons: plot.layout.updatemenus[0].buttons.map(b => b.label),
                steps: plot.layout.sliders[0].steps.length,
                frames: (plot._transitionData._frames || []).length};"""
    )
    assert controls["buttons"] == ["play", "pause"]
    assert controls["steps"] == controls["frames"] > 1
    store = open_store(url)
    history = store.load(ids["fe"]).trajectories["history"]
    store.close()
    traces = wait_until(lambda: figure_data(browser, "web-omega"), timeout=PATIENCE)
    omega = next(trace for trace in traces if trace["yaxis"] == "y")
    assert np.allclose(omega["x"], history["t"]) and np.allclose(omega["y"], history["omega"])
    screenshot(browser, "workflow-fe-animation")
    assert browser.get_logs() == []


def test_laws_page_shows_the_stored_rate_interval_and_margin_curves(browser, seeded):
    url, ids = seeded
    store = open_store(url)
    robust, fit = store.load(ids["robust"]), store.load(ids["fit"])
    store.close()
    open_page(browser, f"/laws?runs={ids['fit']},{ids['robust']}")
    browser.wait_for_element(".robust-panel .js-plotly-plot", timeout=PATIENCE)
    low, high = robust.payload["ci95"]
    rate = browser.find_element(".robust-rate").text
    assert f"success rate {100 * robust.payload['success_rate']:.1f} %" in rate
    assert f"95 % interval {100 * low:.1f} – {100 * high:.1f} %" in rate
    plots = browser.driver.find_elements(By.CSS_SELECTOR, ".robust-panel .js-plotly-plot")
    curves = [
        browser.driver.execute_script(
            "const t = arguments[0]._fullData[0]; return [Array.from(t.x), Array.from(t.y)];", plot
        )
        for plot in plots
    ]
    for axis, (x, y) in zip(("delay", "scale"), curves, strict=True):
        expected = sorted(robust.payload["margins"][axis], key=lambda row: row[axis])
        assert x == [row[axis] for row in expected]
        assert y == [row["success_rate"] for row in expected]
    text = browser.find_element(".fit-panel").text
    for name, value in fit.payload["parameters"].items():
        assert f"{name} {value:.6g}" in text
    screenshot(browser, "workflow-laws")
    assert browser.get_logs() == []
