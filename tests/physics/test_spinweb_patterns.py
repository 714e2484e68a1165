"""Folding patterns: a(L_max) is the deployed mass, a and b are the mass and first moment of the
density the thesis gives (Eqs. 3.16, 3.21–3.26), checked by quadrature."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from workbench.mathns import NUMPY
from workbench.spinweb import PATTERNS, WebParameters


def _constants(pattern: str):
    return WebParameters(pattern=pattern, tether_mass=3.0).constants()


@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_deployed_mass_at_full_length_is_total_mass(name):
    c = _constants(name)
    expected = {
        "star": c.web_mass + c.corner_mass,
        "circular-membrane": c.web_mass,
        "loft": c.web_mass + c.corner_mass + c.tether_mass,
        "point-masses": c.corner_mass,
    }[name]
    assert c.a(c.max_length, NUMPY) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("name", sorted(PATTERNS))
@pytest.mark.parametrize("share", [0.05, 0.3, 0.77, 1.0])
def test_a_and_b_are_mass_and_first_moment_of_the_density(name, share):
    c = _constants(name)
    length = share * c.max_length
    density = c.pattern.line_density
    mass = quad(lambda l: density(l, length, c), 0, length, epsabs=1e-13)[0]
    moment = quad(lambda l: l * density(l, length, c), 0, length, epsabs=1e-13)[0]
    tip = c.pattern.tip_mass(c)
    assert c.a(length, NUMPY) == pytest.approx(mass + tip, rel=1e-12)
    assert c.b(length, NUMPY) == pytest.approx(moment + tip * length, rel=1e-12)


def test_star_density_is_eq_3_16_per_arm_times_n():
    p = WebParameters()
    c = p.constants()
    length, l = 20.0, 7.0
    per_arm = 2 * p.web_mass / (p.arms * c.max_length**2) * (length - l)
    assert c.pattern.line_density(l, length, c) == pytest.approx(p.arms * per_arm, rel=1e-15)


def test_max_lengths_follow_the_thesis_rules():
    assert WebParameters().max_length_value == pytest.approx(45.0520, abs=5e-5)
    circular = WebParameters(pattern="circular-membrane", outer_radius=40.0)
    assert circular.max_length_value == pytest.approx(40.0 - 6.3, rel=1e-15)
    assert WebParameters(pattern="loft").max_length_value == pytest.approx(50.0 - 6.3)
    assert math.isclose(WebParameters(max_length=30.0).max_length_value, 30.0)


def test_pattern_functions_evaluate_arrays():
    c = _constants("loft")
    lengths = np.linspace(0.1, c.max_length, 5)
    values = c.a(lengths, NUMPY)
    assert values.shape == (5,)
    assert values[-1] == pytest.approx(c.a(c.max_length, NUMPY))
