"""Web case 1 at a fixed coarse mesh through every backend: the same NLP, one optimum.

IPOPT through CasADi (default), IPOPT through its C API (cyipopt, CasADi derivatives) and the
same transcription written as a Pyomo model (PyNumero + cyipopt): measured agreement 0 and
5e-14 relative in J.  CasADi's SQP (sqpmethod + qpOASES) with a BFGS Hessian, as SNOPT uses:
measured 9e-11 in J, 9e-9 in z and 2e-8 in the costates against IPOPT with its bound relaxation
(bound_relax_factor, 1e-8 by default) turned down to 1e-12 — at the default IPOPT's J sits 9.9e-7
lower, because it may cross ω ≥ ω_min by that relaxation and J is steep in ω_min.
"""

from pathlib import Path

import numpy as np
import pytest

from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.transcription import Transcription
from workbench.spinweb.case import load_case
from workbench.tomlfile import read_toml

CASE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "web-case1.toml"


@pytest.fixture(scope="module")
def coarse_case1():
    """Case 1 on one fixed mesh of 4 + 10 segments (370 unknowns) and IPOPT's optimum there."""
    data = read_toml(CASE)
    data["ocp"]["coil_off_mesh"] = {"segments": 4, "nodes": 6, "grading": 1.25}
    data["ocp"]["straight_mesh"] = {"segments": 10, "nodes": 8}
    case = load_case(data, str(CASE))
    return case, solve_on_mesh(case.problem, SolveOptions(solver="ipopt", refine=False))


@pytest.mark.backends
@pytest.mark.parametrize("backend", ["cyipopt", "pyomo"])
def test_backend_solves_case1_to_the_default_backends_optimum(backend, coarse_case1):
    case, reference = coarse_case1
    assert reference.status == "optimal"
    solution = solve_on_mesh(case.problem, SolveOptions(solver=backend, refine=False))
    assert solution.status == "optimal", solution.message
    assert solution.objective == pytest.approx(reference.objective, rel=1e-6)
    tr = Transcription(case.problem)
    z, z_ref = tr.to_scaled(solution.values), tr.to_scaled(reference.values)
    np.testing.assert_allclose(z, z_ref, rtol=0, atol=1e-5)


def test_sqp_with_bfgs_solves_case1_to_ipopts_optimum(coarse_case1):
    case, _ = coarse_case1
    exact_bounds = {"bound_relax_factor": 1e-12}
    reference = solve_on_mesh(
        case.problem, SolveOptions(solver="ipopt", refine=False, backend_options=exact_bounds)
    )
    assert reference.status == "optimal", reference.message
    bfgs = {"hessian_approximation": "limited-memory"}
    solution = solve_on_mesh(
        case.problem, SolveOptions(solver="sqp", refine=False, backend_options=bfgs)
    )
    assert solution.status == "optimal", solution.message
    assert solution.objective == pytest.approx(reference.objective, rel=1e-6)
    tr = Transcription(case.problem)
    z, z_ref = tr.to_scaled(solution.values), tr.to_scaled(reference.values)
    np.testing.assert_allclose(z, z_ref, rtol=0, atol=1e-5)
