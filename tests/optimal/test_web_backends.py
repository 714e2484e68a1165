"""Web case 1 at a fixed coarse mesh through every IPOPT-based backend: the same NLP, one optimum.

IPOPT through CasADi (default), IPOPT through its C API (cyipopt, CasADi derivatives) and the
same transcription written as a Pyomo model (PyNumero + cyipopt).  Measured agreement: 1.5e-13
relative in J.  CasADi's SQP (qpOASES) does not solve this NLP (README, "Solver backends").
"""

from pathlib import Path

import numpy as np
import pytest

from problems.spinweb.ocp_case import load_web_ocp
from workbench.ocp.casefile import read_toml
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.transcription import Transcription

CASE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "web-case1.toml"


@pytest.fixture(scope="module")
def coarse_case1():
    data = read_toml(CASE)
    data["ocp"]["coil_off_mesh"] = {"segments": 8, "nodes": 6, "grading": 1.25}
    data["ocp"]["straight_mesh"] = {"segments": 20, "nodes": 8}
    case = load_web_ocp(data, str(CASE))
    return case, solve_on_mesh(case.problem, SolveOptions(solver="ipopt", refine=False))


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
