"""Bound excursions between the nodes (workbench/ps/bound_check.py) and the split they cause."""

import numpy as np
import pytest

from workbench.ocp.model import Mesh, Problem
from workbench.ps.bound_check import path_violations, phase_violations
from workbench.ps.lgl import lgl_rule
from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.refine import refine_mesh
from workbench.ps.solution import PhaseSolution


def kinked_phase() -> PhaseSolution:
    """x(t) = max(0, t − 0.3)² on one degree-4 segment: every node satisfies x ≥ 0."""
    degree = 4
    t = (lgl_rule(degree).nodes + 1.0) / 2.0
    x = np.maximum(0.0, t - 0.3) ** 2
    return PhaseSolution(
        name="p",
        state_names=["x"],
        control_names=[],
        mesh=Mesh((0.0, 1.0), (degree,)),
        t0=0.0,
        tf=1.0,
        states=x[None, :],
        controls=np.zeros((0, degree + 1)),
        segment_nodes=[np.arange(degree + 1)],
    )


def test_excursion_of_the_interpolant_below_a_bound_met_at_the_nodes():
    phase = kinked_phase()
    worst, where = phase_violations(phase, np.array([0.0]), np.array([np.inf]))
    # The degree-4 interpolant of the kinked function, sampled finely: its minimum.
    tau = np.linspace(-1, 1, 100001)
    dense = phase.states[0] @ lgl_rule(4).interpolation_matrix(tau).T
    assert worst[0] == pytest.approx(-dense.min(), rel=1e-2)  # 60 samples on the segment
    assert where[0] == pytest.approx((tau[np.argmin(dense)] + 1) / 2, abs=1e-2)


def test_segment_leaving_its_bound_is_split_where_it_leaves_most():
    phase = kinked_phase()
    violations = phase_violations(phase, np.array([0.0]), np.array([np.inf]))
    mesh = refine_mesh(phase, np.zeros(1), SolveOptions(), violations=violations)
    assert mesh.segments == 2
    assert mesh.fractions[1] == pytest.approx(violations[1][0])


def test_a_segment_far_from_resolved_also_has_the_larger_piece_of_its_split_halved():
    """Error 1e4 × tol besides the excursion at τ-fraction ≈ 0.3: pieces [0, s], [s, (s+1)/2],
    [(s+1)/2, 1] of the same degree; at 1e2 × tol only the split at s."""
    phase = kinked_phase()
    violations = phase_violations(phase, np.array([0.0]), np.array([np.inf]))
    options = SolveOptions()
    split = violations[1][0]
    far = refine_mesh(phase, np.array([1e4 * options.mesh_tol]), options, violations=violations)
    assert far.fractions == pytest.approx((0.0, split, 0.5 * (split + 1.0), 1.0))
    assert far.degrees == (4, 4, 4)
    near = refine_mesh(phase, np.array([1e2 * options.mesh_tol]), options, violations=violations)
    assert near.fractions == pytest.approx((0.0, split, 1.0))


def test_a_path_constraint_met_at_the_nodes_is_judged_between_them():
    """The same kinked x as a path constraint 10·x ≥ 0 (no state bound): its excursion is the
    interpolant's dip times 10, relative to max(1, |bound|) = 1, found where the dip is."""
    problem = Problem("kink")
    phase = problem.add_phase("p", initial_time=0.0, final_time=1.0, segments=1, nodes=5)
    x = phase.add_state("x")
    phase.set_dynamics({"x": 0.0 * x})
    phase.add_path(10.0 * x, lower=0.0)
    solution = kinked_phase()
    worst, where = path_violations(problem, solution, np.zeros(0))
    state_worst, state_where = phase_violations(solution, np.array([0.0]), np.array([np.inf]))
    assert worst[0] == pytest.approx(10.0 * state_worst[0], rel=1e-12)
    assert where[0] == pytest.approx(state_where[0], abs=1e-12)
