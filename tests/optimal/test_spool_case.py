"""The spool-coiled OCP (spool-case.toml): both controls, built from the physics model's rhs."""

from pathlib import Path

import numpy as np
import pytest

from workbench.mathns import NUMPY
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.numeric import PhaseFunctions
from workbench.ps.solve import solve
from workbench.ps.transcription import MeshGeometry
from workbench.spinweb.case import load_case
from workbench.spinweb.spool_coiled import spool_rhs
from workbench.spinweb.spool_ocp import DEPLOY, SpoolOCPCase

CASE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "spool-case.toml"


@pytest.fixture(scope="module")
def spool():
    case = load_case(CASE)
    return case, solve_on_mesh(case.problem, SolveOptions(refine=False))


def test_spool_case_solves_on_its_first_mesh_with_both_controls(spool):
    case, solution = spool
    assert isinstance(case, SpoolOCPCase)
    assert solution.status == "optimal", solution.message
    phase = solution.phase(DEPLOY)
    omega, phi, phi_dot, length, length_dot = phase.states[:, -1]
    length_max = float(case.parameters.constants().max_length)
    assert (omega, phi, phi_dot, length_dot) == pytest.approx(
        (case.parameters.omega_f, 0.0, 0.0, 0.0), abs=1e-8
    )
    assert length == pytest.approx(length_max, rel=1e-10)
    torque, tension = phase.controls
    # M ≥ 0, nN ≥ 0 (spools only pull), up to IPOPT's bound relaxation (1e-8 of the bound)
    assert torque.min() >= -1e-8 * case.parameters.torque_bound
    assert tension.min() >= -1e-8 * case.ocp.tension_bound
    assert tension.max() > 100.0  # the spools brake the arms to rest at L_max
    # ∫ (M² + (r nN)²) dt by the LGL quadrature of the node values equals the objective.
    r = float(case.parameters.constants().hub_radius)
    integrand = torque**2 + (r * tension) ** 2
    weights = (phase.tf - phase.t0) * MeshGeometry.of(phase.mesh).node_weight
    assert weights @ integrand == pytest.approx(solution.objective, rel=1e-12)


def test_spool_phase_dynamics_are_the_physics_models_equations(spool):
    """The OCP's vector field at the optimal nodes equals spool_rhs evaluated with NumPy."""
    case, solution = spool
    phase = solution.phase(DEPLOY)
    functions = PhaseFunctions(case.problem, case.problem.phase(DEPLOY))
    f = functions.along(
        functions.dynamics, phase.states, phase.controls, np.zeros(0), phase.node_time
    )
    expected = np.array(spool_rhs(phase.states, phase.controls, case.parameters.constants(), NUMPY))
    np.testing.assert_allclose(f, expected, rtol=1e-12, atol=1e-12)


def test_spool_case_refines_to_its_reference_optimum_without_a_long_pass():
    """With refinement the shipped case reaches J = 909393306.64 (within 1e-8); on the uniform
    first mesh it had before, one pass moved the arms' pay-out from 46 s to the start in 1364
    IPOPT iterations, which the graded first mesh avoids (the largest pass takes 157)."""
    case = load_case(CASE)
    solution = solve(case.problem, SolveOptions(**case.solver.options()))
    assert solution.status == "optimal", solution.message
    assert solution.objective == pytest.approx(909393306.64, rel=1e-8)
    assert max(item.iterations for item in solution.mesh_history) < 500
