"""The analytical design calibrated from the FE web (issue 15, item 3): web OCP, fit, design and
robust cases read ``[model] calibrate_from_fe`` as simulate and fe do
(:func:`workbench.spinweb.cases.case_parameters`)."""

from pathlib import Path

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.jobs.registry import execute_job, job_inputs
from workbench.ps.mesh_solve import SolveOptions
from workbench.spinweb.case import load_case
from workbench.spinweb.cases import case_parameters
from workbench.spinweb.design.designer import DesignOptions, design_law
from workbench.spinweb.design.reference import from_solution
from workbench.spinweb.fe.calibration import FIELD, fe_calibration, read_fe_case
from workbench.spinweb.requirements import case_requirements
from workbench.store.keys import run_key
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
CASE1 = CASES / "web-case1.toml"
#: Built to the star pattern's a(L), b(L): its calibration gives web case 1's web back.
CONSISTENCY = "fe-consistency.toml"
#: The real folded web: J₀ = 7614.87 kg m², a(L) = 3.45 + 0.230 L + 0.0444 L² kg.
ARMS = "fe-arms.toml"
#: Measured: the calibrated-to-the-pattern optimum J, switch time and designed law agree with
#: the uncalibrated ones to 3e-16, 0 and 2e-15 (the fit's c₁ = -1.4e-15 kg/m instead of 0).
ROUND_OFF = 1e-10


def case1(calibrate_from_fe: str | None = None) -> dict:
    """Web case 1's data, calibrated from a file of problems/cases when one is named."""
    data = read_toml(CASE1)
    if calibrate_from_fe is not None:
        data["model"] = {**data["model"], "calibrate_from_fe": calibrate_from_fe}
    return data


def arms_calibration():
    """The calibration of problems/cases/fe-arms.toml, computed directly."""
    return fe_calibration(read_fe_case(CASES / ARMS), str(CASES / ARMS))


def loaded(calibrate_from_fe: str | None = None):
    """Web case 1 loaded as the CLI loads it: relative paths against problems/cases."""
    return load_case(case1(calibrate_from_fe), str(CASE1))


def test_the_web_ocp_reads_the_calibration_of_the_real_web():
    """The web OCP's model is the mesh's: J₀, L_max and J_hub = J₀ − a(L_max) r² of the
    calibration, a(L), b(L) its fit (Eqs. 3.21–3.22); the path resolves against the case's
    folder."""
    calibration = arms_calibration()
    case = loaded(ARMS)
    p = case.parameters.constants()
    assert case.parameters.pattern.startswith("fe-calibrated:")
    assert p.fully_coiled_inertia(np) == pytest.approx(calibration.initial_inertia, rel=1e-12)
    assert p.fully_coiled_inertia(np) == pytest.approx(7614.87, abs=0.01)
    assert p.max_length == 45.0
    assert p.hub_inertia == pytest.approx(calibration.hub_inertia(6.3), rel=1e-12)
    lengths = np.linspace(0.5, 45.0, 7)
    assert p.a(lengths, np) == pytest.approx(calibration.a(lengths), rel=1e-12)
    assert p.b(lengths, np) == pytest.approx(calibration.b(lengths), rel=1e-12)
    plain = loaded().parameters.constants()
    assert p.fully_coiled_inertia(np) / plain.fully_coiled_inertia(np) == pytest.approx(
        7614.87 / 6985.44, rel=1e-6
    )


def test_calibrated_to_the_pattern_the_web_ocp_is_case_1():
    """fe-consistency's mesh is built to the star pattern: the calibrated web OCP has web case
    1's J₀, J_hub, L_max and first-guess switch time to round-off."""
    case, plain = loaded(CONSISTENCY), loaded()
    p, q = case.parameters.constants(), plain.parameters.constants()
    assert p.fully_coiled_inertia(np) == pytest.approx(q.fully_coiled_inertia(np), rel=1e-12)
    assert p.hub_inertia == pytest.approx(q.hub_inertia, rel=1e-12)
    assert p.max_length == pytest.approx(q.max_length, rel=1e-12)
    assert case.guess_switch_time == pytest.approx(plain.guess_switch_time, rel=1e-8)


@pytest.mark.parametrize(
    "content, why",
    [(None, "missing"), ('[case]\nkind = "physics"\n', "physics")],
)
def test_a_bad_calibration_file_in_a_web_ocp_case_names_the_field(tmp_path, content, why):
    file = tmp_path / "web.toml"
    if content is not None:
        file.write_text(content)
    with pytest.raises(InputError) as error:
        load_case(case1("web.toml"), "case1", tmp_path)
    text = str(error.value)
    assert text.startswith(f"case1: {FIELD}") and "\n" not in text
    assert why in text or why == "missing" and "web.toml" in text


def test_a_spool_ocp_case_refuses_the_calibration():
    data = read_toml(CASES / "spool-case.toml")
    data["model"] = {**data["model"], "calibrate_from_fe": ARMS}
    with pytest.raises(InputError) as error:
        load_case(data, "spool", CASES)
    assert str(error.value).startswith(f"spool: {FIELD}: the FE web is folded on the hub")


@pytest.mark.slow
def test_a_robust_run_judges_the_calibrated_web(tmp_path):
    """robust builds the web of a physics case with the calibration (it refused it before)."""
    case = tmp_path / "calibrated.toml"
    text = CASE1.read_text().split("[ocp]")[0].replace('kind = "web-ocp"', 'kind = "physics"')
    case.write_text(text.replace('pattern = "star"', f'calibrate_from_fe = "{CASES / ARMS}"'))
    options = {"law": "mk-modified", "samples": 2, "parameters": {"torque_max": 3362.2}}
    options["parameters"]["omega_f"] = 0.93331
    record, objects = execute_job("robust", case, options)
    assert record.status in ("pass", "fail"), record.message
    web = objects["reference"].parameters.constants()
    assert web.fully_coiled_inertia(np) == pytest.approx(7614.872721, rel=1e-9)


def test_a_job_stores_the_fe_case_it_was_calibrated_from(tmp_path, monkeypatch):
    """The case a job runs, keys and stores holds the FE case file itself (parsed), so a design
    from the stored run needs no file: from another folder it builds the same web (J₀ to 1e-12)
    and its key changes when the FE web does."""
    case = tmp_path / "calibrated.toml"
    text = CASE1.read_text().replace('pattern = "star"', f'calibrate_from_fe = "{ARMS}"')
    case.write_text(text)
    (tmp_path / ARMS).write_text((CASES / ARMS).read_text())
    data, _ = job_inputs("solve", case)
    stored = data["model"]["calibrate_from_fe"]
    assert stored == read_fe_case(CASES / ARMS)
    monkeypatch.chdir(CASES.parent)  # a folder without the FE file
    web = case_parameters(data).constants()
    assert web.fully_coiled_inertia(np) == pytest.approx(
        arms_calibration().initial_inertia, rel=1e-12
    )
    (tmp_path / ARMS).write_text((CASES / ARMS).read_text().replace("2.5", "5.0", 1))
    edited, _ = job_inputs("solve", case)
    assert edited["model"]["calibrate_from_fe"] != stored
    assert run_key("solve", edited, {}) != run_key("solve", data, {})


@pytest.fixture(scope="module")
def solved():
    """Case 1 solved plain and calibrated from both FE files: (summary, design reference)."""
    out = {}
    for name in (None, CONSISTENCY, ARMS):
        case = loaded(name)
        solution = case.solve(SolveOptions(**{**case.solver.options(), "verbose": False}))
        assert solution.success, solution.message
        out[name] = case.summary(solution), from_solution(solution, case.parameters)
    return out


@pytest.mark.slow
def test_the_optimum_moves_with_the_real_web_and_not_with_the_pattern(solved):
    """Optimum of case 1 (∫M² dt): 5.7554782e7 N² m² s, switch 11.468 s; calibrated to the
    pattern the same to round-off; calibrated from fe-arms 5.2766880e7 (−8.3 %), 10.427 s."""
    (plain, _), (same, _), (arms, reference) = (solved[n] for n in (None, CONSISTENCY, ARMS))
    objective = {name: ref.objective for name, (_, ref) in solved.items()}
    assert objective[None] == pytest.approx(5.7554782e7, rel=1e-6)
    assert objective[CONSISTENCY] == pytest.approx(objective[None], rel=ROUND_OFF)
    assert objective[ARMS] == pytest.approx(5.2766880e7, rel=1e-6)
    assert same["switch_time"] == pytest.approx(plain["switch_time"], rel=ROUND_OFF)
    assert plain["switch_time"] == pytest.approx(11.4685, abs=1e-3)
    assert arms["switch_time"] == pytest.approx(10.4272, abs=1e-3)
    assert reference.parameters.constants().fully_coiled_inertia(np) == pytest.approx(
        arms_calibration().initial_inertia, rel=1e-12
    )


@pytest.mark.slow
def test_the_modified_mk_law_designed_on_the_real_web(solved):
    """workbench design --law mk-modified on case 1: M̂ = 3456.54 N m, ω_f = 0.933256 rad/s;
    calibrated to the pattern the same to round-off; from fe-arms M̂ = 3362.23 N m (−2.7 %),
    ω_f = 0.933307 rad/s, both passing every requirement."""
    requirements = case_requirements(case1())
    designs = {
        name: design_law(solved[name][1], "mk-modified", requirements, DesignOptions())
        for name in (None, CONSISTENCY, ARMS)
    }
    plain, same, arms = (designs[name].parameters for name in (None, CONSISTENCY, ARMS))
    assert plain["torque_max"] == pytest.approx(3456.54, rel=1e-5)
    assert plain["omega_f"] == pytest.approx(0.933256, rel=1e-5)
    assert same == pytest.approx(plain, rel=ROUND_OFF)
    assert arms["torque_max"] == pytest.approx(3362.23, rel=1e-5)
    assert arms["omega_f"] == pytest.approx(0.933307, rel=1e-5)
    assert all(design.status == "pass" for design in designs.values())
