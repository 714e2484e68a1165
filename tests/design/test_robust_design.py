"""The robust design of the modified MK-law on web case 1: screened steps, the chosen step."""

from pathlib import Path

import pytest
from scipy.stats import binomtest

from workbench.spinweb.design.pipeline import reference_from_case
from workbench.spinweb.design.robust_design import RobustDesignOptions, robust_design
from workbench.spinweb.requirements import case_requirements
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"

pytestmark = pytest.mark.slow


def test_the_robust_design_is_the_least_tightening_whose_wilson_bound_reaches_p():
    """40 samples, p = 0.15 (reachable on them): the steps the early screen rejects could not
    reach p even if every sample it passed succeeded; the chosen step's bound, recomputed from
    its own table, reaches p, and every smaller tightening tried falls short."""
    data = read_toml(CASES / "web-case1.toml")
    reference = reference_from_case(data, "web-case1.toml")
    options = RobustDesignOptions(samples=40, probability=0.15, bisections=0)
    outcome = robust_design("mk-modified", reference, case_requirements(data), options)
    assert outcome.status == "pass", outcome.message
    chosen = outcome.chosen
    successes = int(chosen.report.table["success"].sum())
    wilson = binomtest(successes, 40).proportion_ci(0.95, method="wilson")
    assert chosen.lower_bound == pytest.approx(wilson.low, abs=1e-12)
    assert chosen.lower_bound >= 0.15 and chosen.design.success
    screened = [step for step in outcome.steps if step.report is None]
    assert screened and all(step.lower_bound_at_most < 0.15 for step in screened)
    for step in outcome.steps:
        if step.report is not None:  # the screen's failures are among the full run's
            assert step.early_failures <= 40 - int(step.report.table["success"].sum())
        if step.share < chosen.share:
            assert not step.lower_bound >= 0.15
