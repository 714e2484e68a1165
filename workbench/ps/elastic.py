"""The elastic (phase-1) problem: which stated constraints of an OCP cannot be met, by how much.

Chosen constraints are made soft and the cost becomes their weighted ℓ1 violation (an exact
penalty: every slack is zero when the problem is feasible); every other constraint stays hard.

- A state path bound, lower ``x ≥ b`` (upper ``x ≤ b``) on the named phases, through a
  shortfall control s ≥ 0: ``x + s ≥ b`` (``x − s ≤ b``), costing ``weight · ∫ s dt``; the
  state's own bound becomes ``hard_limit`` (unbounded by default).
- A final condition ``x(t_f) = target`` through split slack parameters e⁺, e⁻ ≥ 0:
  ``x(t_f) − target − e⁺ + e⁻ = 0``, costing ``weight · (e⁺ + e⁻)``.

The elastic solve runs on the problem's first mesh and reports, per soft constraint, the slack
it still needs (the largest shortfall over the nodes, or e⁺ + e⁻).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.ocp.expr import Expr, Symbol, final
from workbench.ocp.model import Bound, Problem
from workbench.ps.mesh_solve import SolveOptions, solve_on_mesh
from workbench.ps.solution import Solution
from workbench.results import SolveStatus, StatusResult

#: A slack above this counts as a violated constraint (in the constrained quantity's units).
VIOLATION_FLOOR = 1e-6


@dataclass(frozen=True)
class SoftBound:
    """A state's lower or upper path bound on ``phases``, made soft (module docstring)."""

    state: str
    phases: tuple[str, ...]
    side: str = "lower"
    weight: float = 1.0
    hard_limit: float | None = None
    shortfall_max: float = math.inf
    label: str | None = None

    @property
    def control(self) -> str:
        return f"{self.state}_{'shortfall' if self.side == 'lower' else 'excess'}"

    @property
    def name(self) -> str:
        return self.label or f"{self.state} {'>=' if self.side == 'lower' else '<='} bound"


@dataclass(frozen=True)
class SoftFinal:
    """The final condition ``state(t_f) = target`` of ``phase``, made soft (module docstring)."""

    state: str
    phase: str
    target: float
    weight: float = 1.0
    label: str | None = None

    @property
    def slacks(self) -> tuple[str, str]:
        return f"{self.state}_above", f"{self.state}_below"

    @property
    def name(self) -> str:
        return self.label or f"final {self.state}"


@dataclass
class ElasticReport(StatusResult):
    """The elastic solve's outcome: each soft constraint with the slack it still needs."""

    status: SolveStatus
    violations: dict[str, float] = field(default_factory=dict)
    #: Why an infeasible elastic problem matters (what the hard constraints leave no room for).
    infeasible_hint: str = "the constraints left hard admit no solution"

    success_status: ClassVar[str] = "optimal"

    @property
    def violated(self) -> list[str]:
        return [name for name, amount in self.violations.items() if amount > VIOLATION_FLOOR]

    def message(self) -> str:
        if self.status == "infeasible":
            return f"elastic solve infeasible: {self.infeasible_hint}"
        if not self.success:
            return f"elastic solve did not finish ({self.status}): no constraint diagnosis"
        if not self.violated:
            return "elastic solve: every stated constraint can be met (the failure is numerical)"
        parts = [f"{name} misses by {self.violations[name]:.3g}" for name in self.violated]
        return "elastic solve: " + "; ".join(parts)

    def to_dataframe(self) -> pd.DataFrame:
        """One row per soft constraint: the slack it still needs and whether it is violated."""
        rows = [
            {"constraint": name, "violation": amount, "violated": name in self.violated}
            for name, amount in self.violations.items()
        ]
        return pd.DataFrame(rows, columns=["constraint", "violation", "violated"])

    def summary(self) -> dict:
        return {
            "status": self.status,
            "message": self.message(),
            "violations": self.violations,
            "violated": self.violated,
        }


def _check_weight(weight: float, where: str) -> None:
    if not (math.isfinite(weight) and weight > 0):
        raise InputError(f"{where}.weight", f"must be a positive number (got {weight!r})")


def _soften_bound(problem: Problem, soft: SoftBound) -> dict[str, Expr]:
    """Apply ``soft`` to its phases; returns each phase's weighted shortfall integrand."""
    where = f"elastic bound {soft.state}"
    if soft.side not in ("lower", "upper"):
        raise InputError(f"{where}.side", f"unknown side '{soft.side}'", "use lower or upper")
    _check_weight(soft.weight, where)
    lower = soft.side == "lower"
    unbounded = -math.inf if lower else math.inf
    hard = unbounded if soft.hard_limit is None else soft.hard_limit
    integrands = {}
    for name in soft.phases:
        phase = problem.phase(name)
        variable = phase.states.get(soft.state)
        if variable is None:
            raise InputError(where, f"phase '{phase.name}' has no state '{soft.state}'")
        old = variable.bound
        value = old.lower if lower else old.upper
        if not math.isfinite(value):
            raise InputError(where, f"has no finite {soft.side} bound in phase '{phase.name}'")
        variable.bound = Bound(hard, old.upper) if lower else Bound(old.lower, hard)
        if soft.control in phase.controls:
            raise InputError(where, f"is made soft twice in phase '{phase.name}'", "give it once")
        shortfall = phase.add_control(soft.control, 0.0, soft.shortfall_max)
        state = Symbol(soft.state)
        if lower:
            phase.add_path(state + shortfall, value, math.inf, soft.name)
        else:
            phase.add_path(state - shortfall, -math.inf, value, soft.name)
        integrands[phase.name] = soft.weight * shortfall
    return integrands


def _soften_final(problem: Problem, soft: SoftFinal) -> Expr:
    """Apply ``soft``; returns its weighted slack cost."""
    where = f"elastic final {soft.state}"
    _check_weight(soft.weight, where)
    phase = problem.phase(soft.phase)
    if soft.state not in phase.states:
        raise InputError(where, f"phase '{phase.name}' has no state '{soft.state}'")
    if any(name in problem.parameters for name in soft.slacks):
        raise InputError(where, "is made soft twice", "give it once")
    phase.states[soft.state].final = None
    above, below = (problem.add_parameter(name, 0.0, math.inf, guess=0.0) for name in soft.slacks)
    problem.add_boundary(
        final(soft.state, phase.name) - soft.target - above + below, label=soft.name
    )
    return soft.weight * (above + below)


def elastic_problem(
    problem: Problem, bounds: Sequence[SoftBound] = (), finals: Sequence[SoftFinal] = ()
) -> Problem:
    """A copy of ``problem`` with ``bounds`` and ``finals`` soft and the ℓ1 cost (module
    docstring); the original cost is dropped."""
    if not bounds and not finals:
        raise InputError("elastic problem", "no constraint made soft", "give bounds or finals")
    elastic = copy.deepcopy(problem)
    for phase in elastic.phases:
        phase.lagrange = None
    for soft in bounds:
        for name, integrand in _soften_bound(elastic, soft).items():
            phase = elastic.phase(name)
            phase.lagrange = integrand if phase.lagrange is None else phase.lagrange + integrand
    mayer = None
    for soft in finals:
        cost = _soften_final(elastic, soft)
        mayer = cost if mayer is None else mayer + cost
    elastic.minimize(mayer)
    return elastic.validate()


def elastic_solve(
    problem: Problem,
    bounds: Sequence[SoftBound] = (),
    finals: Sequence[SoftFinal] = (),
    options: SolveOptions | None = None,
) -> ElasticReport:
    """Solve the elastic problem on the first mesh and read off each soft constraint's slack."""
    elastic = elastic_problem(problem, bounds, finals)
    options = replace(options or SolveOptions(), refine=False)
    solution = solve_on_mesh(elastic, options, check=False)
    if not solution.success:
        return ElasticReport(solution.status)
    violations = {}
    for soft in bounds:
        shortfall = max(
            _largest_control(solution, elastic, name, soft.control) for name in soft.phases
        )
        violations[soft.name] = max(shortfall, 0.0)
    for soft in finals:
        above, below = (solution.parameters[name] for name in soft.slacks)
        violations[soft.name] = max(float(above + below), 0.0)
    return ElasticReport("optimal", violations)


def _largest_control(solution: Solution, problem: Problem, phase: str, control: str) -> float:
    """The largest nodal value of ``control`` in ``phase`` of ``solution``."""
    phase_model = problem.phase(phase)
    index = phase_model.control_names.index(control)
    return float(np.max(solution.phase(phase_model.name).controls[index]))
