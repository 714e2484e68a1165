"""Switching function ∂H/∂u against Pontryagin's minimum principle, and the solution figures."""

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from workbench.cli import app
from workbench.ps.figures import solution_figure
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solve import solve
from workbench.spinweb.case import load_case

BENCHMARKS = Path(__file__).resolve().parents[2] / "problems" / "benchmarks"


def _solve(name: str):
    case = load_case(BENCHMARKS / f"{name}.toml")
    problem, spec = case.problem, case.spec
    return solve(problem, SolveOptions(**spec.solver.options()))


@pytest.fixture(scope="module")
def hager():
    return _solve("hager")


def test_switching_function_vanishes_for_an_interior_control(hager):
    phase = hager.phases[0]
    # H = (u² + 2x²)/2 + λ (x/2 + u): ∂H/∂u = u + λ, zero along the optimum.
    u = phase.controls[0]
    np.testing.assert_allclose(phase.switching[0], u + phase.costates[0], atol=1e-12)
    assert np.max(np.abs(phase.switching[0])) < 1e-8


def test_switching_function_sign_matches_the_active_bound_of_a_bang_bang_control():
    phase = _solve("double_integrator").phases[0]
    u, switching = phase.controls[0], phase.switching[0]
    upper, lower = u > 1 - 1e-6, u < -1 + 1e-6
    assert upper.sum() > 5 and lower.sum() > 5
    # Minimum principle: u = +1 where ∂H/∂u < 0 and u = −1 where ∂H/∂u > 0 (here ∂H/∂u = λ_v,
    # the analytic λ_v = t − 1/2 up to the scale of the Mayer term).
    assert np.all(switching[upper] < 1e-8) and np.all(switching[lower] > -1e-8)
    t = phase.node_time
    slope = np.polyfit(t, switching, 1)[0]
    np.testing.assert_allclose(switching, slope * (t - 0.5), atol=1e-6)


def test_figure_draws_the_analytic_hager_solution_and_the_convergence_table(hager):
    figure = solution_figure(hager)
    by_axis = {}
    for trace in figure.data:
        by_axis.setdefault(trace.yaxis, []).append(trace)
    state = by_axis["y"][0]
    t = np.asarray(state.x)
    e3 = np.exp(3.0)
    x_star = (2 * np.exp(3 * t) + e3) * np.exp(-1.5 * t) / (2 + e3)
    np.testing.assert_allclose(np.asarray(state.y), x_star, atol=1e-8)
    convergence = figure.data[-1]
    assert list(convergence.y) == [item.objective for item in hager.mesh_history]
    # state, control, costate, switching function, Hamiltonian, convergence
    assert len(by_axis) == 6


def test_solve_plot_option_writes_the_figures(tmp_path):
    target = tmp_path / "hager.html"
    result = CliRunner().invoke(
        app, ["solve", str(BENCHMARKS / "hager.toml"), "--quiet", "--plot", str(target)]
    )
    assert result.exit_code == 0, result.output
    html = target.read_text()
    assert "mesh convergence" in html and "Hamiltonian H" in html
