"""The optimal control problem model (thesis Eqs. 3.44–3.47), built in Python or from TOML.

A :class:`Problem` has constants, static parameters, one or more :class:`Phase` objects, a Bolza
cost (a Mayer term over endpoint values plus a Lagrange integrand per phase) and boundary
constraints over endpoint values of any phases (linkages are boundary constraints that join two
phases).  Expressions are :mod:`workbench.ocp.expr` trees or, for model-based dynamics, a Python
vector field ``f(env, m) -> {state: value}`` written against a math namespace.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from workbench.errors import InputError
from workbench.mathns import MathNamespace
from workbench.ocp.expr import EndpointRef, Expr, Symbol, as_expr, final, final_time, initial
from workbench.ocp.expr import initial_time as initial_time_ref

VectorField = Callable[[Mapping[str, Any], MathNamespace], Mapping[str, Any]]
GuessFunction = Callable[[np.ndarray], Mapping[str, np.ndarray]]
RESERVED_NAMES = frozenset({"t", "pi"})


def _finite_or_inf(value: float, where: str) -> float:
    value = float(value)
    if math.isnan(value):
        raise InputError(where, "is NaN", "give a number (or leave the bound out)")
    return value


@dataclass(frozen=True)
class Bound:
    """A closed interval ``lower <= value <= upper`` (infinite ends allowed)."""

    lower: float = -math.inf
    upper: float = math.inf

    @classmethod
    def of(cls, spec: Bound | float | tuple[float, float] | None) -> Bound | None:
        """A bound from a number (fixed value), a pair, or a bound."""
        if spec is None or isinstance(spec, Bound):
            return spec
        if isinstance(spec, tuple):
            return cls(*spec)
        return cls(float(spec), float(spec))

    def check(self, where: str) -> None:
        lower = _finite_or_inf(self.lower, f"{where}.lower")
        upper = _finite_or_inf(self.upper, f"{where}.upper")
        if lower > upper:
            raise InputError(
                where, f"lower bound {lower:g} exceeds upper bound {upper:g}", "swap them"
            )
        if lower == math.inf or upper == -math.inf:  # e.g. "1e999": IPOPT crashed on it
            raise InputError(
                where, "lower is +inf or upper is -inf: no value meets it", "give finite bounds"
            )

    @property
    def fixed(self) -> bool:
        return self.lower == self.upper

    def intersect(self, other: Bound | None) -> Bound:
        if other is None:
            return self
        return Bound(max(self.lower, other.lower), min(self.upper, other.upper))

    def finite_values(self) -> list[float]:
        return [v for v in (self.lower, self.upper) if math.isfinite(v)]


@dataclass
class Variable:
    """A state, control or static parameter with bounds, guess and optional scale."""

    name: str
    bound: Bound = field(default_factory=Bound)
    initial: Bound | None = None
    final: Bound | None = None
    guess: float | tuple[float, float] | None = None
    scale: float | None = None

    @property
    def symbol(self) -> Symbol:
        return Symbol(self.name)

    def check(self, where: str) -> None:
        self.bound.check(where)
        for label, bound in (("initial", self.initial), ("final", self.final)):
            if bound is not None:
                bound.check(f"{where}.{label}")
                joint = self.bound.intersect(bound)
                if joint.lower > joint.upper:
                    raise InputError(f"{where}.{label}", "lies outside the variable's bounds")
        guesses = self.guess if isinstance(self.guess, tuple) else (self.guess,)
        for value in guesses:
            if value is not None and not math.isfinite(float(value)):
                raise InputError(f"{where}.guess", "is not a finite number")
        if self.scale is not None and not (math.isfinite(self.scale) and self.scale > 0):
            raise InputError(f"{where}.scale", "must be a positive finite number")

    def magnitude(self) -> float:
        """A typical size for scaling: the largest finite |bound| or |guess| (1 if all are 0)."""
        values = self.bound.finite_values()
        for bound in (self.initial, self.final):
            if bound is not None:
                values += bound.finite_values()
        guesses = self.guess if isinstance(self.guess, tuple) else (self.guess,)
        values += [g for g in guesses if g is not None]
        largest = max((abs(v) for v in values), default=0.0)
        return largest if largest > 0 else 1.0

    def guess_endpoints(self) -> tuple[float, float]:
        """Start and end values for a linear first guess."""
        if isinstance(self.guess, tuple):
            return float(self.guess[0]), float(self.guess[1])

        def pick(bound: Bound | None) -> float | None:
            if bound is not None and bound.fixed:
                return bound.lower
            return None

        middle = self.guess if self.guess is not None else self._middle()
        start, end = pick(self.initial), pick(self.final)
        return (middle if start is None else start, middle if end is None else end)

    def _middle(self) -> float:
        lower, upper = self.bound.lower, self.bound.upper
        if math.isfinite(lower) and math.isfinite(upper):
            return 0.5 * (lower + upper)
        if math.isfinite(lower):
            return max(lower, 0.0)
        if math.isfinite(upper):
            return min(upper, 0.0)
        return 0.0


@dataclass
class PhaseTime:
    """Initial or final time of a phase: fixed (lower == upper) or free within bounds."""

    lower: float
    upper: float
    guess: float | None = None

    @classmethod
    def of(cls, spec: PhaseTime | float | tuple[float, float, float]) -> PhaseTime:
        if isinstance(spec, PhaseTime):
            return spec
        if isinstance(spec, tuple):
            return cls(*spec)
        return cls(float(spec), float(spec), float(spec))

    @property
    def fixed(self) -> bool:
        return self.lower == self.upper

    @property
    def value_guess(self) -> float:
        if self.guess is not None:
            return self.guess
        if self.fixed or not math.isfinite(self.upper):
            return self.lower
        return 0.5 * (self.lower + self.upper)

    def check(self, where: str) -> None:
        Bound(self.lower, self.upper).check(where)
        if not (math.isfinite(self.lower) and math.isfinite(self.upper)):
            raise InputError(where, "time bounds must be finite", "give lower and upper")


@dataclass
class Constraint:
    """``lower <= expr <= upper`` (path constraint in a phase, or over endpoint values)."""

    expr: Expr
    bound: Bound
    label: str


@dataclass
class Mesh:
    """Segments of a phase: boundaries as fractions of its duration, and LGL degree per segment."""

    fractions: tuple[float, ...]
    degrees: tuple[int, ...]

    @classmethod
    def uniform(cls, segments: int, nodes: int) -> Mesh:
        """``segments`` equal segments of ``nodes`` LGL points each (degree ``nodes − 1``)."""
        return cls(tuple(np.linspace(0.0, 1.0, segments + 1)), (nodes - 1,) * segments)

    @property
    def segments(self) -> int:
        return len(self.degrees)

    @property
    def total_nodes(self) -> int:
        """Distinct state nodes: segments share their end points."""
        return sum(self.degrees) + 1

    def check(self, where: str) -> None:
        if len(self.fractions) != len(self.degrees) + 1 or not self.degrees:
            raise InputError(where, "needs one more segment boundary than degrees")
        if any(d < 1 for d in self.degrees):
            raise InputError(f"{where}.nodes", "every segment needs at least 2 nodes")
        f = np.asarray(self.fractions)
        if f[0] != 0.0 or f[-1] != 1.0 or np.any(np.diff(f) <= 0):
            raise InputError(f"{where}.fractions", "must increase strictly from 0 to 1")


@dataclass
class Phase:
    """One phase: states, controls, times, dynamics, Lagrange cost, path constraints, mesh."""

    name: str
    initial_time: PhaseTime
    final_time: PhaseTime
    mesh: Mesh
    states: dict[str, Variable] = field(default_factory=dict)
    controls: dict[str, Variable] = field(default_factory=dict)
    dynamics: dict[str, Expr] | None = None
    vector_field: VectorField | None = None
    lagrange: Expr | None = None
    path: list[Constraint] = field(default_factory=list)
    guess_function: GuessFunction | None = None
    #: First guess when none is given: "linear" or "simulate" (forward simulation).
    guess_kind: str = "linear"

    def add_state(
        self,
        name: str,
        lower=-math.inf,
        upper=math.inf,
        *,
        initial=None,
        final=None,
        guess=None,
        scale=None,
    ) -> Symbol:
        """Declare a state; ``initial``/``final`` are a value (fixed) or a (lower, upper) pair."""
        self.states[name] = Variable(
            name, Bound(lower, upper), Bound.of(initial), Bound.of(final), guess, scale
        )
        return Symbol(name)

    def add_control(
        self, name: str, lower=-math.inf, upper=math.inf, *, guess=None, scale=None
    ) -> Symbol:
        """Declare a control."""
        self.controls[name] = Variable(name, Bound(lower, upper), guess=guess, scale=scale)
        return Symbol(name)

    def set_dynamics(self, rhs: Mapping[Symbol | str, Any] | VectorField) -> None:
        """ẋ = f: a mapping state → expression, or a model vector field ``f(env, m)``."""
        if callable(rhs):
            self.vector_field, self.dynamics = rhs, None
        else:
            self.dynamics = {
                (k.name if isinstance(k, Symbol) else k): as_expr(v) for k, v in rhs.items()
            }
            self.vector_field = None

    def set_lagrange(self, integrand: Any) -> None:
        """The Lagrange term of the Bolza cost (Eq. 3.44) integrated over this phase."""
        self.lagrange = as_expr(integrand)

    def add_path(
        self, expr: Any, lower=-math.inf, upper=math.inf, label: str | None = None
    ) -> None:
        """A path constraint ``lower <= expr(x, u, p, t) <= upper`` (Eq. 3.47)."""
        self.path.append(
            Constraint(as_expr(expr), Bound(lower, upper), label or f"path {len(self.path)}")
        )

    def rhs(self, env: Mapping[str, Any], m: MathNamespace) -> dict[str, Any]:
        """Evaluate the dynamics for every state."""
        if self.vector_field is not None:
            values = dict(self.vector_field(env, m))
        else:
            values = {name: expr.evaluate(env, m) for name, expr in (self.dynamics or {}).items()}
        return {name: values[name] for name in self.states}

    @property
    def state_names(self) -> list[str]:
        return list(self.states)

    @property
    def control_names(self) -> list[str]:
        return list(self.controls)


@dataclass
class Problem:
    """A multi-phase Bolza optimal control problem (Eqs. 3.44–3.47)."""

    name: str
    constants: dict[str, float] = field(default_factory=dict)
    parameters: dict[str, Variable] = field(default_factory=dict)
    phases: list[Phase] = field(default_factory=list)
    mayer: Expr | None = None
    boundary: list[Constraint] = field(default_factory=list)

    # -- builder ---------------------------------------------------------------------------
    def add_phase(
        self, name: str, *, initial_time, final_time, segments: int = 4, nodes: int = 10
    ) -> Phase:
        """Add a phase with times (a number = fixed, a PhaseTime = free) and a uniform mesh."""
        phase = Phase(
            name,
            PhaseTime.of(initial_time),
            PhaseTime.of(final_time),
            Mesh.uniform(segments, nodes),
        )
        self.phases.append(phase)
        return phase

    def add_parameter(
        self, name: str, lower=-math.inf, upper=math.inf, *, guess=None, scale=None
    ) -> Symbol:
        """A static parameter, one value for the whole problem."""
        self.parameters[name] = Variable(name, Bound(lower, upper), guess=guess, scale=scale)
        return Symbol(name)

    def constant(self, name: str) -> Symbol:
        """The symbol of a declared constant."""
        if name not in self.constants:
            raise KeyError(name)
        return Symbol(name)

    def minimize(self, mayer: Any = None) -> None:
        """Set the Mayer term of the cost (Lagrange terms are per phase)."""
        self.mayer = None if mayer is None else as_expr(mayer)

    def add_boundary(self, expr: Any, lower=0.0, upper=0.0, label: str | None = None) -> None:
        """A boundary condition over endpoint values, ``lower <= g <= upper`` (Eq. 3.46)."""
        label = label or f"boundary {len(self.boundary)}"
        self.boundary.append(Constraint(as_expr(expr), Bound(lower, upper), label))

    def link(
        self, left: str, right: str, states: list[str] | None = None, time: bool = True
    ) -> None:
        """Continuity linkage: ``right`` starts where and when ``left`` ends."""
        names = states if states is not None else self.phase(left).state_names
        for name in names:
            self.add_boundary(
                initial(name, right) - final(name, left), label=f"link {left}->{right}: {name}"
            )
        if time:
            self.add_boundary(
                initial_time_ref(right) - final_time(left), label=f"link {left}->{right}: t"
            )

    # -- queries ---------------------------------------------------------------------------
    def phase(self, name: str) -> Phase:
        for phase in self.phases:
            if phase.name == name or phase.name.replace("-", "_") == name:
                return phase
        known = ", ".join(p.name for p in self.phases)
        raise InputError("phase", f"unknown phase '{name}'", f"known phases: {known}")

    def resolve_endpoint(self, ref: EndpointRef) -> EndpointRef:
        """Fill in the phase of ``initial(x)`` (first phase with x) or ``final(x)`` (last one)."""
        if ref.phase is not None:
            phase = self.phase(ref.phase)
            if ref.name != "t" and ref.name not in phase.states:
                raise InputError("boundary", f"phase '{phase.name}' has no state '{ref.name}'")
            return EndpointRef(ref.which, ref.name, phase.name)
        holders = [p for p in self.phases if ref.name == "t" or ref.name in p.states]
        if not holders:
            raise InputError("boundary", f"no phase has a state '{ref.name}'")
        chosen = holders[0] if ref.which == "initial" else holders[-1]
        return EndpointRef(ref.which, ref.name, chosen.name)

    def endpoint_names(self) -> set[str]:
        return {name for phase in self.phases for name in phase.states}

    # -- validation ------------------------------------------------------------------------
    def validate(self) -> Problem:
        """Check names, bounds and expressions; resolve endpoint phases.  Returns ``self``."""
        if not self.phases:
            raise InputError(self.name, "has no phase", "add at least one [[phase]]")
        for name, value in self.constants.items():
            if not math.isfinite(value):
                raise InputError(f"constants.{name}", "is not a finite number")
        for name, variable in self.parameters.items():
            variable.check(f"parameters.{name}")
        seen = set()
        for phase in self.phases:
            if phase.name in seen:
                raise InputError(f"phase {phase.name}", "duplicate phase name")
            seen.add(phase.name)
            self._validate_phase(phase)
        if self.mayer is not None:
            self.mayer = self._resolve(self.mayer, "objective.mayer")
        for constraint in self.boundary:
            constraint.bound.check(constraint.label)
            constraint.expr = self._resolve(constraint.expr, constraint.label)
        return self

    def _resolve(self, expr: Expr, where: str) -> Expr:
        self._check_symbols(expr, set(self.constants) | set(self.parameters) | {"pi"}, where)
        return expr.map_endpoints(self.resolve_endpoint)

    def _check_symbols(self, expr: Expr, allowed: set[str], where: str) -> None:
        unknown = expr.symbols() - allowed
        if unknown:
            known = ", ".join(sorted(allowed))
            raise InputError(where, f"unknown name '{sorted(unknown)[0]}'", f"known names: {known}")

    def phase_names(self, phase: Phase) -> set[str]:
        """Symbols an expression inside ``phase`` may use."""
        return (
            set(phase.states)
            | set(phase.controls)
            | set(self.parameters)
            | set(self.constants)
            | {"t", "pi"}
        )

    def _validate_phase(self, phase: Phase) -> None:
        where = f"phase {phase.name}"
        phase.initial_time.check(f"{where}.initial_time")
        phase.final_time.check(f"{where}.final_time")
        if phase.final_time.upper <= phase.initial_time.lower:
            raise InputError(f"{where}.final_time", "must allow a time after the initial time")
        phase.mesh.check(f"{where}.mesh")
        if not phase.states:
            raise InputError(where, "has no states")
        names = list(phase.states) + list(phase.controls)
        clash = (set(phase.states) & set(phase.controls)) | (
            set(names) & (RESERVED_NAMES | set(self.constants) | set(self.parameters))
        )
        if clash:
            raise InputError(where, f"name '{sorted(clash)[0]}' is used twice", "rename it")
        for kind, table in (("states", phase.states), ("controls", phase.controls)):
            for name, variable in table.items():
                variable.check(f"{where}.{kind}.{name}")
        allowed = self.phase_names(phase)
        if phase.vector_field is None:
            dynamics = phase.dynamics or {}
            missing = [s for s in phase.states if s not in dynamics]
            if missing:
                raise InputError(
                    f"{where}.dynamics",
                    f"state '{missing[0]}' has no dynamics",
                    f'add {missing[0]} = "..."',
                )
            extra = [s for s in dynamics if s not in phase.states]
            if extra:
                raise InputError(f"{where}.dynamics.{extra[0]}", "is not a declared state")
            for name, expr in dynamics.items():
                self._check_symbols(expr, allowed, f"{where}.dynamics.{name}")
        if phase.lagrange is not None:
            self._check_symbols(phase.lagrange, allowed, f"{where}.lagrange")
        for constraint in phase.path:
            constraint.bound.check(f"{where}.{constraint.label}")
            self._check_symbols(constraint.expr, allowed, f"{where}.{constraint.label}")
