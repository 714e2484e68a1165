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
bound.  What still needs a nonzero slack is reported as violated, with the amount.  The elastic
problem is built and solved by :mod:`workbench.ps.elastic`.

Limits (issue 19): the elastic solve keeps the case's path constraints and torque-rate bound hard,
so an infeasible power limit shows up as "omega >= omega_min misses by …".  :func:`limit_blame`
solves the elastic problem again with those limits taken out (the path constraints dropped, the
rate bound raised to M_max per millisecond, so that a cost naming ``torque_rate`` stays valid):
if everything can then be met, the limits are to blame; otherwise they are not the (only) cause.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from workbench.mathns import NUMPY
from workbench.ps.elastic import ElasticReport, SoftBound, SoftFinal
from workbench.ps.elastic import elastic_solve as core_elastic_solve

from . import hub_coiled as hc
from .models import hub_coiled_initial_state
from .ocp import COIL_OFF, STRAIGHT, OCPSection, apply_simulation_guess, guess_simulation, web_ocp
from .parameters import WebParameters

#: Final conditions made elastic: state name and its target (a parameter name, or None for 0);
#: a miss is weighed in the state's own units (rad/s, rad).
FINAL_CONDITIONS = (("omega", "omega_f"), ("alpha", None), ("alpha_dot", None))
#: Weight of the ℓ1 penalty (large enough that IPOPT's barrier leaves no slack on a feasible case).
PENALTY = 1e4
#: What an infeasible elastic problem says about the deployment.
INFEASIBLE_HINT = (
    "even with soft omega_min and final conditions the hub cannot be kept spinning forward "
    "(omega >= 0) with 0 <= M <= torque_bound; raise torque_bound"
)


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


def elastic_solve(params: WebParameters, ocp: OCPSection) -> ElasticReport:
    """Solve the elastic problem on the case's first mesh and read off the slacks."""
    problem = web_ocp(params, ocp, "elastic")
    within_bound = ocp.model_copy(
        update={"guess_torque_max": min(ocp.guess_torque_max, params.torque_bound)}
    )
    apply_simulation_guess(problem, guess_simulation(params, within_bound))
    report = core_elastic_solve(problem, *_soft_constraints(params))
    return replace(report, infeasible_hint=INFEASIBLE_HINT)


def _soft_constraints(params: WebParameters) -> tuple[list[SoftBound], list[SoftFinal]]:
    """ω ≥ ω_min on both phases (ω ≥ 0 stays hard) and the final conditions of FINAL_CONDITIONS."""
    omega_min = params.omega_min
    floor = SoftBound(
        "omega",
        (COIL_OFF, STRAIGHT),
        weight=PENALTY / (params.final_time * omega_min),
        hard_limit=0.0,  # the hub keeps spinning forward
        shortfall_max=max(omega_min, 1e-3),
        label="omega >= omega_min",
    )
    finals = [
        SoftFinal(name, STRAIGHT, getattr(params, target) if target else 0.0, weight=PENALTY)
        for name, target in FINAL_CONDITIONS
    ]
    return [floor], finals


#: The torque-rate bound of the relaxed problem, per unit of M_max [1/s]: M_max in a millisecond.
FREE_RATE = 1e3


def stated_limits(ocp: OCPSection) -> list[str]:
    """The case's own limits by name: each ``[[ocp.path]]`` entry and ``torque_rate_bound``."""
    names = [item.name or f"[ocp].path[{index}] {item.expr}" for index, item in enumerate(ocp.path)]
    if ocp.torque_rate_bound is not None:
        names.append(f"torque_rate_bound = {ocp.torque_rate_bound:g}")
    return names


def limit_blame(
    params: WebParameters, ocp: OCPSection, report: ElasticReport | None = None
) -> str | None:
    """One diagnosis line on the case's limits, given the case's own elastic ``report`` (solved
    here when None); None when it states no limits, or when its elastic solve needs no slack
    (then nothing stated is violated and nothing is to blame)."""
    limits = stated_limits(ocp)
    if not limits:
        return None
    if not (report or elastic_solve(params, ocp)).violated:
        return None
    rate = None if ocp.torque_rate_bound is None else FREE_RATE * params.torque_bound
    relaxed = elastic_solve(params, ocp.model_copy(update={"path": [], "torque_rate_bound": rate}))
    listed = ", ".join(limits)
    if relaxed.success and not relaxed.violated:
        return f"without {listed} every stated constraint can be met: {listed} makes it infeasible"
    return f"without {listed} still: {relaxed.message()}"


def diagnose(params: WebParameters, ocp: OCPSection) -> list[str]:
    """One line per finding: the momentum budget, the elastic solve, and (for a case with
    limits of its own, when the elastic solve needs slack) whether those limits are to blame."""
    report = elastic_solve(params, ocp)
    blame = limit_blame(params, ocp, report)
    return [momentum_budget(params).message(), report.message(), *([blame] if blame else [])]
