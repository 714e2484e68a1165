"""Backend options from a case file's [solver] section reach the backend; bad ones are one line."""

from pathlib import Path

import pytest

from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.spinweb.case import load_case
from workbench.tomlfile import read_toml

BENCHMARKS = Path(__file__).resolve().parents[2] / "problems" / "benchmarks"


def benchmark_with(name: str, backend_options: dict):
    data = read_toml(BENCHMARKS / f"{name}.toml")
    data.setdefault("solver", {})["backend_options"] = backend_options
    case = load_case(data, f"{name}.toml")
    problem, spec = case.problem, case.spec
    return problem.validate(), SolveOptions(**{**spec.solver.options(), "refine": False})


def test_case_file_backend_options_reach_ipopt():
    problem, options = benchmark_with("brachistochrone", {"max_iter": 2})
    assert options.backend_options == {"max_iter": 2}
    capped = solve_on_mesh(problem, options)
    assert capped.status == "not_converged" and capped.iterations == 2
    problem, options = benchmark_with("brachistochrone", {"bound_relax_factor": 1e-12})
    solution = solve_on_mesh(problem, options)
    assert solution.status == "optimal"
    reference = read_toml(BENCHMARKS / "brachistochrone.toml")["reference"]
    assert solution.objective == pytest.approx(reference["objective"], rel=1e-6)


@pytest.mark.parametrize("solver", ["ipopt", "sqp"])
def test_an_unknown_backend_option_is_a_one_line_error(solver):
    problem, options = benchmark_with("hager", {"no_such_option": 1})
    options.solver = solver
    solution = solve_on_mesh(problem, options)
    assert solution.status == "error"
    assert "\n" not in solution.message
    assert "no_such_option" in solution.message and "[solver].backend_options" in solution.message
