"""The Evidence page in a real browser: on the seeded solve (Hager's problem) its five figures
hold the stored costates, Hamiltonian, switching function, mesh passes and final mesh, and the
explanation quotes the stored hamiltonian_variation; a solve without costates or mesh and a run
that is no solve say so in words; the Trajectories page links a solve to its evidence."""

from __future__ import annotations

from conftest import PATIENCE, screenshot
from dashboard_seed import load_run
from selenium.webdriver.common.by import By
from test_dashboard_laws import shown, table_cells
from test_dashboard_workflows import figure_data, open_page, wait_until

GRAPHS = (
    "evidence-costates",
    "evidence-hamiltonian",
    "evidence-switching",
    "evidence-convergence",
    "evidence-mesh",
)


def drawn(duo, graph_id: str) -> list[dict]:
    return wait_until(lambda: figure_data(duo, graph_id), timeout=PATIENCE)


def graph_count(duo) -> int:
    return len(duo.driver.find_elements(By.CSS_SELECTOR, "#evidence-content .dash-graph"))


def test_the_seeded_solve_shows_its_evidence_from_the_store(browser, seeded):
    url, ids = seeded
    record = load_run(url, ids["solve"])
    frame = record.trajectories["main"]
    summary = record.payload["summary"]
    open_page(browser, f"/evidence?runs={ids['solve']}")
    traces = {graph: drawn(browser, graph) for graph in GRAPHS}
    assert graph_count(browser) == len(GRAPHS)
    (costate,) = traces["evidence-costates"]
    assert costate["y"] == frame["costate_x"].tolist()
    (hamiltonian,) = traces["evidence-hamiltonian"]
    assert hamiltonian["y"] == frame["hamiltonian"].tolist()
    switching = [t for t in traces["evidence-switching"] if t["name"] == "main"]
    assert [t["y"] for t in switching] == [frame["switching_u"].tolist(), frame["u"].tolist()]
    objective, error = traces["evidence-convergence"]
    assert objective["x"] == [item["nodes"] for item in summary["mesh_history"]]
    assert error["y"] == [item["max_error"] for item in summary["mesh_history"]]
    (mesh,) = traces["evidence-mesh"]
    assert mesh["y"] == summary["phases"][0]["degrees"]
    text = browser.find_element("#evidence-hamiltonian-text").text
    assert f"Here it is {record.metrics['hamiltonian_variation']:.3g}," in text
    assert "corner of the control" in text and "max_error" in text
    (row,) = table_cells(browser, "evidence-hamiltonian-table")
    assert row[0] == "main" and row[-1] == shown(record.metrics["hamiltonian_variation"])
    # Hager's control is unbounded: no bound arc to judge
    assert browser.find_elements("#evidence-arcs") == []
    assert "every arc is interior" in browser.find_element("#evidence-content").text
    screenshot(browser, "evidence")
    assert browser.get_logs() == []


def test_a_solve_without_costates_or_mesh_says_so(browser, seeded):
    """The stand-in solve stores the closed loop's histories only (no costates, no summary)."""
    open_page(browser, f"/evidence?runs={seeded[1]['demo-solve']}")
    note = browser.wait_for_element("#evidence-no-costates", timeout=PATIENCE).text
    assert "stores no costates" in note
    assert "Mesh not stored for this run" in browser.find_element("#evidence-no-mesh").text
    assert "No mesh passes stored" in browser.find_element("#evidence-content").text
    assert graph_count(browser) == 0
    assert browser.get_logs() == []


def test_a_run_that_is_no_solve_gets_a_message_not_axes(browser, seeded):
    open_page(browser, f"/evidence?runs={seeded[1]['yoyo']}")
    message = browser.wait_for_element("#evidence-message", timeout=PATIENCE).text
    assert message.endswith(
        "is a simulate run: optimality evidence exists for solves only; choose a solve above."
    )
    assert graph_count(browser) == 0
    screenshot(browser, "evidence-empty")
    from app.pages.evidence import NO_SOLVE  # the page registers itself with the app

    open_page(browser, "/evidence")
    assert browser.find_element("#evidence-message").text == NO_SOLVE
    assert browser.get_logs() == []


def test_trajectories_links_a_solve_to_its_evidence(browser, seeded):
    run_id = seeded[1]["solve"]
    open_page(browser, f"/trajectories?runs={run_id}")
    link = browser.wait_for_element(f"#trajectory-solve a[href='/evidence?runs={run_id}']")
    link.click()
    wait_until(lambda: browser.find_element("h2").text == "Evidence", timeout=PATIENCE)
    assert drawn(browser, "evidence-costates")
    assert browser.get_logs() == []


def test_choosing_a_solve_redraws_the_page_and_keeps_it_in_the_url(browser, seeded):
    ids = seeded[1]
    open_page(browser, f"/evidence?runs={ids['demo-solve']}")
    browser.wait_for_element("#evidence-no-costates", timeout=PATIENCE)
    browser.find_element("#evidence-run").click()
    browser.find_element("input.dash-dropdown-search").send_keys("hager")
    option = "//*[contains(@class, 'dash-dropdown-option')][contains(normalize-space(), 'hager')]"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, option))
    browser.driver.find_element(By.XPATH, option).click()
    (costate,) = drawn(browser, "evidence-costates")
    stored = load_run(seeded[0], ids["solve"]).trajectories["main"]
    assert costate["y"] == stored["costate_x"].tolist()
    search = f"?runs={ids['solve']}"
    wait_until(lambda: browser.driver.execute_script("return location.search") == search)
    assert browser.get_logs() == []
