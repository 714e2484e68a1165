"""Dashboard page render times with 1,000 stored runs (issue 8: every page under 1 s).

Seeds two temporary SQLite stores with the real runs of the browser tests (simulations, a solve,
an FE run, a fit, a robustness study): the *baseline* store holds only those, the *full* store
also 1,000 filler runs.  One app serves both (``create_app`` re-targets its store); each repeat
opens a fresh headless Chromium per store and times every page as
``tests/app/test_dashboard_pages.py`` does (``page_timing.page_seconds``), each way from an empty
browser cache: *navigate*, the app loaded once and the pages visited by in-app navigation (top-bar
link, or a dcc.Link's history push for a page opened on runs), as users move between pages; and
*reload*, a full page load per visit.  Each way visits every page twice: the first visit loads the
page's scripts, the revisit has them.  Printed: the median seconds from navigation to the page's
drawn content per page, way and visit for both stores, the ratio full / baseline (1.0: the 1,000
runs cost nothing) and the 1-minute load average during each store's visits.

    .venv/bin/python benchmarks/bench_dashboard.py [--repeats 3] [--runs 1000]
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import tempfile
import threading
from pathlib import Path

from rich.console import Console
from rich.progress import track

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "app")]  # the seed imports tests.small_studies

import dashboard_seed  # noqa: E402  (shared with the browser tests)
import page_timing  # noqa: E402

from app.layout import PAGES  # noqa: E402
from app.main import create_app  # noqa: E402

PORT = 8071
#: The two ways a page is opened (page_timing.page_seconds).
WAYS = ("navigate", "reload")


def serve(app) -> None:
    """The app's Flask server on localhost in a daemon thread (as dash.testing does)."""
    from werkzeug.serving import make_server

    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    server = make_server("127.0.0.1", PORT, app.server, threaded=True)
    threading.Thread(target=server.serve_forever, daemon=True).start()


def visit_pages(ids: dict) -> dict[str, dict[str, list[float]]]:
    """{title: {way: [first, revisit]}} of every page in a fresh browser."""
    from selenium import webdriver

    driver = webdriver.Chrome(options=page_timing.chrome_options(headless=True))
    try:
        return page_timing.page_seconds(driver, f"http://127.0.0.1:{PORT}", PAGES, ids)
    finally:
        driver.quit()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--runs", type=int, default=1000, help="filler runs in the full store")
    args = parser.parse_args()
    os.environ.setdefault("SE_OFFLINE", "true")
    if not page_timing.have_chromium():
        raise SystemExit("error: chromium and chromium-driver are needed")
    err = Console(stderr=True)
    folder = Path(tempfile.mkdtemp(prefix="bench-dashboard-"))
    stores = {}
    for name, filler in (("baseline", 0), ("full", args.runs)):
        url = f"sqlite:///{folder / f'{name}.db'}"
        err.print(f"seeding the {name} store ({filler} filler runs + the real runs)")
        stores[name] = (url, dashboard_seed.seed_store(url, filler))
    app = create_app(stores["full"][0], cache_dir=folder / "cache")
    serve(app)
    samples = {name: [] for name in stores}
    loads = {name: [] for name in stores}
    for _ in track(range(args.repeats), description="visiting pages", console=err):
        for name, (url, ids) in stores.items():
            create_app(url)
            samples[name].append(visit_pages(ids))
            loads[name].append(os.getloadavg()[0])

    def median(name: str, title: str, way: str, visit: int) -> float:
        return statistics.median(sample[title][way][visit] for sample in samples[name])

    columns = [(way, visit) for way in WAYS for visit in (0, 1)]
    names = [f"{way[:3]} {('1st', 'rev')[visit]}" for way, visit in columns]
    print(f"Dashboard render seconds, median of {args.repeats} fresh browsers; full store: "
          f"{args.runs} filler runs + the real runs; base: the real runs only; nav: in-app "
          "navigation, rel: full page reload; 1st: first visit, rev: revisit")  # fmt: skip
    print(f"{'':14s}" + "".join(f"{'full ' + name:>13s}" for name in names)
          + "".join(f"{'base ' + name:>13s}" for name in names)
          + "".join(f"{'ratio ' + name:>14s}" for name in names))  # fmt: skip
    worst = {way: 0.0 for way in WAYS}
    for _, title in PAGES:
        full = [median("full", title, way, visit) for way, visit in columns]
        base = [median("baseline", title, way, visit) for way, visit in columns]
        for (way, _visit), value in zip(columns, full, strict=True):
            worst[way] = max(worst[way], value)
        ratios = [value / baseline for value, baseline in zip(full, base, strict=True)]
        print(f"{title:14s}" + "".join(f"{value:13.3f}" for value in full + base)
              + "".join(f"{value:14.2f}" for value in ratios))  # fmt: skip
    for way in WAYS:
        print(f"slowest page with {args.runs} runs, {way}: {worst[way]:.3f} s (target: under 1 s)")
    for name in stores:
        print(
            f"load average (1 min) during the {name} visits: "
            + ", ".join(f"{value:.2f}" for value in loads[name])
        )


if __name__ == "__main__":
    main()
