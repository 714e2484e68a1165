"""Numeric functions of a phase (dynamics, Lagrange integrand) compiled once with CasADi."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from workbench.mathns import casadi_namespace
from workbench.ocp.model import Phase, Problem


@dataclass
class PhaseFunctions:
    """``f(x, u, p, t)`` and ``L(x, u, p, t)`` of one phase as CasADi functions."""

    problem: Problem
    phase: Phase

    @cached_property
    def _symbols(self):
        nx, nu, npar = (
            len(self.phase.states),
            len(self.phase.controls),
            len(self.problem.parameters),
        )
        x, u, p, t = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("p", npar), ca.SX.sym("t")
        env = {**self.problem.constants, "pi": math.pi, "t": t}
        env.update({n: x[i] for i, n in enumerate(self.phase.states)})
        env.update({n: u[i] for i, n in enumerate(self.phase.controls)})
        env.update({n: p[i] for i, n in enumerate(self.problem.parameters)})
        return x, u, p, t, env

    @cached_property
    def dynamics(self) -> ca.Function:
        x, u, p, t, env = self._symbols
        rhs = self.phase.rhs(env, casadi_namespace())
        f = ca.vertcat(
            *(
                ca.SX(rhs[name]) if not isinstance(rhs[name], ca.SX) else rhs[name]
                for name in self.phase.states
            )
        )
        return ca.Function("f", [x, u, p, t], [f])

    @cached_property
    def lagrange(self) -> ca.Function:
        x, u, p, t, env = self._symbols
        value = (
            0.0
            if self.phase.lagrange is None
            else self.phase.lagrange.evaluate(env, casadi_namespace())
        )
        return ca.Function(
            "L", [x, u, p, t], [ca.SX(value) if not isinstance(value, ca.SX) else value]
        )

    @cached_property
    def path(self) -> ca.Function:
        """The phase's path-constraint expressions g(x, u, p, t), one row per constraint."""
        x, u, p, t, env = self._symbols
        rows = [constraint.expr.evaluate(env, casadi_namespace()) for constraint in self.phase.path]
        rows = [row if isinstance(row, ca.SX) else ca.SX(row) for row in rows]
        return ca.Function("g", [x, u, p, t], [ca.vertcat(*rows) if rows else ca.SX(0, 1)])

    @cached_property
    def control_gradient(self) -> ca.Function:
        """∂H/∂u = L_u + λᵀ f_u, the switching function of each control (Pontryagin)."""
        x, u, p, t, _ = self._symbols
        lam = ca.SX.sym("lam", x.shape[0])
        hamiltonian = self.lagrange(x, u, p, t) + ca.dot(lam, self.dynamics(x, u, p, t))
        return ca.Function("H_u", [x, u, p, t, lam], [ca.gradient(hamiltonian, u)])

    def rhs(self, t: float, x: np.ndarray, u: np.ndarray, p: np.ndarray) -> np.ndarray:
        return np.asarray(self.dynamics(x, u, p, t)).ravel()

    def along(
        self,
        function: ca.Function,
        x: np.ndarray,
        u: np.ndarray,
        p: np.ndarray,
        t: np.ndarray,
        *columns: np.ndarray,
    ) -> np.ndarray:
        """Evaluate ``function`` at many points at once (columns of x, u and any extras)."""
        mapped = function.map(len(t))
        return np.asarray(mapped(x, u, np.repeat(p[:, None], len(t), axis=1), t[None, :], *columns))
