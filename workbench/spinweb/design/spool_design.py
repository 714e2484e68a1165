"""The spool law designed to the requirements: constrained optimisation of its simulation.

The Hedgepeth/LOFT spool law (thesis §2.2.2) is time-scheduled, M(t) and the pay-out schedule do
not feed back ω, and its spool tension is clipped at nN ≥ 0; its closed loop is not the smooth
law-substituted OCP of :mod:`.law_ocp`.  Its free parameters θ = (M̂, t_r, t_ramp) are chosen by
SLSQP on the event simulation (run on past full deployment with the spools locked,
:mod:`workbench.spinweb.spool_locked`): minimise ∫M² dt / J* (or ∫(M − M*)² dt / J*) subject to
every requirement's margin ≥ 0 on the limits tightened by the back-off, each margin divided by
its scale: constraints, not penalties, with finite-difference gradients.  The design is then
confirmed and judged like every design (:meth:`Designer.judged`: rtol 1e-10); a miss moves
the aimed limits past it, up to ``rounds`` designs.  Where SLSQP finds no feasible point, the
least total scaled violation, and each binding requirement's violation minimised alone, say
which requirements bind (:class:`~.designer.Binding`).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import minimize

from workbench.ps.solution import Solution
from workbench.spinweb.requirements import Requirements, evaluate, trajectory_of_simulation

from .designer import Binding, Designer, DesignResult, Progress, tell, torque_measures

#: Finite-difference step of SLSQP in the scaled parameters (θ / θ_start); the simulations
#: inside run at SIMULATION_RTOL, so their noise stays far below the step.
FD_STEP = 1e-5
SIMULATION_RTOL = 1e-10
#: Margin given to SLSQP for a requirement whose value is not finite (the run fell short).
UNREACHED = -1e3
MAX_ITERATIONS = 60
#: Simulations allowed to each least-violation search of the diagnosis.
DIAGNOSIS_EVALUATIONS = 120


class SpoolDesigner(Designer):
    """Designs the spool family (module doc); the confirmation is :class:`Designer`'s."""

    def scales(self) -> np.ndarray:
        return np.maximum(np.abs(np.asarray(self.family.start(self.reference), float)), 1e-3)

    def bounds(self) -> list[tuple[float, float]]:
        """M̂ within [0, M_max]; release and ramp times within (0, t_f]."""
        tf = self.req.final_time
        upper = (self.req.torque_max, tf, tf)
        return [
            (low / s, high / s)
            for low, high, s in zip(self.family.lower, upper, self.scales(), strict=True)
        ]

    def evaluator(self, req: Requirements):
        """x (scaled θ) -> (objective, margins by requirement divided by their scales, those
        scales), cached by x."""
        cache: dict[bytes, tuple[float, dict[str, float], dict[str, float]]] = {}
        scales, objective = self.scales(), self.options.objective

        def at(x: np.ndarray) -> tuple[float, dict[str, float], dict[str, float]]:
            key = np.asarray(x, float).tobytes()
            if key not in cache:
                run = self.simulate(np.asarray(x) * scales, rtol=SIMULATION_RTOL)
                items = [
                    i for i in evaluate(trajectory_of_simulation(run), req).items if i.measured
                ]
                units = {i.name: margin_scale(i.name, i.limit, req) for i in items}
                margins = {i.name: i.margin / units[i.name] for i in items}
                margins = {k: v if math.isfinite(v) else UNREACHED for k, v in margins.items()}
                effort, closeness = torque_measures(run, self.reference, req.final_time)
                cache[key] = (effort if objective == "effort" else closeness, margins, units)
            return cache[key]

        return at

    def optimise(self, x0: np.ndarray, req: Requirements) -> tuple[np.ndarray, str]:
        """SLSQP from ``x0``: the least objective with every scaled margin ≥ 0."""
        at = self.evaluator(req)
        names = list(at(x0)[1])
        found = minimize(
            lambda x: at(x)[0],
            x0,
            method="SLSQP",
            bounds=self.bounds(),
            constraints=[{"type": "ineq", "fun": lambda x: np.array([at(x)[1][n] for n in names])}],
            options={"maxiter": MAX_ITERATIONS, "eps": FD_STEP, "ftol": 1e-10},
        )
        return np.asarray(found.x, float), str(found.message)

    def theta_of(self, x: np.ndarray) -> dict[str, float]:
        values = np.asarray(x) * self.scales()
        return dict(zip(self.family.names, map(float, values), strict=True))

    def start_point(self) -> np.ndarray:
        """The reference's own schedule (M̂ at most half M_max), scaled: x = 1."""
        x = np.ones(len(self.family.names))
        x[0] = min(1.0, 0.5 * self.req.torque_max / self.scales()[0])
        return x

    def design(self, progress: Progress = None, previous: Solution | None = None) -> DesignResult:
        """Design, confirm, and tighten until the confirming run passes (module doc)."""
        started = time.perf_counter()
        x = self.start_point()
        if not self.options.enforce_requirements:
            at = self.evaluator(self.req)
            found = minimize(lambda x: at(x)[0], x, method="L-BFGS-B", bounds=self.bounds())
            result = self.judged(self.theta_of(found.x), "requirements not imposed", 0.0)
            result.timings = {"design": time.perf_counter() - started}
            return result
        aimed = self.req.tightened(self.options.backoff)
        result = None
        for round_ in range(self.options.rounds):
            tell(progress, 0.1 + 0.6 * round_ / self.options.rounds, f"SLSQP, round {round_ + 1}")
            x, message = self.optimise(x, aimed)
            result = self.judged(self.theta_of(x), f"SLSQP: {message}", self.options.backoff)
            if result.success:
                break
            aimed = aimed.moved_past(result.verdicts)
        timings = {"design": time.perf_counter() - started}
        if not result.success:
            tell(progress, 0.8, "no design meets the requirements: least violations")
            started = time.perf_counter()
            result = self.diagnose_violations(x)
            timings["diagnosis"] = time.perf_counter() - started
        result.timings = timings
        tell(progress, 1.0, result.status)
        return result

    def diagnose_violations(self, x: np.ndarray) -> DesignResult:
        """The least Σ scaled violation (together), then each violated requirement's own
        least violation with the others free (alone), in the requirement's unit."""
        at = self.evaluator(self.req)

        def violation(x, names=None) -> float:
            margins = at(x)[1]
            return sum(max(0.0, -m) for n, m in margins.items() if names is None or n in names)

        search = {"maxfev": DIAGNOSIS_EVALUATIONS, "xatol": 1e-4, "fatol": 1e-6}
        together = minimize(violation, x, method="Nelder-Mead", options=search)
        _, margins, units = at(together.x)
        bindings = []
        for name in [n for n, m in margins.items() if m < 0]:
            alone = minimize(
                lambda x, name=name: violation(x, {name}),
                together.x,
                method="Nelder-Mead",
                options=search,
            )
            least = -min(0.0, at(alone.x)[1][name])
            bindings.append(Binding(name, -margins[name] * units[name], least * units[name]))
        result = self.judged(self.theta_of(together.x), "infeasible", 0.0)
        result.bindings = bindings
        return result


def margin_scale(name: str, limit: float, req: Requirements) -> float:
    """The scale a margin is divided by: its limit, or the natural one where the limit is 0."""
    natural = {
        "hub_reversal": req.omega_f,
        "torque_min": req.torque_max,
        "reaches_final_time": req.final_time,
        "deployed": req.final_time,
    }
    return natural.get(name) or max(abs(limit), 1e-12)
