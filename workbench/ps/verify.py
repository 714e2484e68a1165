"""Verification by re-integration: the interpolated control through CVODES, tight tolerances.

``verify`` integrates each phase segment by segment, chaining each segment's integrated end state
into the next (so the accumulated drift is measured, and a control jump at a segment boundary is
never integrated across), and reports the largest state difference at the nodes, divided by each
state's size max(1, max|x|).  On segment k the control is its LGL interpolating polynomial
u(τ) = Σ_j ℓ_j(τ) U_j (Eq. 3.51), written symbolically so the whole integration runs inside
CVODES (one integrator per degree, the node controls and the segment's start and duration as its
parameters).  (Mesh refinement uses the cheaper estimate of :mod:`workbench.ps.error_estimate`.)
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from workbench.ocp.model import Problem
from workbench.ps.lgl import lgl_rule
from workbench.ps.numeric import PhaseFunctions
from workbench.ps.solution import PhaseSolution, Solution

RTOL, ATOL = 1e-11, 1e-12


def _state_size(phase: PhaseSolution) -> np.ndarray:
    return np.maximum(1.0, np.max(np.abs(phase.states), axis=1))


def lagrange_basis(tau: ca.SX, nodes: np.ndarray) -> list[ca.SX]:
    """ℓ_j(τ) = Π_{m≠j} (τ − τ_m)/(τ_j − τ_m) on the given nodes."""
    basis = []
    for j, tau_j in enumerate(nodes):
        term = ca.SX(1.0)
        for m, tau_m in enumerate(nodes):
            if m != j:
                term = term * (tau - tau_m) / (tau_j - tau_m)
        basis.append(term)
    return basis


def segment_integrator(functions: PhaseFunctions, degree: int, n_params: int) -> ca.Function:
    """CVODES over one segment in s ∈ [0, 1], returning the states at the segment's LGL nodes.

    Parameters: the node controls (column-major), the static parameters, t_start, duration.
    """
    nx = len(functions.phase.states)
    nu = len(functions.phase.controls)
    nodes = lgl_rule(degree).nodes
    x, s = ca.SX.sym("x", nx), ca.SX.sym("s")
    controls = ca.SX.sym("U", nu, degree + 1)
    params, t_start, duration = ca.SX.sym("p", n_params), ca.SX.sym("t0"), ca.SX.sym("h")
    u = controls @ ca.vertcat(*lagrange_basis(2 * s - 1, nodes)) if nu else ca.SX(0, 1)
    ode = duration * functions.dynamics(x, u, params, t_start + duration * s)
    dae = {"x": x, "t": s, "p": ca.vertcat(ca.vec(controls), params, t_start, duration), "ode": ode}
    grid = ((nodes[1:] + 1.0) / 2.0).tolist()
    options = {"reltol": RTOL, "abstol": ATOL, "max_num_steps": 200000}
    return ca.integrator("verify", "cvodes", dae, 0.0, grid, options)


def verify(problem: Problem, solution: Solution) -> float:
    """Largest scaled difference between re-integrated and collocated states (all phases)."""
    worst = 0.0
    params = np.array(list(solution.parameters.values()), dtype=float)
    for phase in solution.phases:
        functions = PhaseFunctions(problem, problem.phase(phase.name))
        integrators: dict[int, ca.Function] = {}
        size = _state_size(phase)
        x = phase.states[:, 0].copy()
        duration = phase.tf - phase.t0
        for k, degree in enumerate(phase.mesh.degrees):
            nodes = phase.segment_nodes[k]
            a, b = phase.mesh.fractions[k], phase.mesh.fractions[k + 1]
            h = duration * (b - a)
            if h <= 0:
                continue
            if degree not in integrators:
                integrators[degree] = segment_integrator(functions, degree, len(params))
            u = phase.controls[:, nodes].ravel(order="F")
            p = np.concatenate([u, params, [phase.t0 + duration * a, h]])
            try:
                integrated = np.asarray(integrators[degree](x0=x, p=p)["xf"])
            except RuntimeError:
                return float("inf")
            difference = np.abs(integrated - phase.states[:, nodes[1:]]) / size[:, None]
            worst = max(worst, float(np.max(difference)))
            x = integrated[:, -1]
    return worst
