"""One walk over a transcribed problem that yields its NLP as labelled blocks (section 3.3.2).

For each phase: the integral-form defects (Eq. 3.58 integrated node by node with the LGL
integration matrix, rows divided by their state's scale), the path constraints at every node
(Eq. 3.60), the duration row when a phase time is free, and the Gauss–Lobatto Lagrange term
(Eq. 3.59); then the Mayer term and the boundary and linkage rows at the phase ends (Eq. 3.56).
Decision variables are scaled affinely, value = shift + scale · z.  The walk is written against
an :class:`~solvers.algebra.ExpressionAlgebra`, so the CasADi NLP of
:class:`~workbench.ps.transcription.Transcription` and the Pyomo model of
:mod:`solvers.pyomo_model` are the same blocks in the same order.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from solvers.algebra import Block, ExpressionAlgebra
from workbench.ocp.expr import endpoint_key
from workbench.ocp.model import Bound, PhaseTime, Problem

if TYPE_CHECKING:
    from workbench.ps.transcription import PhaseLayout


@dataclass(frozen=True)
class NLPWalk:
    """The blocks of a problem's NLP on the given layouts, in the order of g."""

    problem: Problem
    layouts: list[PhaseLayout]
    parameter_index: dict[str, int]
    shift: np.ndarray
    scale: np.ndarray

    def __call__(self, algebra: ExpressionAlgebra) -> Iterator[Block]:
        value = algebra.decision_values(self.shift, self.scale)
        params = {name: value[i] for name, i in self.parameter_index.items()}
        base_env: dict[str, Any] = {**self.problem.constants, **params, "pi": math.pi}
        endpoint_env: dict[str, Any] = dict(base_env)
        for layout in self.layouts:
            yield from self._phase(algebra, layout, value, base_env, endpoint_env)
        m = algebra.math
        if self.problem.mayer is not None:
            yield Block("cost", "Mayer term", self.problem.mayer.evaluate(endpoint_env, m))
        for constraint in self.problem.boundary:
            value_at_ends = constraint.expr.evaluate(endpoint_env, m)
            yield _rows(algebra, "boundary", constraint.label, value_at_ends, constraint.bound)

    def _phase(
        self, algebra: ExpressionAlgebra, layout: PhaseLayout, value: Any, base_env, endpoint_env
    ) -> Iterator[Block]:
        """A phase's defects, path rows, duration row and Lagrange term; sets its endpoints."""
        phase, geometry = layout.phase, layout.geometry
        n = layout.mesh.total_nodes
        t0 = _time(value, layout.t0_index, phase.initial_time)
        tf = _time(value, layout.tf_index, phase.final_time)
        duration = tf - t0
        x_nodes = algebra.take(value, layout.x_index)
        u_nodes = algebra.take(value, layout.u_index)
        rows = {"t": algebra.node_times(t0, duration, geometry.node_fraction)}
        rows.update({name: x_nodes[i, :] for i, name in enumerate(phase.states)})
        rows.update({name: u_nodes[i, :] for i, name in enumerate(phase.controls)})
        env = algebra.environment(base_env, rows, n)
        f_nodes = algebra.table_of(phase.rhs, phase.states, env, n)
        change = algebra.product(x_nodes, geometry.difference)
        integral = algebra.product(f_nodes, geometry.integral)
        x_scale = self.scale[layout.x_index[:, 0]]
        defect = algebra.divide_rows(change - duration * integral, x_scale)
        yield _rows(algebra, "defects", "defects", defect, Bound(0.0, 0.0), phase.name)
        for constraint in phase.path:
            path = algebra.rows_of(constraint.expr.evaluate, env, n)
            yield _rows(algebra, "path", constraint.label, path, constraint.bound, phase.name)
        if layout.t0_index is not None or layout.tf_index is not None:
            yield _rows(algebra, "duration", "duration", duration, Bound(0.0, math.inf), phase.name)
        endpoint_env[endpoint_key("initial", phase.name, "t")] = t0
        endpoint_env[endpoint_key("final", phase.name, "t")] = tf
        for i, name in enumerate(phase.states):
            endpoint_env[endpoint_key("initial", phase.name, name)] = x_nodes[i, 0]
            endpoint_env[endpoint_key("final", phase.name, name)] = x_nodes[i, -1]
        if phase.lagrange is not None:
            integrand = algebra.rows_of(phase.lagrange.evaluate, env, n)
            cost = duration * algebra.weighted_sum(integrand, geometry.node_weight)
            yield Block("cost", f"{phase.name}: Lagrange term", cost, phase=phase.name)


def _rows(
    algebra: ExpressionAlgebra,
    kind: str,
    label: str,
    value: Any,
    bound: Bound,
    phase: str | None = None,
) -> Block:
    full_label = label if phase is None else f"{phase}: {label}"
    return Block(kind, full_label, algebra.flatten(value), bound.lower, bound.upper, phase)


def _time(value: Any, index: int | None, spec: PhaseTime) -> Any:
    return spec.lower if index is None else value[index]
