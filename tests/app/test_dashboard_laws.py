"""The Laws page on judged laws: the design run's name, pass/fail badge and verdict table as
stored, legends naming the law, the optimum drawn once, the requirement limits on the ω and
torque rows, the trade-off front, and "design to this case" launching a design job whose run
opens on the page."""

from __future__ import annotations

import copy

import pytest
from conftest import PATIENCE, screenshot
from dashboard_seed import DESIGN_DEMO, load_run
from selenium.webdriver.common.by import By
from test_dashboard_workflows import choose_case, figure_data, open_page, wait_until

from app.figures import OPTIMAL_LINE, overlay_figure
from app.law_views import front_frame, laws_comparison
from app.verdicts import NOT_JUDGED, verdict_rows

#: The verdict table's columns, in order (app.verdicts.verdict_rows).
COLUMNS = ["requirement", "description", "value", "limit", "margin", "unit", "pass"]


def shown(value) -> str:
    """A number as the page's tables write it (app.layout.table)."""
    return "" if value is None else f"{value:.6g}" if isinstance(value, float) else str(value)


def table_cells(duo, table_id: str) -> list[list[str]]:
    script = """
        const rows = document.querySelectorAll('#' + arguments[0] + ' tbody tr');
        return [...rows].map((row) => [...row.cells].map((cell) => cell.textContent));
    """
    return duo.driver.execute_script(script, table_id)


def optimum_traces(traces: list[dict], axis: str = "y") -> list[dict]:
    return [t for t in traces if t["name"].startswith("optimal solution") and t["yaxis"] == axis]


def limit_trace(traces: list[dict], name: str) -> dict:
    """The design's limit line ``name`` (suffixed with its case when the fit has limits too)."""
    (trace,) = [t for t in traces if t["name"] in (name, f"{name} · web-case1")]
    return trace


def test_design_run_shows_its_badge_verdicts_law_name_optimum_and_limits(browser, seeded):
    url, ids = seeded
    design, fit = load_run(url, ids["design"]), load_run(url, ids["fit"])
    open_page(browser, f"/laws?runs={ids['fit']},{ids['design']}")
    browser.wait_for_element("#laws-figure g.trace", timeout=PATIENCE)
    badge = browser.find_element(".design-panel .badge").text
    assert badge == design.payload["verdict"] == design.status
    fit_badge = browser.find_element(".fit-panel .badge").text
    assert fit_badge == (fit.payload.get("verdict") if "verdicts" in fit.payload else NOT_JUDGED)
    heading = browser.find_element(".design-panel h3").text
    assert heading.startswith("web-case1 · mk-modified design")
    cells = table_cells(browser, f"verdicts-{ids['design']}")
    verdicts = design.payload["verdicts"]
    assert [row[0] for row in cells] == list(verdicts)
    for row in cells:
        entry = verdicts[row[0]]
        assert row[COLUMNS.index("margin")] == shown(entry["margin"])
        assert row[COLUMNS.index("value")] == shown(entry["value"])
        assert row[COLUMNS.index("limit")] == shown(entry["limit"])
        assert row[COLUMNS.index("unit")] == entry["unit"]
        assert row[COLUMNS.index("pass")] == ("✔ pass" if entry["pass"] else "✘ fail")
    laws = table_cells(browser, "laws-table")
    assert [row[0] for row in laws] == ["spool fit", "mk-modified design"]
    traces = wait_until(lambda: figure_data(browser, "laws-figure"), timeout=PATIENCE)
    names = [trace["name"] for trace in traces]
    assert "web-case1 · mk-modified design · closed_loop" in names
    assert "spool-demo · spool fit · closed_loop" in names
    # one optimum per reference (the spool run, web case 1's), never one per law
    references = [r for r in (fit, design) if "optimal" in r.trajectories]
    assert len(optimum_traces(traces)) == len(references)
    limits = design.payload["requirements"]
    omega_min = limit_trace(traces, "ω_min (required)")
    assert omega_min["yaxis"] == "y" and omega_min["y"] == [limits["omega_min"]] * 2
    assert omega_min["x"] == [0.0, limits["final_time"]]
    torque_max = limit_trace(traces, "M_max (required)")
    assert torque_max["yaxis"] == "y2" and torque_max["y"] == [limits["torque_max"]] * 2
    name = "ω_f ± tolerance (required at t_f)"
    band = [t for t in traces if t["name"] in (name, f"{name} · web-case1")]
    target, tolerance = limits["omega_f"], limits["final_omega_tolerance"]
    assert [t["y"][0] for t in band] == pytest.approx(
        [target * (1 - tolerance), target * (1 + tolerance)], rel=1e-15
    )
    assert browser.driver.find_elements(By.CSS_SELECTOR, "#laws-front") == []
    screenshot(browser, "laws-design-verdicts")
    assert browser.get_logs() == []


def test_optimum_is_drawn_once_for_every_law_fitted_to_it(seeded):
    url, ids = seeded
    design = load_run(url, ids["design"])
    other = copy.deepcopy(design)
    other.run_id, other.payload["law"] = "f" * 32, "mk-power"
    figure = overlay_figure([design, other], ("omega", "torque"), limits=True)
    optimum = [t for t in figure.data if t.name.startswith("optimal solution")]
    assert [t.yaxis for t in optimum] == ["y", "y2"]
    assert all(t.line.color == OPTIMAL_LINE["color"] for t in optimum)
    assert all(t.line.dash == OPTIMAL_LINE["dash"] for t in optimum)
    closed = [t.name for t in figure.data if "closed_loop" in t.name and t.showlegend]
    assert closed == [
        "web-case1 · mk-modified design · closed_loop",
        "web-case1 · mk-power design · closed_loop",
    ]
    # one set of limits for both: drawn once, without a case suffix
    assert [t.name for t in figure.data if t.name.startswith("ω_min")] == ["ω_min (required)"]


def components(component):
    """Every component under ``component`` (a Dash component or a list of them)."""
    items = component if isinstance(component, list) else [component]
    for item in items:
        yield item
        children = getattr(item, "children", None)
        if isinstance(children, list) or hasattr(children, "children"):
            yield from components(children)


def test_a_design_front_is_drawn_from_its_payload_rows(seeded):
    """Layout only: the front's rows here are made up (a real front is eleven designs)."""
    url, ids = seeded
    design = copy.deepcopy(load_run(url, ids["design"]))
    design.trajectories.pop("front", None)
    levels = [-0.03, 0.0, 0.03]
    design.payload["front"] = [
        {
            "law": "mk-modified",
            "requirement": "omega_min",
            "level": level,
            "effort_ratio": 1.0 + level,
            "status": "pass",
        }
        for level in levels
    ]
    front = front_frame([design])
    assert list(front["level"]) == levels
    assert set(front["law"]) == {"web-case1 · mk-modified design"}
    (graph,) = [
        c for c in components(laws_comparison([design])) if getattr(c, "id", "") == "laws-front"
    ]
    (trace,) = graph.figure.data
    assert list(trace.x) == levels and list(trace.y) == [1.0 + level for level in levels]
    assert trace.name.startswith("web-case1 · mk-modified design")


def test_verdict_rows_are_empty_for_a_run_stored_before_verdicts(seeded):
    url, ids = seeded
    design = copy.deepcopy(load_run(url, ids["design"]))
    del design.payload["verdicts"]
    assert verdict_rows(design) == []


def test_design_to_this_case_runs_a_design_and_opens_it(browser, seeded):
    url, ids = seeded
    open_page(browser, "/")
    choose_case(browser, f"stored: {DESIGN_DEMO}")
    browser.wait_for_contains_text(
        "#case-status", f"{DESIGN_DEMO} (web-ocp) is valid", timeout=PATIENCE
    )
    browser.find_element("#nav-laws").click()
    browser.wait_for_contains_text("#laws-design-case", DESIGN_DEMO, timeout=PATIENCE)
    browser.find_element("#laws-design-law").click()
    option = "//label[contains(@class, 'dash-dropdown-option')][normalize-space()='mk-modified']"
    wait_until(lambda: browser.driver.find_elements(By.XPATH, option))
    browser.driver.find_element(By.XPATH, option).click()
    launch = browser.find_element("#laws-design-launch")
    launch.click()
    wait_until(lambda: launch.get_attribute("disabled"), timeout=PATIENCE)
    wait_until(lambda: "/laws?runs=" in browser.driver.current_url, timeout=180)
    run_id = browser.driver.current_url.split("runs=")[1]
    record = load_run(url, run_id)
    assert record.kind == "design" and record.case_name == DESIGN_DEMO
    assert record.options["law"] == "mk-modified"
    assert record.options["solve_run_id"] == ids["demo-solve"]  # the stored solve, no re-solve
    browser.wait_for_element("#laws-figure g.trace", timeout=PATIENCE)
    heading = browser.find_element(".design-panel h3").text
    assert heading.startswith(f"{DESIGN_DEMO} · mk-modified design")
    assert browser.find_element(".design-panel .badge").text == record.status
    traces = wait_until(lambda: figure_data(browser, "laws-figure"), timeout=PATIENCE)
    assert len(optimum_traces(traces)) == 1
    screenshot(browser, "laws-design-action")
    assert browser.get_logs() == []
