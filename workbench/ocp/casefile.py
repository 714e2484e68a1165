"""TOML case files → validated :class:`~workbench.ocp.model.Problem` (schema in the README).

The file is read by :func:`workbench.tomlfile.read_toml` (through the front door
:func:`workbench.spinweb.case.load_case`), its shape checked by pydantic models (unknown keys are
errors, so typos do not pass silently), and every expression string goes through the allowlisted
parser of :mod:`workbench.ocp.parse`.  Numbers may be written as expressions of the constants
(``lower = "-pi/2"``).  Any problem raises a one-line :class:`~workbench.errors.InputError`
naming the file and the field.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from workbench.errors import InputError, input_error_from
from workbench.limits import MAX_NODES_PER_SEGMENT, MAX_SEGMENTS, MAX_TOTAL_NODES
from workbench.mathns import NUMPY
from workbench.numbers import Bound as BoundValue
from workbench.numbers import infinity
from workbench.ocp.model import Bound, Constraint, Mesh, Phase, PhaseTime, Problem, Variable
from workbench.ocp.parse import parse_expression
from workbench.ps.mesh_solve import SolveOptions, check_nlp_size
from workbench.ps.solution import MeshIteration, Solution
from workbench.ps.solve import solve

#: A finite number, or an expression of the constants; a bound may also be ±inf (no bound).
Number = float | str
BoundNumber = BoundValue | str
#: Case-file keys that were renamed, (table, old key) -> new key: an old key is a one-line error.
RENAMED_KEYS = {("reference", "tolerance"): "reference_tol"}


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class IntervalSpec(_Strict):
    lower: BoundNumber = Field(-math.inf, description="lower end of the interval [case units]")
    upper: BoundNumber = Field(math.inf, description="upper end of the interval [case units]")


class TimeSpec(_Strict):
    lower: Number = Field(description="lower bound of the time [case units]")
    upper: Number = Field(description="upper bound of the time [case units]")
    guess: Number | None = Field(None, description="first guess of the time [case units]")


class StateSpec(_Strict):
    lower: BoundNumber = Field(-math.inf, description="lower bound of the state [case units]")
    upper: BoundNumber = Field(math.inf, description="upper bound of the state [case units]")
    initial: Number | IntervalSpec | None = Field(
        None, description="initial value (or interval) of the state [case units]"
    )
    final: Number | IntervalSpec | None = Field(
        None, description="final value (or interval) of the state [case units]"
    )
    guess: Number | tuple[Number, Number] | None = Field(
        None, description="first guess, a value or (initial, final) [case units]"
    )
    scale: Number | None = Field(None, description="typical size of the state [case units]")


class ControlSpec(_Strict):
    lower: BoundNumber = Field(-math.inf, description="lower bound [case units]")
    upper: BoundNumber = Field(math.inf, description="upper bound [case units]")
    guess: Number | None = Field(None, description="first guess [case units]")
    scale: Number | None = Field(None, description="typical size [case units]")


class ConstraintSpec(_Strict):
    expr: str = Field(
        description="the constrained expression of states, controls and constants [-]"
    )
    lower: BoundNumber | None = Field(
        None, description="lower bound of the expression [case units]"
    )
    upper: BoundNumber | None = Field(
        None, description="upper bound of the expression [case units]"
    )
    name: str | None = Field(None, description="name of the constraint in messages and tables [-]")


class PhaseSpec(_Strict):
    name: str = Field(description="the phase's name [-]")
    initial_time: Number | TimeSpec = Field(
        description="t₀, the phase's initial time (or its bounds) [case units]"
    )
    final_time: Number | TimeSpec = Field(
        description="t_f, the phase's final time (or its bounds) [case units]"
    )
    segments: int = Field(4, ge=1, le=MAX_SEGMENTS, description="segments of the initial mesh [-]")
    nodes: int = Field(10, ge=2, le=MAX_NODES_PER_SEGMENT, description="nodes per segment [-]")
    lagrange: str | None = Field(
        None, description="integrand of the phase's Lagrange term (an expression) [cost/s]"
    )
    guess: str = Field(
        "linear", pattern="^(linear|simulate)$", description="first guess: linear or simulate [-]"
    )
    states: dict[str, StateSpec]
    controls: dict[str, ControlSpec] = {}
    dynamics: dict[str, str]
    path: list[ConstraintSpec] = []


class ObjectiveSpec(_Strict):
    mayer: str | None = Field(
        None, description="Mayer term over endpoint values (an expression) [cost]"
    )


class LinkageSpec(_Strict):
    left: str = Field(description="phase that ends at the link [-]")
    right: str = Field(description="phase that starts at the link [-]")
    states: list[str] | None = None
    time: bool = Field(True, description="link the phase times too [-]")


class ReferenceSpec(_Strict):
    """A published optimum to compare with (benchmarks): ``reference_tol`` bounds the error of
    the solved objective, relative unless ``absolute``."""

    objective: float = Field(description="the published optimal objective [case units]")
    reference_tol: float = Field(
        gt=0, description="bound on the objective's error, relative unless absolute [-]"
    )
    absolute: bool = Field(False, description="reference_tol is an absolute error [-]")
    source: str = Field(description="where the published optimum comes from [-]")
    note: str | None = Field(None, description="a note on the reference [-]")

    def error(self, objective: float) -> float:
        """The error of ``objective`` in the sense of ``reference_tol``."""
        difference = abs(objective - self.objective)
        return difference if self.absolute else difference / max(abs(self.objective), 1e-300)


class SolverSpec(_Strict):
    """Defaults for solving this case (the CLI's options override them)."""

    solver: str | None = Field(None, description="NLP backend (solvers.BACKENDS) [-]")
    mesh_tol: float | None = Field(
        None, gt=0, description="relative mesh error that ends refinement [-]"
    )
    objective_tol: float | None = Field(
        None, gt=0, description="relative objective change that ends refinement [-]"
    )
    nlp_tol: float | None = Field(None, gt=0, description="tolerance of the NLP solver [-]")
    max_mesh_iterations: int | None = Field(
        None, ge=1, le=100, description="most mesh refinement passes [-]"
    )
    max_segments: int | None = Field(
        None, ge=1, le=MAX_TOTAL_NODES, description="most mesh segments [-]"
    )
    max_nodes: int | None = Field(None, ge=2, le=MAX_TOTAL_NODES, description="most mesh nodes [-]")
    #: Wall-clock budget of a solve [s]; the CLI's --max-seconds overrides it.
    max_seconds: float | None = Field(None, gt=0, description="wall-clock budget of a solve [s]")
    refine: bool | None = Field(None, description="refine the mesh after the first solve [-]")
    #: Passed to the backend as is, e.g. ``{ hessian_approximation = "limited-memory" }`` for sqp.
    backend_options: dict[str, str | bool | int | float] | None = None

    def options(self) -> dict[str, Any]:
        """The keyword arguments of ``SolveOptions`` this section sets."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class CaseSpec(_Strict):
    name: str = Field(max_length=200)
    description: str | None = None
    constants: dict[str, Number] = {}
    parameters: dict[str, ControlSpec] = {}
    phase: list[PhaseSpec] = Field(min_length=1)
    objective: ObjectiveSpec = ObjectiveSpec()
    boundary: list[ConstraintSpec] = []
    linkage: list[LinkageSpec] = []
    reference: ReferenceSpec | None = None
    solver: SolverSpec = SolverSpec()

    @model_validator(mode="after")
    def _mesh_size(self) -> CaseSpec:
        total = sum(phase.segments * phase.nodes for phase in self.phase)
        if total > MAX_TOTAL_NODES:
            raise ValueError(
                f"phase: the initial mesh has {total} nodes (segments x nodes over the phases), "
                f"above the limit of {MAX_TOTAL_NODES}; use fewer segments or nodes"
            )
        return self


class _Builder:
    """Turns a validated :class:`CaseSpec` into a :class:`Problem`."""

    def __init__(self, spec: CaseSpec | None, source: str):
        self.spec = spec
        self.source = source
        self.constants: dict[str, float] = {}

    def where(self, field: str) -> str:
        return f"{self.source}: {field}" if self.source else field

    def number(
        self, value: Number | None, field: str, default: float | None = None, bound: bool = False
    ) -> float | None:
        """A number, or an expression of the constants evaluated to one; a ``bound`` may be
        ±inf (no bound), any other number must be finite."""
        if value is None:
            return default
        if bound and infinity(value) is not None:
            return infinity(value)
        if isinstance(value, str):
            expr = parse_expression(
                value, where=self.where(field), names=set(self.constants) | {"pi"}
            )
            value = expr.evaluate({**self.constants, "pi": math.pi}, NUMPY)
        value = float(value)
        if math.isnan(value):
            raise InputError(self.where(field), "is NaN", "give a number")
        if math.isinf(value) and not bound:
            raise InputError(self.where(field), f"must be finite (got {value})", "give a number")
        return value

    def build(self) -> Problem:
        for name, value in self.spec.constants.items():
            constant = self.number(value, f"constants.{name}")
            if not math.isfinite(constant):
                raise InputError(self.where(f"constants.{name}"), "is not finite")
            self.constants[name] = constant
        problem = Problem(self.spec.name, constants=dict(self.constants))
        for name, par in self.spec.parameters.items():
            problem.parameters[name] = self.variable(name, par, f"parameters.{name}")
        for index, phase_spec in enumerate(self.spec.phase):
            problem.phases.append(self.phase(problem, phase_spec, f"phase[{index}]"))
        endpoint_states = problem.endpoint_names()
        if self.spec.objective.mayer is not None:
            problem.mayer = self.expr(
                problem, self.spec.objective.mayer, "objective.mayer", endpoint_states
            )
        for index, item in enumerate(self.spec.boundary):
            field = f"boundary[{index}]"
            expr = self.expr(problem, item.expr, f"{field}.expr", endpoint_states)
            problem.boundary.append(self.constraint(expr, item, field))
        for index, link in enumerate(self.spec.linkage):
            for side in (link.left, link.right):
                try:
                    problem.phase(side)
                except InputError:
                    raise InputError(
                        self.where(f"linkage[{index}]"), f"unknown phase '{side}'"
                    ) from None
            problem.link(link.left, link.right, link.states, link.time)
        try:
            return problem.validate()
        except InputError as error:
            raise InputError(self.where(error.where), error.problem, error.fix) from None

    def expr(
        self,
        problem: Problem,
        text: str,
        field: str,
        endpoint_states=None,
        phase: Phase | None = None,
    ):
        names = (
            problem.phase_names(phase)
            if phase is not None
            else set(problem.constants) | set(problem.parameters) | {"pi"}
        )
        return parse_expression(
            text, where=self.where(field), names=names, endpoint_states=endpoint_states
        )

    def constraint(self, expr, item: ConstraintSpec, field: str):
        lower = self.number(item.lower, f"{field}.lower", bound=True)
        upper = self.number(item.upper, f"{field}.upper", bound=True)
        if lower is None and upper is None:
            lower = upper = 0.0
        bound = Bound(-math.inf if lower is None else lower, math.inf if upper is None else upper)
        bound.check(self.where(field))
        return Constraint(expr, bound, item.name or field)

    def interval(self, value, field: str) -> Bound | None:
        if value is None:
            return None
        if isinstance(value, IntervalSpec):
            return Bound(
                self.number(value.lower, f"{field}.lower", bound=True),
                self.number(value.upper, f"{field}.upper", bound=True),
            )
        fixed = self.number(value, field)
        return Bound(fixed, fixed)

    def variable(self, name: str, spec: StateSpec | ControlSpec, field: str) -> Variable:
        guess = spec.guess
        if isinstance(guess, tuple):
            guess = (
                self.number(guess[0], f"{field}.guess"),
                self.number(guess[1], f"{field}.guess"),
            )
        else:
            guess = self.number(guess, f"{field}.guess")
        variable = Variable(
            name,
            Bound(
                self.number(spec.lower, f"{field}.lower", bound=True),
                self.number(spec.upper, f"{field}.upper", bound=True),
            ),
            guess=guess,
            scale=self.number(spec.scale, f"{field}.scale"),
        )
        if isinstance(spec, StateSpec):
            variable.initial = self.interval(spec.initial, f"{field}.initial")
            variable.final = self.interval(spec.final, f"{field}.final")
        variable.check(self.where(field))
        return variable

    def time(self, value: Number | TimeSpec, field: str) -> PhaseTime:
        if isinstance(value, TimeSpec):
            return PhaseTime(
                self.number(value.lower, f"{field}.lower"),
                self.number(value.upper, f"{field}.upper"),
                self.number(value.guess, f"{field}.guess"),
            )
        fixed = self.number(value, field)
        return PhaseTime(fixed, fixed, fixed)

    def phase(self, problem: Problem, spec: PhaseSpec, field: str) -> Phase:
        field = f"phase {spec.name}"
        phase = Phase(
            spec.name,
            self.time(spec.initial_time, f"{field}.initial_time"),
            self.time(spec.final_time, f"{field}.final_time"),
            Mesh.uniform(spec.segments, spec.nodes),
        )
        phase.guess_kind = spec.guess
        for name, state in spec.states.items():
            phase.states[name] = self.variable(name, state, f"{field}.states.{name}")
        for name, control in spec.controls.items():
            phase.controls[name] = self.variable(name, control, f"{field}.controls.{name}")
        missing = [s for s in phase.states if s not in spec.dynamics]
        if missing:
            raise InputError(
                self.where(f"{field}.dynamics"),
                f"state '{missing[0]}' has no dynamics",
                f'add {missing[0]} = "..."',
            )
        phase.dynamics = {}
        for name, text in spec.dynamics.items():
            if name not in phase.states:
                raise InputError(
                    self.where(f"{field}.dynamics.{name}"),
                    "is not a declared state",
                    "declare it under [phase.states]",
                )
            phase.dynamics[name] = self.expr(problem, text, f"{field}.dynamics.{name}", phase=phase)
        if spec.lagrange is not None:
            phase.lagrange = self.expr(problem, spec.lagrange, f"{field}.lagrange", phase=phase)
        for index, item in enumerate(spec.path):
            where = f"{field}.path[{index}]"
            phase.path.append(
                self.constraint(
                    self.expr(problem, item.expr, f"{where}.expr", phase=phase), item, where
                )
            )
        return phase


def constraint_from_spec(
    expr, item: ConstraintSpec, field: str, constants: dict[str, float]
) -> Constraint:
    """The constraint ``lower <= expr <= upper`` of a case-file entry whose bounds are numbers or
    expressions of ``constants`` (no bound given: ``expr = 0``), for case kinds that build their
    problem in code and take constraints from the file (the spin-web OCPs); errors name
    ``field``."""
    builder = _Builder(None, "")
    builder.constants = dict(constants)
    return builder.constraint(expr, item, field)


@dataclass
class OCPCase:
    """A loaded optimal-control case: its problem, solved directly with hp refinement.

    The case kinds derive from it; a kind with more to do (continuation, diagnosis, figures of
    its own) overrides :meth:`solve` or :meth:`summary`.
    """

    problem: Problem

    kind: ClassVar[str]
    #: SI units of the states and controls, for axis titles (None: the case carries none).
    units: ClassVar[dict[str, str] | None] = None

    @property
    def name(self) -> str:
        return self.problem.name

    def solve(
        self,
        options: SolveOptions,
        progress: Callable[[MeshIteration], None] | None = None,
        previous: Solution | None = None,
    ) -> Solution:
        """A direct solve with hp refinement (:func:`workbench.ps.solve.solve`)."""
        return solve(self.problem, options, previous=previous, progress=progress)

    def summary(self, solution: Solution) -> dict[str, Any]:
        """No figures beyond the generic solution summary."""
        return {}


@dataclass
class BenchmarkCase(OCPCase):
    """A loaded generic OCP case file (``[case] kind = "ocp"``): the problem and its spec."""

    spec: CaseSpec

    kind: ClassVar[str] = "ocp"

    @property
    def solver(self) -> SolverSpec:
        return self.spec.solver


def benchmark_case(data: dict[str, Any], source: str = "case") -> BenchmarkCase:
    """Validate parsed TOML data and build the problem (``source`` names it in messages)."""
    for (table, old), new in RENAMED_KEYS.items():
        if old in data.get(table, {}):
            raise InputError(f"{source}: {table}.{old}", f"this key is now {new}", "rename it")
    try:
        spec = CaseSpec.model_validate(data)
    except ValidationError as error:
        raise input_error_from(error, source, separator=": ") from None
    problem = _Builder(spec, source).build()
    try:
        check_nlp_size(problem)  # a mesh too large to build is bad input, found before solving
    except InputError as error:
        raise InputError(f"{source}: phase", error.problem, error.fix) from None
    return BenchmarkCase(problem, spec)
