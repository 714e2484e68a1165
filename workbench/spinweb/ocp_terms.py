"""Costs and constraints of the spin-web OCPs as case-file expressions (thesis Eqs. 3.44–3.47).

A web or spool case states its Bolza cost and extra constraints in ``[ocp]``::

    parameters = { peak = { lower = 0.0, upper = 5e4 } }   # static decision parameters
    lagrange = "torque^2"                        # ∫ L dt on every phase (Eq. 3.44)
    mayer = "final_time()"                       # over endpoint values (Eq. 3.44)
    [[ocp.path]]                                 # lower <= g(x, u, t) <= upper (Eq. 3.47)
    expr = "P"; upper = 300.0; phase = "straight"  # phase left out: every phase
    [[ocp.boundary]]                             # over endpoint values (Eq. 3.46)
    expr = "final(omega) - omega_f"; lower = 0.0

in the one expression language of :mod:`workbench.ocp.parse`, over the phase's states and
controls, ``t``, the web parameters (:func:`parameter_constants`) and the model's derived
quantities, defined once in the model's regime outputs (:mod:`workbench.spinweb.models`) and
offered by name (:data:`QUANTITIES`): arm length L, arm tension nN (Eq. 3.19 / 3.30), power
P = M ω (Eq. 3.5), angular momentum H and kinetic energy E (docs/references.md §2).

``torque_rate_bound = Ṁ_max`` makes the torque a state (starting from M = 0) whose rate
``torque_rate`` is the control, bounded by ±Ṁ_max (:func:`torque_as_state`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from workbench.errors import InputError
from workbench.mathns import NUMPY, MathNamespace
from workbench.ocp.casefile import ConstraintSpec, constraint_from_spec
from workbench.ocp.expr import Expr, Formula
from workbench.ocp.model import Bound, Constraint, Phase, Problem, Variable
from workbench.ocp.parse import parse_expression
from workbench.ps.solution import PhaseSolution, Solution
from workbench.sim.hybrid import HybridModel

from .parameters import WebParameters

#: Name in expressions -> key of the regime outputs (None: P = M ω, Eq. 3.5).
QUANTITIES = {"L": "length", "nN": "tension", "P": None, "H": "H", "E": "E"}
TORQUE, TORQUE_RATE = "torque", "torque_rate"


class PathSpec(ConstraintSpec):
    """A path constraint of a model case: on the named phase, or on every phase.  ``scale``, a
    typical size of the expression, divides its NLP row and bounds (the rows are not scaled
    otherwise: ``nN >= 0`` on case 1 is reported infeasible unscaled, solved with scale = 1e3)."""

    phase: str | None = Field(
        None, description="phase the constraint holds on; every phase if left out [-]"
    )
    scale: float = Field(
        1.0, gt=0, description="typical size of the expression, divides its NLP row [case units]"
    )


class ParameterSpec(BaseModel):
    """A static decision parameter of the problem (one value for every phase), e.g. the peak
    torque of a min-max cost: ``mayer = "peak"`` with the path constraint ``torque - peak <= 0``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    lower: float = Field(description="lower bound of the decision parameter [case units]")
    upper: float = Field(description="upper bound of the decision parameter [case units]")
    guess: float | None = Field(
        None, description="first guess of the decision parameter [case units]"
    )

    @model_validator(mode="after")
    def _ordered(self) -> ParameterSpec:
        if self.lower > self.upper:
            raise ValueError(f"lower ({self.lower:g}) exceeds upper ({self.upper:g}); swap them")
        return self


class BolzaTerms(BaseModel):
    """The ``[ocp]`` keys that state the cost and constraints in the expression language."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    parameters: dict[str, ParameterSpec] = {}
    lagrange: str | None = Field(
        None, description="integrand of the Lagrange term, every phase (an expression) [cost/s]"
    )
    mayer: str | None = Field(
        None, description="Mayer term over endpoint values (an expression) [cost]"
    )
    path: list[PathSpec] = []
    boundary: list[ConstraintSpec] = []
    torque_rate_bound: float | None = Field(None, gt=0, description="Ṁ_max, |dM/dt| bound [N m/s]")
    #: The case kind's cost when the file states neither ``lagrange`` nor ``mayer``.
    default_lagrange: ClassVar[str]

    @property
    def integrand(self) -> str | None:
        """The Lagrange integrand: ``lagrange``, or :attr:`default_lagrange` when the file
        states no cost at all."""
        if self.lagrange is None and self.mayer is None:
            return self.default_lagrange
        return self.lagrange


def parameter_constants(params: WebParameters) -> dict[str, float]:
    """Every numeric web parameter by its case-file name, defaults resolved (J_hub, L_max, R)."""
    values = {
        name: float(value)
        for name, value in params.model_dump().items()
        if isinstance(value, int | float) and not isinstance(value, bool)
    }
    values["hub_inertia"] = params.hub_inertia_value
    values["max_length"] = params.max_length_value
    values["outer_radius"] = params.outer_radius_value
    return values


def _quantity(
    model: HybridModel, regime: str, key: str | None, controls: tuple[str, ...], p: Any
) -> Any:
    outputs = model.regimes[regime].outputs

    def function(env: Mapping[str, Any], m: MathNamespace) -> Any:
        if key is None:
            return env[TORQUE] * env[model.state_names[0]]
        x = [env[name] for name in model.state_names]
        return outputs(x, [env[name] for name in controls], p, m)[key]

    return function


def phase_quantities(
    model: HybridModel, regime: str, controls: tuple[str, ...], p: Any, phase: Phase
) -> dict[str, Formula]:
    """The derived quantities of ``regime`` as expression nodes (a state of the same name wins)."""
    uses = frozenset(model.state_names) | frozenset(controls)
    taken = set(phase.states) | set(phase.controls)
    return {
        name: Formula(name, _quantity(model, regime, key, controls, p), uses)
        for name, key in QUANTITIES.items()
        if name not in taken
    }


class TermBuilder:
    """Parses a case's :class:`BolzaTerms` onto a problem whose phases run the given regimes."""

    def __init__(
        self,
        problem: Problem,
        model: HybridModel,
        regimes: Mapping[str, str],
        controls: tuple[str, ...],
        p: Any,
    ):
        self.problem = problem
        self.quantities = {
            name: phase_quantities(model, regime, controls, p, problem.phase(name))
            for name, regime in regimes.items()
        }

    def phase_expr(self, text: str, phase: Phase, field: str) -> Expr:
        """``text`` over the phase's names, derived quantities replaced by their formulas."""
        quantities = self.quantities[phase.name]
        names = self.problem.phase_names(phase) | set(quantities)
        expr = parse_expression(text, where=field, names=names)
        return expr.map_symbols(lambda symbol: quantities.get(symbol.name, symbol))

    def endpoint_expr(self, text: str, field: str) -> Expr:
        names = set(self.problem.constants) | set(self.problem.parameters) | {"pi"}
        endpoints = self.problem.endpoint_names()
        return parse_expression(text, where=field, names=names, endpoint_states=endpoints)

    def apply(self, terms: BolzaTerms, lagrange: str | None) -> None:
        """Set the Lagrange integrand (``lagrange``, every phase), the Mayer term and the path
        and boundary constraints of ``terms``."""
        problem, constants = self.problem, self.problem.constants
        for name, spec in terms.parameters.items():
            if name in constants or name in QUANTITIES:
                raise InputError(
                    f"[ocp].parameters.{name}",
                    "is already a web parameter or a derived quantity",
                    "rename it",
                )
            problem.add_parameter(name, spec.lower, spec.upper, guess=spec.guess)
        for phase in problem.phases:
            if lagrange is not None:
                phase.set_lagrange(self.phase_expr(lagrange, phase, "[ocp].lagrange"))
        if terms.mayer is not None:
            problem.mayer = self.endpoint_expr(terms.mayer, "[ocp].mayer")
        for index, item in enumerate(terms.path):
            field = f"[ocp].path[{index}]"
            phases = problem.phases if item.phase is None else [self._phase(item.phase, field)]
            for phase in phases:
                expr = self.phase_expr(item.expr, phase, f"{field}.expr")
                constraint = constraint_from_spec(expr, item, field, constants)
                bound = Bound(
                    constraint.bound.lower / item.scale, constraint.bound.upper / item.scale
                )
                phase.path.append(Constraint(constraint.expr / item.scale, bound, constraint.label))
        for index, item in enumerate(terms.boundary):
            field = f"[ocp].boundary[{index}]"
            expr = self.endpoint_expr(item.expr, f"{field}.expr")
            problem.boundary.append(constraint_from_spec(expr, item, field, constants))

    def _phase(self, name: str, field: str) -> Phase:
        known = [phase.name for phase in self.problem.phases]
        for phase in self.problem.phases:
            if phase.name == name:
                return phase
        raise InputError(f"{field}.phase", f"unknown phase {name!r}", f"use {', '.join(known)}")


def torque_as_state(phase: Phase, rate_bound: float, start_at_rest: bool) -> None:
    """Make the torque a state with ``torque_rate`` (|Ṁ| ≤ ``rate_bound``) as its control;
    ``start_at_rest``: M = 0 at the phase start (the motor's torque builds up from zero)."""
    torque = phase.controls.pop(TORQUE)
    phase.states[TORQUE] = Variable(
        TORQUE, torque.bound, initial=Bound.of(0.0) if start_at_rest else None
    )
    phase.add_control(TORQUE_RATE, -rate_bound, rate_bound)
    model_field = phase.vector_field

    def vector_field(env: Mapping[str, Any], m: MathNamespace) -> dict[str, Any]:
        return {**model_field(env, m), TORQUE: env[TORQUE_RATE]}

    phase.set_dynamics(vector_field)


def torque_rate_series(t: np.ndarray, torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(t, dM/dt) of a simulated torque, for the first guess of ``torque_rate`` (repeated event
    times dropped)."""
    t, torque = np.asarray(t, float), np.asarray(torque, float)
    keep = np.concatenate([[True], np.diff(t) > 0])
    if keep.sum() < 2:
        return t[keep], np.zeros(keep.sum())
    return t[keep], np.gradient(torque[keep], t[keep])


def dense_values(phase: PhaseSolution, per_node: int = 20) -> dict[str, np.ndarray]:
    """States, controls and ``t`` of a solved phase on ``per_node`` points per node."""
    t = np.linspace(phase.t0, phase.tf, per_node * phase.mesh.total_nodes)
    return {**phase.interpolate(t), "t": t}


def node_values(phase: PhaseSolution, name: str) -> np.ndarray:
    """A state's or control's values at the phase's nodes."""
    if name in phase.state_names:
        return phase.states[phase.state_names.index(name)]
    return phase.controls[phase.control_names.index(name)]


def dense_minimum(
    solution: Solution,
    model: HybridModel,
    regimes: Mapping[str, str],
    controls: tuple[str, ...],
    p: Any,
    name: str,
) -> float:
    """The least value of a derived quantity (:data:`QUANTITIES`) on the dense interpolation of
    every phase, e.g. the arm tension nN the taut-arm model needs to stay ≥ 0."""
    lowest = math.inf
    for phase in solution.phases:
        values = dense_values(phase)
        function = _quantity(model, regimes[phase.name], QUANTITIES[name], controls, p)
        lowest = min(lowest, float(np.min(function(values, NUMPY))))
    return lowest
