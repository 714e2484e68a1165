"""Benchmark problems with known optima (REFERENCES §4), solved from their case files."""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from workbench.ocp.model import Mesh
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solve import solve
from workbench.spinweb.case import load_case

BENCHMARKS = Path(__file__).resolve().parents[2] / "problems" / "benchmarks"


def _solve(name: str, **overrides):
    case = load_case(BENCHMARKS / f"{name}.toml")
    problem, spec = case.problem, case.spec
    settings = spec.solver.options() | overrides
    return solve(problem, SolveOptions(**settings))


def test_brachistochrone_final_time_to_1e_8():
    solution = _solve("brachistochrone")
    assert solution.status == "optimal"
    assert solution.objective == pytest.approx(1.8016031225, rel=1e-8)
    assert solution.max_defect < 1e-7
    # min t_f with a free final time: H = −1 along the whole phase.
    np.testing.assert_allclose(solution.phases[0].hamiltonian, -1.0, atol=1e-6)


def test_hager_cost_and_costate_against_the_analytic_adjoint():
    solution = _solve("hager")
    assert solution.objective == pytest.approx(0.8641644978, rel=1e-9)
    phase = solution.phases[0]
    t = phase.node_time
    e3 = np.exp(3.0)
    u_star = 2 * (np.exp(3 * t) - e3) / (np.exp(1.5 * t) * (2 + e3))
    costate_error = np.max(np.abs(phase.costates[0] + u_star))  # λ* = −u*
    assert costate_error < 1e-8  # measured 9e-15 on 2 × 12 nodes
    np.testing.assert_allclose(phase.controls[0], u_star, atol=1e-8)
    # Autonomous, fixed final time: the Hamiltonian is constant.
    assert np.ptp(phase.hamiltonian) < 1e-8


def test_bryson_denham_after_refinement():
    case = load_case(BENCHMARKS / "bryson_denham.toml")
    problem, spec = case.problem, case.spec
    problem.phases[0].mesh = Mesh.uniform(2, 4)  # coarse on purpose: refinement must act
    solution = solve(problem, SolveOptions(**spec.solver.options()))
    assert solution.status == "optimal"
    assert len(solution.mesh_history) > 1
    assert solution.objective == pytest.approx(4.0, rel=1e-4)
    dense = solution.phases[0].interpolate(np.linspace(0, 1, 2001))
    assert dense["x"].max() <= 1 / 9 + 1e-5  # between nodes: within the mesh tolerance


def test_objective_tolerance_adds_a_confirmation_pass():
    """With objective_tol the mesh is accepted only once J settled between two passes."""
    case = load_case(BENCHMARKS / "bryson_denham.toml")
    problem, spec = case.problem, case.spec
    problem.phases[0].mesh = Mesh.uniform(2, 4)
    plain = solve(problem, SolveOptions(**spec.solver.options()))
    settled = solve(problem, SolveOptions(**(spec.solver.options() | {"objective_tol": 1e-6})))
    assert len(settled.mesh_history) > len(plain.mesh_history)
    last, previous = (item.objective for item in settled.mesh_history[-1:-3:-1])
    assert abs(last - previous) <= 1e-6 * abs(last)
    assert settled.objective == pytest.approx(4.0, rel=1e-5)  # the case's mesh_tol


def test_double_integrator_bang_bang():
    solution = _solve("double_integrator")
    assert -solution.objective == pytest.approx(0.25, rel=1e-6)
    phase = solution.phases[0]
    t, u = phase.node_time, phase.controls[0]
    assert np.all(u[t < 0.45] > 0.999) and np.all(u[t > 0.55] < -0.999)


def _moon_lander_semi_analytic() -> float:
    """Coast, then full thrust: solve for the two arc lengths by shooting (second method)."""
    exhaust, thrust = 2.349, 1.227

    def ends(arcs):
        coast, burn = arcs
        start = [1 - 0.783 * coast - coast**2 / 2, -0.783 - coast, 1.0]
        rhs = lambda t, y: [y[1], -1 + thrust / y[2], -thrust / exhaust]  # noqa: E731
        return solve_ivp(rhs, (0, burn), start, rtol=1e-13, atol=1e-14).y[:, -1]

    arcs = fsolve(lambda a: ends(a)[:2], [0.3, 1.1], xtol=1e-13)
    return float(ends(arcs)[2])


def test_moon_lander_final_mass():
    solution = _solve("moon_lander")
    final_mass = -solution.objective
    assert solution.status == "optimal"
    assert final_mass == pytest.approx(0.3953, abs=1e-4)  # REFERENCES §4 gives 4 digits
    assert final_mass == pytest.approx(_moon_lander_semi_analytic(), rel=1e-6)


def test_refinement_stops_at_its_limit_with_a_clear_status():
    solution = _solve("bryson_denham", mesh_tol=1e-12, max_segments=8)
    assert solution.status == "not_converged"
    assert "mesh limit" in solution.message
    assert solution.objective == pytest.approx(4.0, rel=1e-3)


def test_two_phase_moon_lander_links_at_the_free_switch_time():
    """Coast and burn phases joined by a continuity linkage: the switch time is a free phase
    boundary, so the two-arc optimum is reproduced to round-off (second, independent method)."""
    solution = _solve("moon_lander_two_phase")
    coast, burn = solution.phases
    assert solution.status == "optimal"
    assert -solution.objective == pytest.approx(_moon_lander_semi_analytic(), rel=1e-9)
    assert coast.tf == pytest.approx(burn.t0, abs=1e-12)
    np.testing.assert_allclose(coast.states[:, -1], burn.states[:, 0], atol=1e-12)


def test_static_parameter_minimum_time():
    """Final time as a static parameter scaling the dynamics: rest-to-rest unit move, T* = 2."""
    solution = _solve("min_time_double_integrator")
    assert solution.parameters["T"] == pytest.approx(2.0, rel=1e-7)
    assert solution.objective == pytest.approx(2.0, rel=1e-7)
