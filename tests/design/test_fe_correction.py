"""The FE correction's secant on the analytical final rate, on known maps x ↦ y(x)."""

import pytest

from workbench.spinweb.design.fe_correction import MAX_TARGET_STEP, secant_target

OMEGA_F = 0.9425


def iterate(fe_final, x0: float, steps: int) -> list[float]:
    """The FE final rates y(x_k) of ``steps`` corrections from ``x0``."""
    pairs = [(x0, fe_final(x0))]
    for _ in range(steps):
        x = secant_target(OMEGA_F, pairs)
        pairs.append((x, fe_final(x)))
    return [y for _, y in pairs]


def test_a_unit_slope_offset_is_corrected_in_one_step():
    finals = iterate(lambda x: x - 0.06, 0.933, 1)
    assert finals[-1] == pytest.approx(OMEGA_F, rel=1e-12)


def test_an_affine_map_is_solved_by_the_second_step():
    """Slope 0.5 (as measured on fe-arms): the first step lands halfway, the secant exactly."""
    finals = iterate(lambda x: 0.5 * x + 0.41, 0.933, 2)
    assert abs(finals[1] - OMEGA_F) == pytest.approx(0.5 * abs(finals[0] - OMEGA_F), rel=1e-9)
    assert finals[2] == pytest.approx(OMEGA_F, rel=1e-12)


def test_a_flat_map_falls_back_to_unit_slope_and_a_bounded_step():
    pairs = [(0.9, 0.5), (0.95, 0.5)]
    assert secant_target(OMEGA_F, pairs) == pytest.approx(0.95 + MAX_TARGET_STEP * OMEGA_F)
