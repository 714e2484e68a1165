"""IPOPT through its C API (the ``cyipopt`` package), derivatives from CasADi Functions.

The same NLP as the default backend, but IPOPT is the system library cyipopt was built against
(Debian's ``coinor-libipopt-dev``) and every callback (objective, gradient, constraints, sparse
Jacobian, sparse lower-triangular Hessian of the Lagrangian) is a CasADi Function evaluated from
Python (:class:`~solvers.nlp_derivatives.NLPDerivatives`).  IPOPT options are those of the
default backend.
"""

from __future__ import annotations

import time

import numpy as np

from solvers.base import NLP, Backend, NLPOptions, NLPResult
from solvers.casadi_ipopt import CasadiIpopt
from solvers.ipopt_status import status_of_code
from solvers.nlp_derivatives import NLPDerivatives, fixed_variable_multipliers


class _Callbacks:
    """The problem object cyipopt calls back into; counts IPOPT's iterations."""

    def __init__(self, derivatives: NLPDerivatives):
        self.d = derivatives
        self.iterations = 0

    def objective(self, z):
        return self.d.objective(z)

    def gradient(self, z):
        return self.d.gradient(z)

    def constraints(self, z):
        return self.d.constraints(z)

    def jacobian(self, z):
        return self.d.jacobian_values(z)

    def jacobianstructure(self):
        return self.d.jacobian_rows, self.d.jacobian_cols

    def hessian(self, z, lagrange, obj_factor):
        return self.d.hessian_values(z, obj_factor, lagrange)

    def hessianstructure(self):
        return self.d.hessian_rows, self.d.hessian_cols

    def intermediate(self, alg_mod, iter_count, *_):
        self.iterations = int(iter_count)
        return True


class CyIpopt(Backend):
    name = "cyipopt"

    def unavailable_reason(self) -> str | None:
        try:
            import cyipopt  # noqa: F401
        except ImportError as error:  # also a library that fails to load
            return f"cannot import cyipopt ({error}); install it with 'make setup'"
        return None

    def solve(self, nlp: NLP, options: NLPOptions) -> NLPResult:
        reason = self.unavailable_reason()
        if reason:
            return self.unavailable_result(nlp, reason)
        import cyipopt

        start = time.perf_counter()
        callbacks = _Callbacks(NLPDerivatives.of(nlp))
        problem = cyipopt.Problem(
            n=len(nlp.z0),
            m=len(nlp.lbg),
            problem_obj=callbacks,
            lb=nlp.lbz,
            ub=nlp.ubz,
            cl=nlp.lbg,
            cu=nlp.ubg,
        )
        for key, value in CasadiIpopt().ipopt_options(options, "max_cpu_time").items():
            problem.add_option(key, value)
        warm = {}
        if options.warm_start and nlp.lam_g0 is not None:
            lam_z = nlp.lam_z0 if nlp.lam_z0 is not None else np.zeros(len(nlp.z0))
            warm = {"lagrange": nlp.lam_g0, "zl": np.maximum(-lam_z, 0), "zu": np.maximum(lam_z, 0)}
        setup = time.perf_counter() - start
        start = time.perf_counter()
        try:
            z, info = problem.solve(nlp.z0, **warm)
        except Exception as error:  # an exception raised inside a callback
            elapsed = time.perf_counter() - start
            return self.failure_result(nlp, f"cyipopt failed: {error}", setup, elapsed)
        finally:
            problem.close()
        elapsed = time.perf_counter() - start
        status, raw = status_of_code(info["status"])
        z = np.asarray(z, dtype=float)
        lam_g = np.asarray(info["mult_g"], dtype=float)
        lam_z = np.asarray(info["mult_x_U"], dtype=float) - np.asarray(info["mult_x_L"])
        lam_z = fixed_variable_multipliers(nlp, z, lam_g, lam_z)
        return NLPResult(
            backend=self.name,
            status=status,
            message=f"IPOPT (cyipopt): {raw}",
            objective=float(info["obj_val"]),
            iterations=callbacks.iterations,
            setup_seconds=setup,
            solve_seconds=elapsed,
            z=z,
            lam_g=lam_g,
            lam_z=lam_z,
        )
