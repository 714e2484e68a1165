"""Issue 16: a password in a store URL is never shown by the dashboard.  A run stored before the
fix, with the URL in its options and its message, is opened on every page that can show it;
the password appears nowhere in the rendered pages."""

from __future__ import annotations

from test_dashboard_workflows import open_page, wait_until

from workbench.store import RunRecord, open_store
from workbench.tomlfile import read_toml

SECRET = "Hunter2-s3cr3t"
URL = f"postgresql://bob:{SECRET}@db.example.org:5432/runs"


def test_a_password_in_a_store_url_is_never_shown(browser, seeded):
    url, _ids = seeded
    case = read_toml("problems/cases/yoyo.toml")
    store = open_store(url)
    run_id = store.save(
        RunRecord(
            kind="simulate",
            case_name="old-run-with-a-url",
            case=case,
            options={"db": URL},
            status="error",
            message=f"OperationalError: could not connect to {URL}",
        )
    )
    store.close()
    for path in (f"/trajectories?runs={run_id}", "/runs", "/", "/run", f"/export?runs={run_id}"):
        open_page(browser, path)
        wait_until(lambda: browser.driver.find_elements("css selector", "h2"))
        source = browser.driver.page_source
        assert SECRET not in source, path
    open_page(browser, "/runs")
    wait_until(lambda: "old-run-with-a-url" in browser.driver.page_source)
    assert "bob:***@db.example.org" in browser.driver.page_source
    assert SECRET not in browser.driver.page_source
