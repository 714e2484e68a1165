"""A small expression tree: the one language of problem definitions.

Python users build trees with ordinary operators on :class:`Symbol` objects and the functions of
this module (``sin(theta)``, ``final(x)``); case files build the same trees from strings through
:mod:`workbench.ocp.parse`.  A tree evaluates against an environment of names and a
:class:`~workbench.mathns.MathNamespace`, so one tree yields CasADi expressions for the NLP and
numbers for simulation.  Nothing is ever ``eval``-ed.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from workbench.mathns import MathNamespace

#: Functions callable in expressions, mapped to their namespace field and arity.
FUNCTIONS: dict[str, tuple[str, int]] = {
    "sin": ("sin", 1),
    "cos": ("cos", 1),
    "tan": ("tan", 1),
    "asin": ("asin", 1),
    "acos": ("acos", 1),
    "atan": ("atan", 1),
    "atan2": ("atan2", 2),
    "sinh": ("sinh", 1),
    "cosh": ("cosh", 1),
    "tanh": ("tanh", 1),
    "exp": ("exp", 1),
    "log": ("log", 1),
    "sqrt": ("sqrt", 1),
    "abs": ("abs", 1),
    "sign": ("sign", 1),
    "max": ("fmax", 2),
    "min": ("fmin", 2),
}

BINARY_OPERATORS: dict[str, Callable[[Any, Any], Any]] = {
    "+": operator.add,
    "-": operator.sub,
    "*": operator.mul,
    "/": operator.truediv,
    "**": operator.pow,
}


def endpoint_key(which: str, phase: str, name: str) -> str:
    """Environment key of a state's initial/final value, or a phase time (name ``"t"``)."""
    return f"{which}:{phase}:{name}"


def _operator(op: str, reverse: bool = False) -> Callable[[Expr, Any], Expr]:
    """The method behind the Python operator of ``op`` (``reverse``: the reflected one)."""

    def method(self: Expr, other: Any) -> Expr:
        return self._binary(op, other, reverse)

    return method


class Expr:
    """Base class of expression nodes; supports + − * / ** and unary minus."""

    def evaluate(self, env: Mapping[str, Any], m: MathNamespace) -> Any:
        raise NotImplementedError

    def symbols(self) -> set[str]:
        """Names of all plain symbols used (not endpoint references)."""
        return set()

    def endpoints(self) -> set[EndpointRef]:
        """All endpoint references used."""
        return set()

    def map_endpoints(self, fn: Callable[[EndpointRef], Expr]) -> Expr:
        """A copy with every endpoint reference replaced by ``fn(ref)``."""
        return self

    def map_symbols(self, fn: Callable[[Symbol], Expr]) -> Expr:
        """A copy with every plain symbol replaced by ``fn(symbol)``."""
        return self

    def _binary(self, op: str, other: Any, reverse: bool = False) -> Expr:
        other = as_expr(other)
        return Binary(op, other, self) if reverse else Binary(op, self, other)

    __add__ = _operator("+")
    __radd__ = _operator("+", reverse=True)
    __sub__ = _operator("-")
    __rsub__ = _operator("-", reverse=True)
    __mul__ = _operator("*")
    __rmul__ = _operator("*", reverse=True)
    __truediv__ = _operator("/")
    __rtruediv__ = _operator("/", reverse=True)
    __pow__ = _operator("**")
    __rpow__ = _operator("**", reverse=True)

    def __neg__(self):
        return Negate(self)

    def __pos__(self):
        return self


def as_expr(value: Any) -> Expr:
    """Wrap a number as :class:`Number`; pass expressions through."""
    if isinstance(value, Expr):
        return value
    if isinstance(value, int | float) and not isinstance(value, bool):
        return Number(float(value))
    raise TypeError(f"cannot use {value!r} in an expression")


@dataclass(frozen=True, eq=False)
class Number(Expr):
    value: float

    def evaluate(self, env, m):
        return self.value


@dataclass(frozen=True, eq=False)
class Symbol(Expr):
    name: str

    def evaluate(self, env, m):
        return env[self.name]

    def symbols(self):
        return {self.name}

    def map_symbols(self, fn):
        return fn(self)


@dataclass(frozen=True, eq=False)
class Negate(Expr):
    operand: Expr

    def evaluate(self, env, m):
        return -self.operand.evaluate(env, m)

    def symbols(self):
        return self.operand.symbols()

    def endpoints(self):
        return self.operand.endpoints()

    def map_endpoints(self, fn):
        return Negate(self.operand.map_endpoints(fn))

    def map_symbols(self, fn):
        return Negate(self.operand.map_symbols(fn))


@dataclass(frozen=True, eq=False)
class Binary(Expr):
    op: str
    left: Expr
    right: Expr

    def evaluate(self, env, m):
        return BINARY_OPERATORS[self.op](self.left.evaluate(env, m), self.right.evaluate(env, m))

    def symbols(self):
        return self.left.symbols() | self.right.symbols()

    def endpoints(self):
        return self.left.endpoints() | self.right.endpoints()

    def map_endpoints(self, fn):
        return Binary(self.op, self.left.map_endpoints(fn), self.right.map_endpoints(fn))

    def map_symbols(self, fn):
        return Binary(self.op, self.left.map_symbols(fn), self.right.map_symbols(fn))


@dataclass(frozen=True, eq=False)
class Call(Expr):
    function: str
    args: tuple[Expr, ...]

    def evaluate(self, env, m):
        field, _ = FUNCTIONS[self.function]
        return m.function(field)(*(a.evaluate(env, m) for a in self.args))

    def symbols(self):
        return set().union(*(a.symbols() for a in self.args))

    def endpoints(self):
        return set().union(*(a.endpoints() for a in self.args))

    def map_endpoints(self, fn):
        return Call(self.function, tuple(a.map_endpoints(fn) for a in self.args))

    def map_symbols(self, fn):
        return Call(self.function, tuple(a.map_symbols(fn) for a in self.args))


@dataclass(frozen=True, eq=False)
class Formula(Expr):
    """A named model quantity computed by model code, ``function(env, m)``, from the symbols
    ``uses`` (e.g. the arm tension nN of a spin-web regime, Eq. 3.19): it lets an expression
    written over a model's derived quantities evaluate like any other tree."""

    name: str
    function: Callable[[Mapping[str, Any], MathNamespace], Any]
    uses: frozenset[str]

    def evaluate(self, env, m):
        return self.function(env, m)

    def symbols(self):
        return set(self.uses)


@dataclass(frozen=True)
class EndpointRef(Expr):
    """``initial(x, phase)``, ``final(x, phase)``, or a phase time (``name == "t"``).

    ``phase`` may be ``None`` until the problem resolves it (see
    :meth:`workbench.ocp.model.Problem.resolve_endpoint`).
    """

    which: str
    name: str
    phase: str | None = None

    def evaluate(self, env, m):
        return env[endpoint_key(self.which, self.phase or "", self.name)]

    def endpoints(self):
        return {self}

    def map_endpoints(self, fn):
        return fn(self)


def _call(name: str) -> Callable[..., Expr]:
    def build(*args: Any) -> Expr:
        return Call(name, tuple(as_expr(a) for a in args))

    build.__name__ = name
    build.__doc__ = f"Expression node calling ``{name}``."
    return build


sin, cos, tan = _call("sin"), _call("cos"), _call("tan")
asin, acos, atan, atan2 = _call("asin"), _call("acos"), _call("atan"), _call("atan2")
sinh, cosh, tanh = _call("sinh"), _call("cosh"), _call("tanh")
exp, log, sqrt, sign = _call("exp"), _call("log"), _call("sqrt"), _call("sign")
fabs, fmax, fmin = _call("abs"), _call("max"), _call("min")


def _name_of(item: Symbol | str) -> str:
    return item.name if isinstance(item, Symbol) else item


def initial(state: Symbol | str, phase: str | None = None) -> EndpointRef:
    """The value of ``state`` at the start of ``phase`` (first phase holding it by default)."""
    return EndpointRef("initial", _name_of(state), phase)


def final(state: Symbol | str, phase: str | None = None) -> EndpointRef:
    """The value of ``state`` at the end of ``phase`` (last phase holding it by default)."""
    return EndpointRef("final", _name_of(state), phase)


def initial_time(phase: str | None = None) -> EndpointRef:
    """The start time of ``phase``."""
    return EndpointRef("initial", "t", phase)


def final_time(phase: str | None = None) -> EndpointRef:
    """The end time of ``phase``."""
    return EndpointRef("final", "t", phase)
