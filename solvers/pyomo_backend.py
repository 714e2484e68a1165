"""Pyomo backend: the LGL transcription as a Pyomo model, solved by Pyomo's cyipopt interface.

The model is built by running the NLP's walk (``nlp.walk``) in Pyomo with
:mod:`solvers.pyomo_model`, so it is a second modelling stack for the same NLP from the same
model code.  PyNumero evaluates it through the AMPL Solver Library (its compiled
``pynumero_ASL`` library, built against Debian's ``libamplsolver-dev`` by ``make setup``) and
hands it to IPOPT through cyipopt.  The result is in the transcription's ordering: z scaled,
``lam_g`` in the row order of the CasADi g (IPOPT's sign), so costates decode as for the
default backend.
"""

from __future__ import annotations

import time

import numpy as np

from solvers.base import NLP, Backend, NLPOptions, NLPResult
from solvers.casadi_ipopt import CasadiIpopt
from solvers.ipopt_status import status_of_code
from solvers.nlp_derivatives import fixed_variable_multipliers


class PyomoCyIpopt(Backend):
    name = "pyomo"

    def unavailable_reason(self) -> str | None:
        try:
            import pyomo.environ as pyo
            from pyomo.contrib.pynumero.asl import AmplInterface
        except ImportError as error:
            return f"cannot import pyomo ({error}); install it with 'make setup'"
        if not AmplInterface.available():
            return (
                "PyNumero's compiled ASL library (pynumero_ASL) was not found; build it with "
                "'make setup' (needs Debian's libamplsolver-dev)"
            )
        if not pyo.SolverFactory("cyipopt").available(exception_flag=False):
            return "Pyomo's cyipopt interface cannot import cyipopt; install it with 'make setup'"
        return None

    def solve(self, nlp: NLP, options: NLPOptions) -> NLPResult:
        reason = self.unavailable_reason()
        if reason:
            return self.unavailable_result(nlp, reason)
        if nlp.walk is None:
            return self.unavailable_result(nlp, "the NLP carries no walk to build it in Pyomo")
        import pyomo.environ as pyo

        from solvers.pyomo_model import build_model

        start = time.perf_counter()
        built = build_model(nlp, nlp.z0)
        model = built.model
        model.dual = pyo.Suffix(direction=pyo.Suffix.IMPORT)
        model.ipopt_zL_out = pyo.Suffix(direction=pyo.Suffix.IMPORT)
        model.ipopt_zU_out = pyo.Suffix(direction=pyo.Suffix.IMPORT)
        iterations = [0]

        def count(_nlp, _alg_mod, iter_count, *_):
            iterations[0] = int(iter_count)
            return True

        solver = pyo.SolverFactory("cyipopt")
        setup = time.perf_counter() - start
        start = time.perf_counter()
        try:
            results = solver.solve(
                model,
                tee=options.verbose,
                options=CasadiIpopt().ipopt_options(options, "max_cpu_time"),
                intermediate_callback=count,
            )
        except Exception as error:  # NL writer or evaluation errors
            elapsed = time.perf_counter() - start
            return self.failure_result(nlp, f"Pyomo/cyipopt failed: {error}", setup, elapsed)
        elapsed = time.perf_counter() - start
        status, raw = status_of_code(results.solver.return_code)
        n = len(nlp.z0)
        z = np.array([pyo.value(model.z[i]) for i in range(n)], dtype=float)
        lam_g = np.zeros(len(nlp.lbg))
        for row in range(len(lam_g)):
            constraint = built.constraint(row)
            if constraint is not None:
                lam_g[row] = model.dual.get(constraint, 0.0)
        lower = np.array([model.ipopt_zL_out.get(model.z[i], 0.0) for i in range(n)])
        upper = np.array([model.ipopt_zU_out.get(model.z[i], 0.0) for i in range(n)])
        lam_z = fixed_variable_multipliers(nlp, z, lam_g, upper - lower)
        return NLPResult(
            backend=self.name,
            status=status,
            message=f"IPOPT (Pyomo cyipopt): {raw}",
            objective=float(pyo.value(model.objective)),
            iterations=iterations[0],
            setup_seconds=setup,
            solve_seconds=elapsed,
            z=z,
            lam_g=lam_g,
            lam_z=lam_z,
        )
