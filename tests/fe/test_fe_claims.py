"""The law set of the FE claims (issue 15, item 5) reaches the FE cases as designed."""

import pytest

from workbench.spinweb.fe.claims import CASE_FILES, LAWS, load


@pytest.mark.parametrize("case_file", CASE_FILES)
def test_each_law_reaches_the_fe_case_with_its_designed_parameters(case_file):
    """The case-1 designs of docs/requirements-design.md, on the FE case's own web and ω₀."""
    for name, settings in LAWS.items():
        case = load(case_file, name)
        law = case.physics.law
        assert law.name == name
        assert law.torque_max == settings["law.torque_max"]
        if name != "mk-modified":  # the modified law steers to its own ω_f instead
            assert law.omega_0 == pytest.approx(0.4 * 3.141592653589793, rel=1e-15)
    assert load(case_file, "mk-power").physics.law.exponent == 3.3136
    assert load(case_file, "mk-modified").physics.law.omega_f == 0.93326
