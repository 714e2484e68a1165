"""Every NLP backend solves the same transcribed NLP as the default CasADi+IPOPT backend.

The default backend is the reference (second, independent solver or modelling stack): objective
to 1e-6 relative (measured ≤ 1e-11), the scaled decision vector to 1e-5 (measured ≤ 1e-5 for
SQP on the brachistochrone, round-off for the IPOPT-based ones), Hager's costates (decoded from
each backend's multipliers) to the analytic adjoint λ = −u*.
"""

from pathlib import Path

import numpy as np
import pytest

from solvers import BACKENDS, NLPOptions
from workbench.mathns import casadi_namespace
from workbench.ocp.model import Mesh, Problem
from workbench.ps.guess import initial_values, phase_guesses
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.transcription import Transcription
from workbench.spinweb.case import load_case

BENCHMARKS = Path(__file__).resolve().parents[2] / "problems" / "benchmarks"
ALTERNATIVES = (
    "sqp",
    pytest.param("cyipopt", marks=pytest.mark.backends),
    pytest.param("pyomo", marks=pytest.mark.backends),
)
PROBLEMS = ("brachistochrone", "hager", "double_integrator")


def benchmark(name: str) -> Problem:
    problem = load_case(BENCHMARKS / f"{name}.toml").problem
    return problem.validate()


def nlp_of(problem: Problem, meshes=None):
    tr = Transcription(problem, meshes)
    return tr.nlp(initial_values(tr, phase_guesses(problem, "auto", None), None))


@pytest.fixture(scope="module")
def reference():
    """The default backend's solution of each benchmark on its declared mesh."""
    return {
        name: solve_on_mesh(benchmark(name), SolveOptions(solver="ipopt", refine=False))
        for name in PROBLEMS
    }


@pytest.mark.parametrize("backend", ALTERNATIVES)
def test_backend_is_available_after_make_setup(backend):
    assert BACKENDS[backend].unavailable_reason() is None


@pytest.mark.parametrize("name", PROBLEMS)
@pytest.mark.parametrize("backend", ALTERNATIVES)
def test_backend_agrees_with_the_default_backend(backend, name, reference):
    ref = reference[name]
    solution = solve_on_mesh(benchmark(name), SolveOptions(solver=backend, refine=False))
    assert solution.status == "optimal", solution.message
    assert solution.backend == backend
    assert solution.objective == pytest.approx(ref.objective, rel=1e-6)
    tr = Transcription(benchmark(name))
    z, z_ref = tr.to_scaled(solution.values), tr.to_scaled(ref.values)
    np.testing.assert_allclose(z, z_ref, rtol=0, atol=1e-5)
    # Re-integration with the interpolated controls: the same trajectory, the same defect.
    assert solution.max_defect == pytest.approx(ref.max_defect, abs=1e-6)


@pytest.mark.parametrize("backend", ALTERNATIVES)
def test_hager_costates_from_every_backend_match_the_analytic_adjoint(backend, reference):
    solution = solve_on_mesh(benchmark("hager"), SolveOptions(solver=backend, refine=False))
    phase, ref = solution.phases[0], reference["hager"].phases[0]
    t, e3 = phase.node_time, np.exp(3.0)
    u_star = 2 * (np.exp(3 * t) - e3) / (np.exp(1.5 * t) * (2 + e3))
    np.testing.assert_allclose(phase.costates[0], -u_star, atol=1e-8)
    np.testing.assert_allclose(phase.costates, ref.costates, atol=1e-10)
    assert np.ptp(phase.hamiltonian) < 1e-8  # autonomous, fixed final time


def vector_field_two_phase_lander() -> Problem:
    """The two-phase moon lander with dynamics as model vector fields written against ``m``.

    The burn phase's thrust is ``fmin(thrust_max, thrust_max / m)`` (= thrust_max while m ≤ 1),
    so a namespace function the Pyomo backend builds itself is on the solution path.
    """
    problem = load_case(BENCHMARKS / "moon_lander_two_phase.toml").problem
    coast, burn = problem.phases
    coast.set_dynamics(lambda env, m: {"h": env["v"], "v": -1.0 + 0 * env["v"], "m": 0.0})

    def burn_dynamics(env, m):
        thrust = m.fmin(env["thrust_max"], env["thrust_max"] / m.fmax(env["m"], 1.0))
        return {"h": env["v"], "v": -1.0 + thrust / env["m"], "m": -thrust / env["exhaust"]}

    burn.set_dynamics(burn_dynamics)
    return problem.validate()


@pytest.mark.parametrize("backend", ALTERNATIVES)
def test_vector_fields_several_phases_and_linkages(backend):
    problem = vector_field_two_phase_lander()
    ref = solve_on_mesh(problem, SolveOptions(solver="ipopt", refine=False))
    solution = solve_on_mesh(problem, SolveOptions(solver=backend, refine=False))
    assert ref.status == solution.status == "optimal", solution.message
    assert -ref.objective == pytest.approx(0.3953543640, rel=1e-8)  # the case file's reference
    assert solution.objective == pytest.approx(ref.objective, rel=1e-9)
    coast, burn = solution.phases
    assert coast.tf == pytest.approx(ref.phases[0].tf, rel=1e-7)
    np.testing.assert_allclose(coast.states[:, -1], burn.states[:, 0], atol=1e-10)


@pytest.mark.backends
def test_pyomo_model_rows_equal_the_casadi_rows():
    """Same NLP, row for row: the Pyomo rows and objective at a point equal CasADi's g and f."""
    import casadi as ca
    import pyomo.environ as pyo

    from solvers.pyomo_model import build_model

    problem = vector_field_two_phase_lander()
    meshes = {"coast": Mesh.uniform(2, 5), "burn": Mesh((0.0, 0.3, 1.0), (6, 9))}
    nlp = nlp_of(problem, meshes)
    point = nlp.z0 + 0.01 * np.sin(np.arange(len(nlp.z0)))
    built = build_model(nlp, point)
    g = np.asarray(ca.Function("g", [nlp.z], [nlp.g, nlp.f])(point)[0]).ravel()
    f = float(ca.Function("f", [nlp.z], [nlp.f])(point))
    rows = [built.constraint(k) for k in range(len(g))]
    assert all(row is not None for row in rows)
    np.testing.assert_allclose([pyo.value(row.body) for row in rows], g, rtol=1e-12, atol=1e-12)
    for bound, expected in (("lower", nlp.lbg), ("upper", nlp.ubg)):
        values = [getattr(row, bound) for row in rows]
        given = [
            np.inf * np.sign(e) if v is None else pyo.value(v)
            for v, e in zip(values, expected, strict=True)
        ]
        np.testing.assert_array_equal(given, expected)
    assert pyo.value(built.model.objective) == pytest.approx(f, rel=1e-14)


@pytest.mark.backends
@pytest.mark.parametrize(
    ("name", "args"),
    [
        ("fmax", (0.3, -0.2)),
        ("fmax", (-0.5, 0.1)),
        ("fmin", (0.3, -0.2)),
        ("fmin", (-0.5, 0.1)),
        ("sign", (-0.4,)),
        ("sign", (0.7,)),
        ("abs", (-0.4,)),
        ("atan2", (0.5, -0.8)),
        ("atan2", (-0.5, -0.8)),
        ("atan2", (-0.3, 0.2)),
        ("sqrt", (0.3,)),
    ],
)
def test_pyomo_namespace_matches_casadi_in_value_and_derivative(name, args):
    """Value and gradient as the solver sees them (ASL through PyNumero) against CasADi's."""
    import casadi as ca
    import pyomo.environ as pyo
    from pyomo.contrib.pynumero.interfaces.pyomo_nlp import PyomoNLP

    from solvers.pyomo_model import pyomo_namespace

    model = pyo.ConcreteModel()
    model.v = pyo.Var(range(len(args)), initialize=dict(enumerate(args)))
    expr = pyomo_namespace().function(name)(*(model.v[i] for i in range(len(args))))
    model.objective = pyo.Objective(expr=expr)
    nlp = PyomoNLP(model)
    order = [nlp.get_primal_indices([model.v[i]])[0] for i in range(len(args))]
    nlp.set_primals(np.asarray(args)[np.argsort(order)])
    symbols = ca.SX.sym("v", len(args))
    reference = casadi_namespace().function(name)(*(symbols[i] for i in range(len(args))))
    value_and_gradient = ca.Function("f", [symbols], [reference, ca.gradient(reference, symbols)])
    value, gradient = (np.asarray(out).ravel() for out in value_and_gradient(args))
    assert nlp.evaluate_objective() == pytest.approx(value[0], abs=1e-14)
    np.testing.assert_allclose(nlp.evaluate_grad_objective()[order], gradient, atol=1e-12)


@pytest.mark.parametrize("backend", ALTERNATIVES)
def test_an_iteration_limit_reports_not_converged(backend):
    nlp = nlp_of(benchmark("brachistochrone"))
    result = BACKENDS[backend].solve(nlp, NLPOptions(max_iterations=2))
    assert result.status == "not_converged"
    assert "Maximum_Iterations_Exceeded" in result.message
    assert result.iterations == 2


@pytest.mark.backends
def test_cyipopt_reports_a_locally_infeasible_problem():
    import casadi as ca

    from solvers.base import NLP

    z = ca.MX.sym("z", 2)
    # z0² + z1² <= 1 and z0 + z1 >= 3 cannot both hold.
    nlp = NLP(
        z,
        z[0] + z[1],
        ca.vertcat(z[0] ** 2 + z[1] ** 2, z[0] + z[1]),
        np.full(2, -10.0),
        np.full(2, 10.0),
        np.array([-np.inf, 3.0]),
        np.array([1.0, np.inf]),
        np.zeros(2),
    )
    result = BACKENDS["cyipopt"].solve(nlp, NLPOptions())
    assert result.status == "infeasible"
    assert "Infeasible_Problem_Detected" in result.message


@pytest.mark.parametrize(
    ("backend", "module", "says"),
    [("cyipopt", "cyipopt", "cannot import cyipopt"), ("pyomo", "pyomo.environ", "import pyomo")],
)
def test_a_missing_package_makes_the_backend_unavailable(monkeypatch, backend, module, says):
    monkeypatch.setitem(__import__("sys").modules, module, None)  # `import module` now fails
    reason = BACKENDS[backend].unavailable_reason()
    assert reason is not None and says in reason
    solution = solve_on_mesh(benchmark("hager"), SolveOptions(solver=backend, refine=False))
    assert solution.status == "error"
    assert solution.message.startswith(f"backend '{backend}' unavailable: ")
    assert solution.lam_g is None  # nothing decoded from a solve that did not run


@pytest.mark.backends
def test_pyomo_without_the_compiled_asl_library_is_unavailable(monkeypatch):
    from pyomo.contrib.pynumero.asl import AmplInterface

    monkeypatch.setattr(AmplInterface, "available", classmethod(lambda cls: False))
    reason = BACKENDS["pyomo"].unavailable_reason()
    assert "pynumero_ASL" in reason and "make setup" in reason
    result = BACKENDS["pyomo"].solve(nlp_of(benchmark("hager")), NLPOptions())
    assert result.status == "error" and "unavailable" in result.message
