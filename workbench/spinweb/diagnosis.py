"""Why a web OCP cannot be solved: the angular-momentum budget and an elastic (phase-1) solve.

Budget (docs/references.md §2: dH/dt = M with straight arms, M ≥ 0): the torque can only add angular
momentum, at most M_max·t_f over the deployment, so the final state (straight arms at rest
relative to the hub, ω = ω_f) needs H₀ ≤ H_f ≤ H₀ + M_max t_f.  While the arms are coiled a
distributed web's H also drifts with M = 0 (hub_coiled.coiled_invariants), so the budget is a
necessary condition up to that drift and is reported, not enforced.

Elastic solve: the same two-phase problem on the case's first mesh with the constraints a user
states made soft — ω ≥ ω_min through a shortfall control s ≥ 0 (ω + s ≥ ω_min), the final
ω = ω_f, α = 0, α̇ = 0 through split slacks e⁺, e⁻ ≥ 0 — and the cost their weighted ℓ1 sum (an
exact penalty: zero slacks when the case is feasible).  The torque bounds, ω ≥ 0 (no hub
reversal), the phase structure and t_f stay hard: they are what the deployment has to work with,
so an infeasible elastic solve says the hub cannot be kept spinning forward within the torque
bound.  What still needs a nonzero slack is reported as violated, with the amount.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.mathns import NUMPY
from workbench.ocp.expr import Symbol, final
from workbench.ocp.model import Bound, Problem
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh

from . import hub_coiled as hc
from .models import hub_coiled_initial_state
from .ocp import COIL_OFF, STRAIGHT, OCPSection, apply_simulation_guess, guess_simulation, web_ocp
from .parameters import WebParameters

#: Final conditions made elastic: state name and its target (a parameter name, or None for 0);
#: a miss is weighed in the state's own units (rad/s, rad).
FINAL_CONDITIONS = (("omega", "omega_f"), ("alpha", None), ("alpha_dot", None))
#: Weight of the ℓ1 penalty (large enough that IPOPT's barrier leaves no slack on a feasible case).
PENALTY = 1e4
#: A slack above this counts as a violated constraint (rad/s, rad).
VIOLATION_FLOOR = 1e-6


@dataclass
class MomentumBudget:
    """H₀, H_f and the most angular momentum the torque can add, M_max t_f (N m s)."""

    initial: float
    final: float
    available: float

    @property
    def needed(self) -> float:
        return self.final - self.initial

    @property
    def feasible(self) -> bool:
        return 0.0 <= self.needed <= self.available

    def message(self) -> str:
        text = (
            f"angular momentum: H0 = {self.initial:.6g}, final H = {self.final:.6g} N m s, "
            f"needed {self.needed:.6g}, torque can add at most M_max t_f = {self.available:.6g}"
        )
        if self.needed < 0:
            return text + " (M >= 0 cannot remove momentum: lower omega_0 or raise omega_f)"
        if self.needed > self.available:
            return text + " (raise torque_bound or final_time, or lower omega_f)"
        return text + " (within budget)"


def momentum_budget(params: WebParameters) -> MomentumBudget:
    """The budget of the module docstring for ``params``."""
    p = params.constants()
    x0, _ = hub_coiled_initial_state(params)
    initial, _ = hc.coiled_invariants(np.asarray(x0), p, -1, NUMPY)
    final_h, _ = hc.straight_invariants(np.array([params.omega_f, 0.0, 0.0]), p, NUMPY)
    return MomentumBudget(float(initial), float(final_h), params.torque_bound * params.final_time)


@dataclass
class ElasticReport:
    """The elastic solve's outcome: each soft constraint with the slack it still needs."""

    status: str
    violations: dict[str, float] = field(default_factory=dict)

    @property
    def violated(self) -> list[str]:
        return [name for name, amount in self.violations.items() if amount > VIOLATION_FLOOR]

    def message(self) -> str:
        if self.status == "infeasible":
            return (
                "elastic solve infeasible: even with soft omega_min and final conditions the hub "
                "cannot be kept spinning forward (omega >= 0) with 0 <= M <= torque_bound; "
                "raise torque_bound"
            )
        if self.status != "optimal":
            return f"elastic solve did not finish ({self.status}): no constraint diagnosis"
        if not self.violated:
            return "elastic solve: every stated constraint can be met (the failure is numerical)"
        parts = [f"{name} misses by {self.violations[name]:.3g}" for name in self.violated]
        return "elastic solve: " + "; ".join(parts)


def elastic_problem(params: WebParameters, ocp: OCPSection) -> Problem:
    """The web OCP with ω ≥ ω_min and the final conditions soft (module docstring)."""
    problem = web_ocp(params, ocp, "elastic")
    omega_min = params.omega_min
    cost = 0
    for phase in problem.phases:
        omega = phase.states["omega"]
        omega.bound = Bound(0.0, omega.bound.upper)  # the hub keeps spinning forward: hard
        phase.add_control("shortfall", 0.0, max(omega_min, 1e-3))
        phase.add_path(Symbol("omega") + Symbol("shortfall"), omega_min, math.inf, "omega_min")
        phase.set_lagrange(PENALTY * Symbol("shortfall") / (params.final_time * omega_min))
    straight = problem.phase(STRAIGHT)
    for name, target in FINAL_CONDITIONS:
        straight.states[name].final = None
        plus = problem.add_parameter(f"{name}_above", 0.0, math.inf, guess=0.0)
        minus = problem.add_parameter(f"{name}_below", 0.0, math.inf, guess=0.0)
        value = getattr(params, target) if target else 0.0
        problem.add_boundary(final(name, STRAIGHT) - value - plus + minus, label=f"final {name}")
        cost = cost + PENALTY * (plus + minus)
    problem.minimize(cost)
    return problem.validate()


def elastic_solve(params: WebParameters, ocp: OCPSection) -> ElasticReport:
    """Solve the elastic problem on the case's first mesh and read off the slacks."""
    problem = elastic_problem(params, ocp)
    within_bound = ocp.model_copy(
        update={"guess_torque_max": min(ocp.guess_torque_max, params.torque_bound)}
    )
    apply_simulation_guess(problem, guess_simulation(params, within_bound))
    solution = solve_on_mesh(problem, SolveOptions(refine=False), check=False)
    if solution.status != "optimal":
        return ElasticReport(solution.status)
    shortfall = max(
        float(np.max(solution.phase(name).controls[1])) for name in (COIL_OFF, STRAIGHT)
    )
    violations = {"omega >= omega_min": max(shortfall, 0.0)}
    for name, _ in FINAL_CONDITIONS:
        above = solution.parameters[f"{name}_above"]
        below = solution.parameters[f"{name}_below"]
        violations[f"final {name}"] = max(float(above + below), 0.0)
    return ElasticReport("optimal", violations)


def diagnose(params: WebParameters, ocp: OCPSection) -> list[str]:
    """One line per finding: the momentum budget, then the elastic solve."""
    return [momentum_budget(params).message(), elastic_solve(params, ocp).message()]
