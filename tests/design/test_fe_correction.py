"""The FE correction's targets on the analytical final rate, on known maps x ↦ y(x)."""

import numpy as np
import pytest

from workbench.spinweb.design.fe_correction import MAX_TARGET_STEP, correction_targets

OMEGA_F = 0.9425
BAND = 0.01


def iterate(fe_final, x0: float, steps: int, count: int = 1) -> list[list[float]]:
    """The FE final rates y(x) of each round: the start, then ``steps`` rounds of ``count``."""
    pairs = [(x0, fe_final(x0))]
    rounds = [[pairs[0][1]]]
    for _ in range(steps):
        _, targets = correction_targets(OMEGA_F, BAND, pairs, count)
        found = [(x, fe_final(x)) for x in targets]
        pairs.extend(found)
        rounds.append([y for _, y in found])
    return rounds


def test_a_unit_slope_offset_is_corrected_in_one_step():
    rounds = iterate(lambda x: x - 0.06, 0.933, 1)
    assert rounds[-1][0] == pytest.approx(OMEGA_F, rel=1e-12)


def test_an_affine_map_is_solved_by_the_second_step():
    """Slope 0.5 (as measured on fe-arms): the first step lands halfway, the fitted line exactly."""
    rounds = iterate(lambda x: 0.5 * x + 0.41, 0.933, 2)
    first, second = rounds[1][0], rounds[2][0]
    assert abs(first - OMEGA_F) == pytest.approx(0.5 * abs(rounds[0][0] - OMEGA_F), rel=1e-9)
    assert second == pytest.approx(OMEGA_F, rel=1e-12)


def test_two_candidates_straddle_the_target_across_half_the_band_each_way():
    """On y = 0.5 x + 0.41 the two candidates of the second round land at ω_f (1 ∓ band/2)."""
    rounds = iterate(lambda x: 0.5 * x + 0.41, 0.933, 2, count=2)
    assert np.array(rounds[2]) == pytest.approx(OMEGA_F * (1 + BAND * np.array([-0.5, 0.5])))


def test_the_step_starts_from_the_pair_closest_to_the_target():
    pairs = [(0.95, 0.90), (1.00, 0.94), (1.05, 0.80)]  # the last run overshot into a dip
    best, _ = correction_targets(OMEGA_F, BAND, pairs, 1)
    assert best == 1


def test_a_flat_map_falls_back_to_unit_slope_and_a_bounded_step():
    pairs = [(0.9, 0.5), (0.95, 0.5)]
    _, (target,) = correction_targets(OMEGA_F, BAND, pairs, 1)
    assert target == pytest.approx(0.95 + MAX_TARGET_STEP * OMEGA_F)
