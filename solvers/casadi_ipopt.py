"""Default backend: IPOPT (with MUMPS) bundled in the CasADi wheel, exact sparse derivatives."""

from __future__ import annotations

import time

import numpy as np

from solvers.base import NLP, Backend, NLPOptions, NLPResult
from solvers.failure import option_error

#: IPOPT return statuses mapped to the common statuses.
IPOPT_STATUS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "optimal",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "not_converged",
    "Maximum_CpuTime_Exceeded": "not_converged",
    "Maximum_WallTime_Exceeded": "not_converged",
    "Search_Direction_Becomes_Too_Small": "not_converged",
    "Restoration_Failed": "not_converged",
    "Error_In_Step_Computation": "not_converged",
    "Diverging_Iterates": "not_converged",
    "User_Requested_Stop": "not_converged",
    "Feasible_Point_Found": "not_converged",
}


class CasadiIpopt(Backend):
    name = "ipopt"

    def unavailable_reason(self) -> str | None:
        return None

    def ipopt_options(self, options: NLPOptions, budget: str = "max_wall_time") -> dict:
        """IPOPT's options for ``options``; the time budget goes into ``budget`` (the system
        IPOPT of cyipopt and pyomo predates ``max_wall_time`` and takes ``max_cpu_time``)."""
        ipopt = {
            "tol": options.nlp_tol,
            "max_iter": options.max_iterations,
            "print_level": 5 if options.verbose else 0,
            "sb": "yes",
            "linear_solver": "mumps",
            # Bounds hold exactly: IPOPT's default relaxation (1e-8) let omega sit 1e-7 below
            # omega_min on web case 1's boundary arc and lowered J by 9e-7 relative (issue 20).
            "bound_relax_factor": 0.0,
        }
        if options.max_seconds is not None:
            ipopt[budget] = max(float(options.max_seconds), 1e-3)
        if options.near_optimal_start:
            # Measured on web case 1: IPOPT iterations per refinement pass 26-35 -> 13-21.
            ipopt.update(mu_init=1e-5, bound_push=1e-6, bound_frac=1e-6)
        if options.warm_start:
            ipopt.update(
                warm_start_init_point="yes",
                warm_start_bound_push=1e-9,
                warm_start_mult_bound_push=1e-9,
                mu_init=1e-6,
            )
        ipopt.update(options.backend_options)
        return ipopt

    def solve(self, nlp: NLP, options: NLPOptions) -> NLPResult:
        import casadi as ca

        start = time.perf_counter()
        try:
            solver = ca.nlpsol(
                "ocp",
                "ipopt",
                {"x": nlp.z, "f": nlp.f, "g": nlp.g},
                {"ipopt": self.ipopt_options(options), "print_time": False, "error_on_fail": False},
            )
        except RuntimeError as error:  # an option IPOPT does not know or a bad value
            return self.failure_result(nlp, option_error(error))
        setup = time.perf_counter() - start
        args = {"x0": nlp.z0, "lbx": nlp.lbz, "ubx": nlp.ubz, "lbg": nlp.lbg, "ubg": nlp.ubg}
        if options.warm_start and nlp.lam_g0 is not None:
            args["lam_g0"] = nlp.lam_g0
            args["lam_x0"] = nlp.lam_z0 if nlp.lam_z0 is not None else np.zeros(len(nlp.z0))
        start = time.perf_counter()
        try:
            out = solver(**args)
        except RuntimeError as error:  # evaluation errors inside IPOPT
            elapsed = time.perf_counter() - start
            return self.failure_result(nlp, f"IPOPT failed: {error}", setup, elapsed)
        elapsed = time.perf_counter() - start
        stats = solver.stats()
        raw = stats.get("return_status", "unknown")
        return NLPResult(
            backend=self.name,
            status=IPOPT_STATUS.get(raw, "error"),
            message=f"IPOPT: {raw}",
            objective=float(out["f"]),
            iterations=int(stats.get("iter_count", 0)),
            setup_seconds=setup,
            solve_seconds=elapsed,
            z=np.asarray(out["x"]).ravel(),
            lam_g=np.asarray(out["lam_g"]).ravel(),
            lam_z=np.asarray(out["lam_x"]).ravel(),
        )
