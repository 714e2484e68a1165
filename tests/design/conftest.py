"""Shared fixtures: a trajectory simulated under a known MK power-law on the case-1 web."""

from pathlib import Path

import pytest

from workbench.design.families import family
from workbench.design.pipeline import nominal_reference
from workbench.design.reference import parameters_of_case
from workbench.ocp.casefile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"

#: The known law: M̂ = 3000 N m, γ = 1.5 (ω₀ from the web).
TRUTH = {"torque_max": 3000.0, "exponent": 1.5}


@pytest.fixture(scope="session")
def truth():
    return dict(TRUTH)


@pytest.fixture(scope="session")
def web_parameters():
    return parameters_of_case(read_toml(CASES / "web-case1.toml"))


@pytest.fixture(scope="session")
def power_reference(web_parameters):
    """The closed loop of the known MK power-law, 0 to t_f = 200 s, as a reference."""
    law = family("mk-power").law_for(list(TRUTH.values()), web_parameters)
    return nominal_reference(law, web_parameters, "synthetic mk-power")
