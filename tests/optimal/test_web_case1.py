"""Web case 1 (paper 3, Fig. 4.5): solved from its case file, checked by an independent replay."""

from pathlib import Path

import numpy as np
import pytest

from workbench.laws import make_law
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solve import solve
from workbench.sim.options import SimulationOptions
from workbench.sim.simulate import simulate
from workbench.spinweb.case import load_case
from workbench.spinweb.models import MODELS, hub_coiled_initial_state
from workbench.spinweb.ocp import COIL_OFF, STRAIGHT
from workbench.spinweb.ocp_case import switching_violation

CASE = Path(__file__).resolve().parents[2] / "problems" / "cases" / "web-case1.toml"


@pytest.fixture(scope="module")
def case1():
    case = load_case(CASE)
    solution = solve(case.problem, SolveOptions(**case.solver.options()))
    return case, solution


def test_case1_is_mesh_converged_and_verified(case1):
    _, solution = case1
    assert solution.status == "optimal"
    assert solution.mesh_history[-1].max_error <= 1e-6
    assert solution.max_defect <= 1e-6  # re-integration with the interpolated torque
    last, previous = solution.mesh_history[-1].objective, solution.mesh_history[-2].objective
    assert abs(last - previous) <= 1e-6 * abs(last)  # the case's objective_tol


#: The optimum of the exactly feasible problem, from outside (a separate solver, and this pipeline
#: at mesh_tol 1e-7 with IPOPT's bound relaxation off: 57554781.97); issue 20, item 6.
FEASIBLE_OPTIMUM = 57554782.15


def test_case1_honours_its_bounds_exactly_and_reaches_the_feasible_optimum(case1):
    """No bound relaxation: ω ≥ ω_min at every node, M ≥ 0 on the dense (clipped) interpolant,
    and J the optimum of the exactly feasible problem to the case's objective tolerance (at
    IPOPT's default relaxation J sat 8.9e-7 below it)."""
    case, solution = case1
    for phase in solution.phases:
        assert phase.states[0].min() >= case.parameters.omega_min - 1e-12
        torque = phase.interpolate(np.linspace(phase.t0, phase.tf, 20001))[phase.control_names[0]]
        assert torque.min() >= 0.0
        assert torque.max() <= case.parameters.torque_bound
    assert solution.objective == pytest.approx(FEASIBLE_OPTIMUM, rel=1e-7)
    assert solution.objective > FEASIBLE_OPTIMUM * (1 - 1e-7)


def test_torque_minimises_the_hamiltonian_pointwise(case1):
    """Minimum principle: ∂H/∂M = 0 where 0 < M < M_max, ≥ 0 where M = 0 (decoded costates)."""
    case, solution = case1
    assert switching_violation(solution, case.parameters.torque_bound) < 1e-6
    coil = solution.phase(COIL_OFF)
    resting = coil.controls[0] <= 1e-6 * case.parameters.torque_bound
    assert resting.sum() > 10 and np.all(coil.switching[0][resting] > 0)


def test_hamiltonian_is_constant_and_continuous_at_the_free_switch(case1):
    """Autonomous problem, fixed t_f: H = L + λᵀf is one constant along both phases (and the
    free switch time makes it continuous there), up to the accuracy of the costate estimates;
    judged against the size of the terms H sums (about 7e7 here, against H ≈ −4.5e4)."""
    _, solution = case1
    assert solution.hamiltonian_variation() < 1e-4
    coil, straight = solution.phase(COIL_OFF), solution.phase(STRAIGHT)
    scale = max(coil.hamiltonian_terms.max(), straight.hamiltonian_terms.max())
    assert abs(coil.hamiltonian[-1] - straight.hamiltonian[0]) < 1e-5 * scale


def test_optimal_torque_replayed_by_the_event_simulator_meets_the_final_conditions(case1):
    """The dense optimal M(t) as an open-loop law in the physics simulator (second method)."""
    case, solution = case1
    times, torques = [], []
    for phase in solution.phases:
        t = np.linspace(phase.t0, phase.tf, 40 * phase.mesh.total_nodes)
        times.append(t)
        torques.append(phase.interpolate(t)["torque"])
    t, m = np.concatenate(times), np.concatenate(torques)
    keep = np.concatenate([[True], np.diff(t) > 0])
    law = make_law("tabulated", times=t[keep].tolist(), torques=m[keep].tolist())
    x0, regime = hub_coiled_initial_state(case.parameters)
    options = SimulationOptions(t_end=case.parameters.final_time)
    replay = simulate(MODELS["hub-coiled"], case.parameters.constants(), law, x0, regime, options)
    assert replay.status == "ok"
    assert replay.event_times("regime")[0] == pytest.approx(solution.phase(COIL_OFF).tf, abs=1e-3)
    assert replay.states["alpha"][-1] == pytest.approx(0.0, abs=1e-4)
    assert replay.states["alpha_dot"][-1] == pytest.approx(0.0, abs=1e-4)
    assert replay.states["omega"][-1] == pytest.approx(case.parameters.omega_f, rel=1e-4)


def test_omega_stays_above_its_bound_between_the_nodes(case1):
    case, solution = case1
    for phase in solution.phases:
        t = np.linspace(phase.t0, phase.tf, 50 * phase.mesh.total_nodes)
        # Refinement splits segments whose polynomial leaves the bound by more than mesh_tol.
        assert phase.interpolate(t)["omega"].min() >= case.parameters.omega_min - 1e-6


def test_torque_has_the_structure_of_fig_4_5(case1):
    """Zero at first, a steep rise when ω reaches ω_min, then a slow release."""
    case, solution = case1
    coil, straight = solution.phase(COIL_OFF), solution.phase(STRAIGHT)
    torque, omega, t = coil.controls[0], coil.states[0], coil.node_time
    peak = max(torque.max(), straight.controls[0].max())
    assert torque[0] <= 0.01 * peak
    on_bound = t[np.isclose(omega, case.parameters.omega_min, atol=1e-6)]
    assert t[np.argmax(torque)] == pytest.approx(on_bound[0], abs=1.0)  # rise as ω hits ω_min
    assert torque[t < 0.8 * on_bound[0]].max() <= 0.01 * peak
    later = straight.node_time > straight.t0 + 10.0
    assert straight.controls[0][later].max() <= 0.2 * peak  # released once the arms are straight


def test_the_optimum_meets_every_default_requirement_but_the_residual_oscillation(case1):
    """REFERENCES §7: min ∫M² lets the arms swing until t_f, |α| up to 0.043 rad over 160-200 s;
    every other default requirement holds on the optimum."""
    from workbench.spinweb.design.reference import from_solution
    from workbench.spinweb.requirements import evaluate, resolve, trajectory_of_reference

    case, solution = case1
    reference = from_solution(solution, case.parameters, "web-case1")
    verdicts = evaluate(trajectory_of_reference(reference), resolve(None, case.parameters))
    assert [item.name for item in verdicts.failing] == ["residual_oscillation"]
    assert verdicts["residual_oscillation"].value == pytest.approx(0.043, abs=1e-3)
    assert verdicts["omega_min"].value == pytest.approx(np.pi / 20, rel=1e-6)
