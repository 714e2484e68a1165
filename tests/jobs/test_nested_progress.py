"""Progress reaches the launcher from every job kind the Run page offers, nested steps included:
the solve inside a fit, design or robust run reports its mesh passes (scaled into the outer
job's fraction), robust reports its simulations done / total, FE its steps."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from tests.small_studies import SMALL_ROBUSTNESS, SMALL_SAMPLES
from workbench.jobs import run_job

pytestmark = pytest.mark.slow

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
WEB_CASE = CASES / "web-case1.toml"
#: A small Monte-Carlo (tests/small_studies.py, as the dashboard seed's).
SMALL_ROBUST = {"samples": SMALL_SAMPLES, "mode": "curve", "robustness": SMALL_ROBUSTNESS}


def small_fe_case() -> dict:
    data = tomllib.loads((CASES / "fe-yoyo.toml").read_text())
    data["fe"].update(mesh_width=10.0, t_end=2.0, snapshots=8)
    return data


#: kind, case, options, source, texts that must appear (in this order) in the reports.
JOBS = {
    "simulate": ("simulate", CASES / "yoyo.toml", {}, "case", ["simulating", "simulated: "]),
    "solve": ("solve", WEB_CASE, {}, "case", ["mesh pass 0", "mesh pass 1"]),
    "fit": ("fit", WEB_CASE, {"mode": "curve"}, "case", ["fit: solve · mesh pass 1", "fit: "]),
    "design": ("design", WEB_CASE, {}, "case", ["design: solve · mesh pass 1", "design: "]),
    "robust": (
        "robust",
        WEB_CASE,
        SMALL_ROBUST,
        "case",
        ["robust: solve · mesh pass 1", "robust: fit · ", "robust: 40/40 simulations done"],
    ),
    "fe": ("fe", small_fe_case(), {}, str(CASES / "fe-yoyo.toml"), ["FE web", "fe: step "]),
}


@pytest.mark.parametrize("name", list(JOBS))
def test_progress_is_reported_non_decreasing_with_the_nested_steps(name):
    kind, case, options, source, texts = JOBS[name]
    calls: list[tuple[float, str]] = []
    record = run_job(kind, case, options, progress=lambda f, t: calls.append((f, t)), source=source)
    assert record.status not in ("invalid", "error"), record.message
    fractions = [fraction for fraction, _ in calls]
    assert len(calls) > 1
    assert all(0.0 <= fraction <= 1.0 for fraction in fractions)
    assert fractions == sorted(fractions)
    assert fractions[-1] == pytest.approx(1.0)
    lines = [text for _, text in calls]
    position = 0
    for text in texts:  # each expected text, after the previous one
        found = [i for i, line in enumerate(lines) if i >= position and text in line]
        assert found, f"{text!r} not reported after report {position}: {lines}"
        position = found[0]


def test_the_solve_inside_a_fit_fills_the_first_half_of_the_fit():
    calls: list[tuple[float, str]] = []
    record = run_job("fit", WEB_CASE, {"mode": "curve"}, progress=lambda f, t: calls.append((f, t)))
    assert record.status in ("pass", "fail"), record.message  # the law's verdict
    solve = [f for f, text in calls if text.startswith("fit: solve · mesh pass")]
    fit = [f for f, text in calls if not text.startswith("fit: solve · ")]
    assert solve and max(solve) <= 0.5 <= min(fit)
