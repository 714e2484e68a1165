"""Turn NLP values into a :class:`Solution`: trajectories, costates and the Hamiltonian.

Costates follow from the defect multipliers ν (IPOPT's Lagrangian f + νᵀg).  A defect row is
[X_i − X_0 − duration · Σ_j B_ij f_j] / s, B the phase's integral operator (ψ_k S_ij / duration);
stationarity with respect to the control at node j matches the continuous condition
L_u + λᵀ f_u = 0 for λ_j = −(Bᵀν)_j / (s W_j), W_j the node's quadrature weight (the covector
mapping of the integral LGL form).  H = L + λᵀ f at each node (with |L| + Σ|λ_i f_i|, the size
of what it sums, to judge its spread against), and the switching function
∂H/∂u = L_u + λᵀ f_u (zero where a control is inside its bounds, ≥ 0 at a lower bound and ≤ 0 at
an upper bound for a minimum).
"""

from __future__ import annotations

import numpy as np

from workbench.ps.numeric import PhaseFunctions
from workbench.ps.solution import PhaseSolution
from workbench.ps.transcription import PhaseLayout, Transcription


def _time(values: np.ndarray, index: int | None, fixed: float) -> float:
    return fixed if index is None else float(values[index])


def decode_phase(
    tr: Transcription, layout: PhaseLayout, values: np.ndarray, lam_g: np.ndarray | None
) -> PhaseSolution:
    """The phase's trajectories (and costates when multipliers are given)."""
    phase = layout.phase
    solution = PhaseSolution(
        name=phase.name,
        state_names=phase.state_names,
        control_names=phase.control_names,
        mesh=layout.mesh,
        t0=_time(values, layout.t0_index, phase.initial_time.lower),
        tf=_time(values, layout.tf_index, phase.final_time.lower),
        states=values[layout.x_index],
        controls=values[layout.u_index],
        segment_nodes=layout.geometry.segment_nodes,
        control_bounds=np.array(
            [[var.bound.lower, var.bound.upper] for var in phase.controls.values()]
        ).reshape(-1, 2),
    )
    if lam_g is not None and phase.states:
        solution.costates = _costates(tr, layout, lam_g)
        solution.hamiltonian, solution.hamiltonian_terms, solution.switching = _hamiltonian(
            tr, layout, solution, values
        )
    return solution


def _costates(tr: Transcription, layout: PhaseLayout, lam_g: np.ndarray) -> np.ndarray:
    x_scale = np.asarray(tr.scale)[layout.x_index[:, 0]]
    geometry = layout.geometry
    nu = lam_g[layout.defect_rows].reshape(geometry.integral.shape[0], len(x_scale))
    weighted = geometry.integral.T @ nu  # nodes × states
    return -(weighted / (geometry.node_weight[:, None] * x_scale[None, :])).T


def _hamiltonian(
    tr: Transcription, layout: PhaseLayout, solution: PhaseSolution, values: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """H, the size of its terms |L| + Σ|λ_i f_i|, and ∂H/∂u at the nodes."""
    functions = PhaseFunctions(tr.problem, layout.phase)
    params = np.array([values[i] for i in tr.parameter_index.values()])
    args = (solution.states, solution.controls, params, solution.node_time)
    f = functions.along(functions.dynamics, *args)
    lagrange = functions.along(functions.lagrange, *args).ravel()
    switching = functions.along(functions.control_gradient, *args, solution.costates)
    products = solution.costates * f
    hamiltonian = lagrange + np.sum(products, axis=0)
    return hamiltonian, np.abs(lagrange) + np.sum(np.abs(products), axis=0), switching
