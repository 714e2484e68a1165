"""The parameter record: defaults of REFERENCES §1–2, one-line errors for non-physical input, and
the case files marking every value as thesis value or assumption."""

import math
import tomllib
from pathlib import Path

import pytest

from workbench.errors import InputError
from workbench.mathns import NUMPY
from workbench.spinweb import WebParameters, web_parameters_from_table
from workbench.spinweb.hub_coiled import CLOCKWISE, initial_alpha
from workbench.spinweb.parameters import SOURCES

CASES = Path(__file__).parents[2] / "problems" / "cases"


def test_defaults_give_the_reference_values():
    p = WebParameters()
    c = p.constants()
    assert p.hub_inertia_value == pytest.approx(1984.5, rel=1e-15)
    assert c.max_length == pytest.approx(45.0520, abs=5e-5)
    assert c.max_length / c.hub_radius == pytest.approx(7.15111, abs=5e-6)
    assert initial_alpha(c, CLOCKWISE, 0.0, NUMPY) == pytest.approx(-8.72191, abs=5e-6)
    assert c.fully_coiled_inertia(NUMPY) == pytest.approx(6985.4, abs=0.05)
    assert p.omega_0 == pytest.approx(2 * math.pi / 5)
    assert p.omega_f == pytest.approx(3 * math.pi / 10)
    assert (p.initial_length, p.corner_mass, p.torque_bound) == (0.5, 4.0, 50e3)


@pytest.mark.parametrize(
    ("table", "field"),
    [
        ({"web_mass": -1.0}, "web_mass"),
        ({"corner_mass": -0.1}, "corner_mass"),
        ({"hub_radius": 0.0}, "hub_radius"),
        ({"initial_length": 0.0}, "initial_length"),
        ({"initial_length": 45.06}, "initial_length"),
        ({"hub_radius": 70.0}, "max_length"),
        ({"omega_0": {"value": 1.0, "source": "guess"}}, "omega_0.source"),
        ({"web_masss": 3.0}, "web_masss"),
        ({"pattern": "origami"}, "pattern"),
        ({"arms": True}, "arms"),
    ],
)
def test_non_physical_input_names_the_field(table, field):
    with pytest.raises(InputError) as caught:
        web_parameters_from_table(table)
    message = str(caught.value)
    assert f"[parameters].{field}" in message
    assert "\n" not in message


def test_table_accepts_values_with_sources():
    p = web_parameters_from_table(
        {"web_mass": {"value": 100.0, "source": "assumption"}, "hub_radius": 5.0}
    )
    assert (p.web_mass, p.hub_radius) == (100.0, 5.0)


@pytest.mark.parametrize("name", ["web-free", "web-mk", "yoyo"])
def test_every_case_parameter_is_marked_thesis_or_assumption(name):
    table = tomllib.loads((CASES / f"{name}.toml").read_text())["parameters"]
    assert table
    for key, entry in table.items():
        assert isinstance(entry, dict) and entry["source"] in SOURCES, key
