"""The law set of the FE claims (issue 15, item 5) reaches the FE cases as designed."""

import pytest

from workbench.spinweb.fe.claims import CASE_FILES, LAWS, load
from workbench.spinweb.fe.decomposition import CASES
from workbench.spinweb.parameters import web_parameters_from_table
from workbench.spinweb.requirements import case_requirements
from workbench.tomlfile import read_toml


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
    assert load(case_file, "mk-power").physics.law.exponent == 3.31313
    assert load(case_file, "mk-modified").physics.law.omega_f == 0.933256


@pytest.mark.parametrize("case_file", CASE_FILES)
def test_the_fe_case_has_the_requirements_the_laws_were_designed_to(case_file):
    """The claims' laws were designed on web case 1: the FE case's web and requirements are its."""
    web_case1 = read_toml(CASES / "web-case1.toml")
    fe_case = read_toml(CASES / case_file)
    assert case_requirements(fe_case) == case_requirements(web_case1)
    web = web_parameters_from_table(web_case1["parameters"], pattern="star")
    assert load(case_file, "mk").physics.parameters == web
