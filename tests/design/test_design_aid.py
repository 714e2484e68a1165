"""The design aid: recommended M̂ from a margin curve, the margin cut by too large scales."""

import pandas as pd
import pytest

from workbench.spinweb.design.design_aid import recommend_torque
from workbench.spinweb.design.families import family
from workbench.spinweb.design.robustness import RobustnessReport
from workbench.spinweb.design.statistics import wilson_interval


def _report(successes: dict[float, int], runs: int = 100) -> RobustnessReport:
    points = []
    for scale, count in successes.items():
        low, high = wilson_interval(count, runs)
        points.append(
            {
                "scale": scale,
                "success_rate": count / runs,
                "ci95_low": low,
                "ci95_high": high,
                "reversal_rate": 1 - count / runs,
                "runs": runs,
            }
        )
    return RobustnessReport(
        "ok", "", "mk-power", {}, 0.0, (0.0, 1.0), 0.0, (0.0, 1.0),
        {"delay": [], "scale": points}, pd.DataFrame(),
    )  # fmt: skip


@pytest.fixture(scope="module")
def law(power_reference, truth):
    return family("mk-power").law_for(list(truth.values()), power_reference.parameters)


def test_recommendation_is_the_least_robust_scale_plus_the_margin(law, power_reference):
    report = _report({0.5: 0, 1.0: 40, 1.5: 97, 2.0: 99, 3.0: 60})
    advice = recommend_torque(law, power_reference, report, target=0.85, safety_margin=0.25)
    assert advice.status == "ok" and advice.least_robust_scale == 1.5
    assert advice.torque_max_recommended == pytest.approx(1.875 * law.torque_max)
    assert "too large: at 3 x" in advice.message
    # the nominal runs behind the table: more M̂, more peak torque
    assert advice.table["nominal_torque_peak"].is_monotonic_increasing


def test_margin_is_cut_where_larger_scales_fail(law, power_reference):
    report = _report({1.0: 40, 1.5: 97, 2.0: 50})
    advice = recommend_torque(law, power_reference, report, target=0.85, safety_margin=0.25)
    assert advice.torque_max_recommended == pytest.approx(1.5 * law.torque_max)
    assert "margin is cut" in advice.message
    none = recommend_torque(law, power_reference, _report({1.0: 40}), target=0.85)
    assert none.status == "no_robust_scale" and none.torque_max_recommended is None
