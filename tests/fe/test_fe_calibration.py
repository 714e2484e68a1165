"""``[model] calibrate_from_fe`` (issue 15, item 3): J₀, a(L), b(L) from the folded FE mesh
(workbench/spinweb/fe/calibration.py)."""

from pathlib import Path

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.spinweb.case import load_case, refuse_file_references
from workbench.spinweb.fe.calibration import FIELD, calibrate

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
CONSISTENCY = CASES / "fe-consistency.toml"

PHYSICS_CASE = """
[case]
kind = "physics"
name = "calibrated"

[model]
kind = "hub-coiled"
pattern = "star"
calibrate_from_fe = "{file}"

[parameters]
hub_inertia = 1984.5
omega_0 = 1.2566370614359172
omega_f = 0.9424777960769379

[law]
name = "mk-modified"
torque_max = 3000.0

[simulation]
t_end = 100.0
"""


def _physics_case(tmp_path, file: str):
    path = tmp_path / "calibrated.toml"
    path.write_text(PHYSICS_CASE.format(file=file))
    return load_case(path)


def test_the_consistency_mesh_gives_back_the_star_pattern():
    """The consistency web is built to a(L), b(L) of Eqs. 3.21–3.22 and J₀ = J_hub + a r²: the
    mesh's masses (a second, independent route) give them back to 1e-9."""
    case = load_case(CONSISTENCY)
    constants = case.physics.parameters.constants()
    calibration = calibrate(case.model(), constants.web_mass, constants.corner_mass)
    lengths = np.linspace(0.0, constants.max_length, 11)
    assert calibration.max_length == pytest.approx(constants.max_length, rel=1e-12)
    assert calibration.a(lengths) == pytest.approx(constants.a(lengths, np), rel=1e-9, abs=1e-9)
    assert calibration.b(lengths) == pytest.approx(constants.b(lengths, np), rel=1e-9, abs=1e-9)
    j0 = constants.fully_coiled_inertia(np)
    assert calibration.initial_inertia == pytest.approx(j0, rel=1e-9)
    assert calibration.hub_inertia(constants.hub_radius) == pytest.approx(1984.5, rel=1e-9)


def test_a_calibrated_case_runs_the_analytical_model_on_the_mesh(tmp_path):
    """Calibrated from the consistency mesh, the analytical model is the uncalibrated one: the
    same constants to 1e-9 and the same ω(t) (to the integrator's tolerance)."""
    calibrated = _physics_case(tmp_path, str(CONSISTENCY))
    plain = load_case(CONSISTENCY).physics
    assert calibrated.parameters.pattern.startswith("fe-calibrated:")
    c, p = calibrated.parameters.constants(), plain.parameters.constants()
    lengths = np.linspace(0.5, p.max_length, 5)
    assert c.a(lengths, np) == pytest.approx(p.a(lengths, np), rel=1e-9)
    assert c.b(lengths, np) == pytest.approx(p.b(lengths, np), rel=1e-9)
    assert c.fully_coiled_inertia(np) == pytest.approx(p.fully_coiled_inertia(np), rel=1e-9)
    omega_c = calibrated.run().to_dataframe().omega.iloc[-1]
    omega_p = plain.run().to_dataframe().omega.iloc[-1]
    assert omega_c == pytest.approx(omega_p, rel=1e-5)


def test_a_calibrated_web_follows_sampled_masses(tmp_path):
    """A Monte-Carlo sample's m_w and m_c reach a calibrated a(L), b(L): calibrated from the
    consistency mesh (built to the star pattern) and given m_w × 1.1, m_c × 0.8, they are the star
    pattern's for those masses to 1e-9, and the nominal masses give the mesh's back."""
    calibrated = _physics_case(tmp_path, str(CONSISTENCY)).parameters
    plain = load_case(CONSISTENCY).physics.parameters
    changes = {"web_mass": 1.1 * plain.web_mass, "corner_mass": 0.8 * plain.corner_mass}
    c = calibrated.model_copy(update=changes).constants()
    p = plain.model_copy(update=changes).constants()
    lengths = np.linspace(0.0, p.max_length, 7)
    assert c.a(lengths, np) == pytest.approx(p.a(lengths, np), rel=1e-9, abs=1e-9)
    assert c.b(lengths, np) == pytest.approx(p.b(lengths, np), rel=1e-9, abs=1e-9)
    assert c.a(lengths, np) != pytest.approx(calibrated.constants().a(lengths, np), rel=1e-3)
    assert calibrated.folding.tip_mass(c) == pytest.approx(p.corner_mass, rel=1e-9)
    density = calibrated.folding.line_density(lengths / 2, lengths, c)
    assert density == pytest.approx(plain.folding.line_density(lengths / 2, lengths, p), abs=1e-9)


def test_the_real_web_calibration_keeps_its_mesh_inertia():
    """fe-arms: J₀ is the folded mesh's Σ m ρ² (7614.87 kg m², docs/fe.md), L_max its 18
    stations of 2.5 m, and J_hub + a(L_max) r² = J₀; the uncoiled mass grows from the four
    corner masses at the tips."""
    case = load_case(CASES / "fe-arms.toml")
    model = case.model()
    p = case.physics.parameters
    calibration = calibrate(model, p.web_mass, p.corner_mass)
    assert calibration.initial_inertia == pytest.approx(model.total_inertia(), rel=1e-12)
    assert calibration.initial_inertia == pytest.approx(7614.87, abs=0.01)
    assert calibration.max_length == 45.0
    r = case.physics.parameters.hub_radius
    j0 = calibration.hub_inertia(r) + calibration.a(calibration.max_length) * r**2
    assert j0 == pytest.approx(calibration.initial_inertia, rel=1e-12)


@pytest.mark.parametrize(
    "content, why",
    [
        (None, "missing"),
        ("[fe\nmesh_width = ", "not valid TOML"),
        ('[case]\nkind = "physics"\n', "physics"),
        ('[case]\nkind = "fe"\n[fe]\nfolding = "star"\nmesh_width = 10.0\n', "no star arms"),
    ],
)
def test_a_bad_calibration_file_is_a_one_line_error_naming_the_field(tmp_path, content, why):
    file = tmp_path / "web.toml"
    if content is not None:
        file.write_text(content)
    with pytest.raises(InputError) as error:
        _physics_case(tmp_path, "web.toml")
    text = str(error.value)
    assert text.startswith(FIELD) and "\n" not in text
    assert why in text or why == "missing" and "web.toml" in text


def test_the_dashboard_refuses_a_calibration_file():
    data = {"model": {"calibrate_from_fe": "fe-arms.toml"}}
    with pytest.raises(InputError, match="calibrate_from_fe"):
        refuse_file_references(data, "case")
