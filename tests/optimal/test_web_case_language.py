"""Web and spool costs and constraints written in the case file (issue 19, items 1, 2 and 4)."""

import copy
from pathlib import Path

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.mathns import NUMPY
from workbench.ocp.casefile import ConstraintSpec
from workbench.ocp.expr import Symbol
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.case import load_case
from workbench.spinweb.ocp import COIL_OFF, STRAIGHT, OCPSection, web_ocp
from workbench.spinweb.ocp_terms import PathSpec
from workbench.spinweb.parameters import WebParameters
from workbench.tomlfile import read_toml

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"
PARAMS = WebParameters()

#: The built-in costs as the code wrote them before issue 19 (Python trees, Eq. 3.44).
OLD_COSTS = {
    "web-case1": Symbol("torque") ** 2,
    "web-case2": Symbol("torque") ** 2,
    "web-case3": Symbol("torque") ** 2
    + Symbol("rate_weight") * (Symbol("omega") - Symbol("omega_f")) ** 2,
}


@pytest.mark.parametrize("name", sorted(OLD_COSTS))
def test_the_presets_restated_in_the_language_keep_their_optima(name):
    """The shipped case file's written cost and the old built-in one give the same optimum on
    the case's first mesh (the same transcription and start; refinement left out because the
    refinement rules change independently of the cost).  Measured with refinement at 024f56a:
    case 1-3 optima 57554731.029582046, 206432430.56512398, 272218667.1654884 before and after
    the restatement, equal to the last digit."""
    case = load_case(CASES / f"{name}.toml")
    assert "cost" not in read_toml(CASES / f"{name}.toml")["ocp"]
    written = solve_on_mesh(case.problem, SolveOptions(refine=False))
    for phase in case.problem.phases:
        phase.set_lagrange(OLD_COSTS[name])
    built_in = solve_on_mesh(case.problem, SolveOptions(refine=False))
    assert written.status == built_in.status == "optimal"
    assert written.objective == pytest.approx(built_in.objective, rel=1e-9)


def test_a_preset_is_the_same_problem_as_its_expression():
    """cost = "torque-and-rate" and its written integrand give the same Lagrange value."""
    preset = web_ocp(PARAMS, OCPSection(cost="torque-and-rate", rate_weight=1e7))
    text = "torque^2 + rate_weight*(omega - omega_f)^2"
    written = web_ocp(PARAMS, OCPSection(lagrange=text, rate_weight=1e7))
    env = {**preset.constants, "omega": 0.7, "alpha": -2.0, "alpha_dot": 0.3, "torque": 1234.0}
    expected = 1234.0**2 + 1e7 * (0.7 - PARAMS.omega_f) ** 2
    for a, b in zip(preset.phases, written.phases, strict=True):
        assert a.lagrange.evaluate(env, NUMPY) == pytest.approx(expected, rel=1e-15)
        assert b.lagrange.evaluate(env, NUMPY) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize(
    ("name", "phase", "model"),
    [
        ("nN", COIL_OFF, lambda x, u, p: hc.coiled_clockwise_tension(x, u, p, NUMPY)),
        ("nN", STRAIGHT, lambda x, u, p: hc.straight_tension(x, u, p, NUMPY)),
        ("L", COIL_OFF, lambda x, u, p: hc.coiled_length(x[1], p, hc.CLOCKWISE, NUMPY)),
        ("H", STRAIGHT, lambda x, u, p: hc.straight_invariants(x, p, NUMPY)[0]),
        ("E", COIL_OFF, lambda x, u, p: hc.coiled_invariants(x, p, hc.CLOCKWISE, NUMPY)[1]),
        ("P", STRAIGHT, lambda x, u, p: u[0] * x[0]),
    ],
)
def test_derived_names_are_the_models_own_quantities(name, phase, model):
    """A path constraint on a derived name evaluates the model's function of that regime."""
    ocp = OCPSection(path=[PathSpec(expr=f"2*{name}", upper=1e9, phase=phase)])
    problem = web_ocp(PARAMS, ocp)
    (constraint,) = problem.phase(phase).path
    x = [0.8, -1.9 if phase == COIL_OFF else 0.4, 0.2]
    env = {**problem.constants, "omega": x[0], "alpha": x[1], "alpha_dot": x[2], "torque": 900.0}
    expected = 2 * model(x, [900.0], PARAMS.constants())
    assert constraint.expr.evaluate(env, NUMPY) == pytest.approx(expected, rel=1e-14)


def test_a_path_constraint_without_phase_applies_to_every_phase():
    ocp = OCPSection(path=[PathSpec(expr="P", upper=300.0, name="power")])
    problem = web_ocp(PARAMS, ocp)
    assert [len(phase.path) for phase in problem.phases] == [1, 1]
    assert problem.phase(STRAIGHT).path[0].bound.upper == 300.0


def test_mayer_and_boundary_terms_use_endpoint_values():
    ocp = OCPSection(
        mayer="final_time() + 2*final(omega)",
        boundary=[ConstraintSpec(expr="final_time(coil_off)", upper="final_time/2")],
        free_final_time=True,
    )
    problem = web_ocp(PARAMS, ocp)
    assert problem.phases[0].lagrange is None  # a Mayer cost alone has no Lagrange term
    env = {"final:straight:t": 150.0, "final:straight:omega": 0.5, "final:coil-off:t": 30.0}
    assert problem.mayer.evaluate(env, NUMPY) == pytest.approx(151.0)
    assert problem.boundary[0].bound.upper == pytest.approx(PARAMS.final_time / 2)
    assert problem.boundary[0].expr.evaluate(env, NUMPY) == 30.0


def test_the_torque_rate_bound_makes_the_torque_a_state_from_rest():
    problem = web_ocp(PARAMS, OCPSection(torque_rate_bound=500.0))
    coil, straight = problem.phases
    assert coil.states["torque"].initial.lower == coil.states["torque"].initial.upper == 0.0
    assert straight.states["torque"].initial is None
    assert coil.controls["torque_rate"].bound.lower == -500.0
    env = {"omega": 0.8, "alpha": -3.0, "alpha_dot": 0.5, "torque": 900.0, "torque_rate": -7.0}
    rates = coil.rhs(env, NUMPY)
    assert rates["torque"] == -7.0
    expected = hc.coiled_clockwise_rhs([0.8, -3.0, 0.5], [900.0], PARAMS.constants(), NUMPY)
    assert [rates[n] for n in ("omega", "alpha", "alpha_dot")] == pytest.approx(expected)
    assert "link coil-off->straight: torque" in [c.label for c in problem.boundary]


def _web_case(**ocp):
    data = copy.deepcopy(read_toml(CASES / "web-case1.toml"))
    data["ocp"].pop("lagrange")
    data["ocp"].update(ocp)
    return data


@pytest.mark.parametrize(
    ("ocp", "field", "message"),
    [
        ({"lagrange": "torque^2 + nM"}, "[ocp].lagrange", "unknown name 'nM'"),
        ({"mayer": "final(speed)"}, "[ocp].mayer", "unknown state 'speed'"),
        ({"lagrange": "__import__('os')"}, "[ocp].lagrange", "unknown function"),
        ({"lagrange": "torque.real"}, "[ocp].lagrange", "not allowed"),
        ({"lagrange": "(lambda: 1)()"}, "[ocp].lagrange", "only plain calls"),
        ({"lagrange": "final(omega)"}, "[ocp].lagrange", "only allowed in costs and boundary"),
        ({"lagrange": "torque^^2"}, "[ocp].lagrange", "cannot parse"),
        ({"lagrange": "x" * 5000}, "[ocp].lagrange", "longer than"),
        ({"path": [{"expr": "open('f')"}]}, "[ocp].path[0].expr", "unknown function 'open'"),
        ({"path": [{"expr": "P", "phase": "coiled"}]}, "[ocp].path[0].phase", "unknown phase"),
        ({"path": [{"expr": "P", "upper": "os"}]}, "[ocp].path[0].upper", "unknown name 'os'"),
        ({"path": [{"expr": "P", "lower": 2.0, "upper": 1.0}]}, "[ocp].path[0]", "exceeds"),
        ({"boundary": [{"expr": "nN"}]}, "[ocp].boundary[0].expr", "unknown name 'nN'"),
        ({"path": [{"expr": "nN", "lower": "1e999"}]}, "[ocp].path[0]", "lower is +inf"),
        ({"boundary": [{"expr": "final(omega)", "upper": "-inf"}]}, "[ocp].boundary[0]", "-inf"),
        ({"cost": "torque", "lagrange": "torque^2"}, "[ocp]", "not both"),
        ({"parameters": {"peak": {"lower": 5.0, "upper": 1.0}}}, "[ocp]", "swap them"),
        ({"parameters": {"nN": {"lower": 0.0, "upper": 1.0}}}, "[ocp].parameters.nN", "derived"),
        ({"lagrange": 3}, "[ocp]", "lagrange"),
    ],
)
def test_bad_expressions_are_one_line_errors_naming_the_field(ocp, field, message):
    with pytest.raises(InputError) as caught:
        load_case(_web_case(**ocp), source="bad.toml")
    text = str(caught.value)
    assert "\n" not in text
    assert text.startswith(f"bad.toml: {field}") and message in text


def test_an_unknown_name_lists_the_derived_quantities_and_parameters():
    with pytest.raises(InputError) as caught:
        load_case(_web_case(lagrange="torque^2 + power"), source="bad.toml")
    known = str(caught.value).split("known names: ")[1].split(", ")
    assert {"L", "nN", "P", "H", "E", "t", "omega", "torque", "omega_min", "hub_radius"} <= set(
        known
    )


def test_the_spool_cost_restated_in_the_language_is_the_built_in_one():
    spool = load_case(CASES / "spool-case.toml")
    assert read_toml(CASES / "spool-case.toml")["ocp"]["lagrange"] == (
        "torque^2 + (hub_radius*tension)^2"
    )
    env = {**spool.problem.constants, "torque": 10.0, "tension": 3.0}
    lagrange = spool.problem.phases[0].lagrange.evaluate(env, NUMPY)
    assert lagrange == pytest.approx(100.0 + (6.3 * 3.0) ** 2, rel=1e-15)


def test_spool_cases_take_the_torque_rate_bound():
    data = copy.deepcopy(read_toml(CASES / "spool-case.toml"))
    data["ocp"]["torque_rate_bound"] = 50.0
    phase = load_case(data).problem.phases[0]
    assert list(phase.controls) == ["tension", "torque_rate"]
    assert phase.states["torque"].initial.upper == 0.0
    env = {"omega": 1.0, "phi": 0.1, "phi_dot": 0.0, "L": 10.0, "L_dot": 0.2, "torque": 5.0}
    assert phase.rhs({**env, "tension": 1.0, "torque_rate": 3.5}, NUMPY)["torque"] == 3.5
    assert np.isfinite(phase.rhs({**env, "tension": 1.0, "torque_rate": 3.5}, NUMPY)["omega"])
