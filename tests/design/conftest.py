"""Shared fixtures: a trajectory simulated under a known MK power-law on the case-1 web."""

from pathlib import Path

import pytest

from workbench.spinweb.cases import case_parameters
from workbench.spinweb.design.families import family
from workbench.spinweb.design.pipeline import nominal_reference
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"

#: A spool physics case simulated under a known spool-hedgepeth law (a reference to fit).
SPOOL_CASE = """
[case]
name = "spool-demo"
[model]
kind = "spool-coiled"
[law]
name = "spool-hedgepeth"
torque_max = 500.0
release_time = 60.0
ramp_time = 5.0
slow_rate = 0.3
fast_rate = 1.5
[simulation]
t_end = 400.0
"""

#: The known law: M̂ = 3000 N m, γ = 1.5 (ω₀ from the web).
TRUTH = {"torque_max": 3000.0, "exponent": 1.5}


@pytest.fixture(scope="session")
def truth():
    return dict(TRUTH)


@pytest.fixture(scope="session")
def web_parameters():
    return case_parameters(read_toml(CASES / "web-case1.toml"))


@pytest.fixture(scope="session")
def power_reference(web_parameters):
    """The closed loop of the known MK power-law, 0 to t_f = 200 s, as a reference."""
    law = family("mk-power").law_for(list(TRUTH.values()), web_parameters)
    return nominal_reference(law, web_parameters, "synthetic mk-power")


@pytest.fixture
def spool_case(tmp_path) -> Path:
    """SPOOL_CASE written to ``tmp_path / "spool.toml"``."""
    path = tmp_path / "spool.toml"
    path.write_text(SPOOL_CASE)
    return path
