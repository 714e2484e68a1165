"""CasADi's SQP method (``sqpmethod``) with exact Hessian and the qpOASES QP solver.

An open SQP alternative to SNOPT: Newton–SQP on the same CasADi NLP as the default backend,
with an l1-merit Armijo line search; each QP is solved by qpOASES (active set, shipped in the
casadi wheel).  Why qpOASES (README, "Solver backends"): with the exact, generally indefinite
Hessian of the Lagrangian it solved every benchmark (brachistochrone, Hager, double integrator,
Bryson–Denham, both moon landers) from the linear first guess; ``qrqp`` and ``daqp`` fail on the
brachistochrone's first QP (zero Hessian, since the minimum-time objective is linear and the
multipliers start at zero) and OSQP converges too loosely for 1e-6 agreement.  No Hessian
convexification: the ``regularize`` strategy stalled (300 iterations without convergence) on
three of the benchmarks.
"""

from __future__ import annotations

import ctypes
import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext

import numpy as np

from solvers.base import NLP, Backend, NLPOptions, NLPResult
from solvers.failure import option_error

#: sqpmethod return statuses mapped to the common statuses.
SQP_STATUS = {
    "Solve_Succeeded": "optimal",
    "Maximum_Iterations_Exceeded": "not_converged",
    "Search_Direction_Becomes_Too_Small": "not_converged",
    "Infeasible_Problem_Detected": "infeasible",
}


#: Tightest KKT tolerance asked of the BFGS iteration, whose last digits stall (web case 1 and
#: the brachistochrone end with Search_Direction_Becomes_Too_Small at 1e-10).
BFGS_TOL = 1e-8

_C_STDIO = ctypes.CDLL(None)


@contextmanager
def _silenced_stdout() -> Iterator[None]:
    """File descriptor 1 to /dev/null: qpOASES prints its licence banner whatever printLevel."""
    sys.stdout.flush()
    saved, null = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        yield
    finally:
        _C_STDIO.fflush(None)  # what C printf still buffers goes to /dev/null too
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


class CasadiSQP(Backend):
    name = "sqp"

    def unavailable_reason(self) -> str | None:
        import casadi as ca

        if not ca.has_nlpsol("sqpmethod") or not ca.has_conic("qpoases"):
            return "this casadi build lacks the sqpmethod or qpoases plugin"
        return None

    def sqp_options(self, options: NLPOptions) -> dict:
        sqp = {
            "qpsol": "qpoases",
            "qpsol_options": {"printLevel": "none", "error_on_fail": False},
            "hessian_approximation": "exact",
            "max_iter": options.max_iterations,
            "tol_pr": options.nlp_tol,
            "tol_du": options.nlp_tol,
            "print_header": options.verbose,
            "print_iteration": options.verbose,
            "print_status": options.verbose,
            "print_time": False,
            "error_on_fail": False,
        }
        sqp.update(options.backend_options)
        if sqp["hessian_approximation"] == "limited-memory":
            sqp["tol_pr"] = max(sqp["tol_pr"], BFGS_TOL)
            sqp["tol_du"] = max(sqp["tol_du"], BFGS_TOL)
        return sqp

    def solve(self, nlp: NLP, options: NLPOptions) -> NLPResult:
        import casadi as ca

        quiet = nullcontext() if options.verbose else _silenced_stdout()
        args = {"x0": nlp.z0, "lbx": nlp.lbz, "ubx": nlp.ubz, "lbg": nlp.lbg, "ubg": nlp.ubg}
        if options.warm_start and nlp.lam_g0 is not None:
            args["lam_g0"] = nlp.lam_g0
            args["lam_x0"] = nlp.lam_z0 if nlp.lam_z0 is not None else np.zeros(len(nlp.z0))
        with quiet:
            start = time.perf_counter()
            scale = objective_scale(nlp)
            problem = {"x": nlp.z, "f": scale * nlp.f, "g": nlp.g}
            try:
                solver = ca.nlpsol("ocp_sqp", "sqpmethod", problem, self.sqp_options(options))
            except RuntimeError as error:  # an option sqpmethod does not know or a bad value
                return self.failure_result(nlp, option_error(error))
            setup = time.perf_counter() - start
            start = time.perf_counter()
            try:
                out = solver(**args)
            except RuntimeError as error:  # evaluation or QP errors raised by casadi
                elapsed = time.perf_counter() - start
                return self.failure_result(nlp, f"SQP failed: {error}", setup, elapsed)
            elapsed = time.perf_counter() - start
        stats = solver.stats()
        raw = stats.get("return_status", "unknown")
        status = SQP_STATUS.get(raw, "error")
        z = np.asarray(out["x"]).ravel()
        if status == "optimal" and not np.all(np.isfinite(z)):
            status = "error"
        return NLPResult(
            backend=self.name,
            status=status,
            message=f"sqpmethod/qpOASES: {raw}",
            objective=float(out["f"]) / scale,
            iterations=int(stats.get("iter_count", 0)),
            setup_seconds=setup,
            solve_seconds=elapsed,
            z=z,
            lam_g=np.asarray(out["lam_g"]).ravel() / scale,
            lam_z=np.asarray(out["lam_x"]).ravel() / scale,
        )


def objective_scale(nlp: NLP) -> float:
    """1 / max(1, |f(z0)|): the objective SQP minimises is of order one at the start.

    qpOASES on the BFGS QPs of web case 1 (f ≈ 7e8 at the simulated guess) converged to IPOPT's
    optimum only with the objective scaled by 1e-9 to 3e-9; unscaled, or by 1e-6, it diverged,
    and by 1e-7 it stopped at another point.  Multipliers scale with the objective and are
    returned unscaled.
    """
    import casadi as ca

    value = float(ca.Function("f0", [nlp.z], [nlp.f])(nlp.z0))
    return 1.0 / max(1.0, abs(value)) if np.isfinite(value) else 1.0
