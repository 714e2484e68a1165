"""The spool law designed to the requirements: constrained optimisation of its simulation.

The Hedgepeth/LOFT spool law (thesis §2.2.2) is time-scheduled, M(t) and the pay-out schedule do
not feed back ω, and its spool tension is clipped at nN ≥ 0; its closed loop is not the smooth
law-substituted OCP of :mod:`.law_ocp`.  Its free parameters θ = (M̂, t_r, t_ramp) are chosen by
SLSQP on the event simulation (run on past full deployment with the spools locked,
:mod:`workbench.spinweb.spool_locked`): minimise ∫M² dt / J* (or ∫(M − M*)² dt / J*) subject to
every requirement's margin ≥ 0 on the limits tightened by the back-off, each margin divided by
its scale: constraints, not penalties, with finite-difference gradients.  The design is then
confirmed and judged like every design (:meth:`Designer.judged`: rtol 1e-10); a small miss
moves the aimed limits past it, up to ``rounds`` designs.

The design starts from a point inside the limits: the elastic problem min Σ s_r subject to
margin_r(θ) + s_r ≥ 0, s ≥ 0, solved from the reference's schedule.  Where its least violation
is not zero, no parameters meet the requirements, and it says which bind (together), as for the
MK-type laws; each binding requirement's s_r is then minimised with the others free (alone).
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
#: inside run at SIMULATION_RTOL (DIAGNOSIS_RTOL in the elastic problems, whose slacks are
#: reported to 3 digits), so their noise stays far below the step.
FD_STEP = 1e-4
SIMULATION_RTOL = 1e-9
DIAGNOSIS_RTOL = 1e-7
#: Margin given to SLSQP for a requirement whose value is not finite (the run fell short).
UNREACHED = -1e3
MAX_ITERATIONS = 60
DIAGNOSIS_ITERATIONS = 20
#: A scaled violation above this at SLSQP's end: no parameters reach the limits (a design that
#: misses only in its confirmation is aimed past the miss instead).
OUTSIDE = 1e-4
#: Weight of the other slacks when one requirement's violation is minimised alone.
OTHERS_FREE = 1e-6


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

    def evaluator(self, req: Requirements, rtol: float = SIMULATION_RTOL):
        """x (scaled θ) -> (objective, margins by requirement divided by their scales, those
        scales), simulated at ``rtol`` and cached by x."""
        cache: dict[bytes, tuple[float, dict[str, float], dict[str, float]]] = {}
        scales, objective = self.scales(), self.options.objective

        def at(x: np.ndarray) -> tuple[float, dict[str, float], dict[str, float]]:
            key = np.asarray(x, float).tobytes()
            if key not in cache:
                run = self.simulate(np.asarray(x) * scales, rtol=rtol)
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

    def optimise(
        self,
        x0: np.ndarray,
        req: Requirements,
        slack_weights: dict[str, float] | None = None,
        progress: Progress = None,
    ) -> tuple[np.ndarray, dict[str, float], str]:
        """SLSQP from ``x0``: the least objective with every scaled margin ≥ 0; or, with
        ``slack_weights``, the elastic problem min Σ w_r s_r, margin_r + s_r ≥ 0 over those
        requirements.  Returns (x, scaled slacks, SLSQP's message)."""
        elastic = slack_weights is not None
        at = self.evaluator(req, DIAGNOSIS_RTOL if elastic else SIMULATION_RTOL)
        n, iterations = len(x0), DIAGNOSIS_ITERATIONS if elastic else MAX_ITERATIONS
        names = list(slack_weights or at(x0)[1])
        weights = np.array([(slack_weights or {}).get(name, 0.0) for name in names])

        def margins(z):
            return np.array([at(z[:n])[1][name] for name in names])

        if not elastic:
            start, bounds = np.asarray(x0, float), self.bounds()

            def objective(z):
                return at(z)[0]

            def constraint(z):
                return margins(z)
        else:
            slack0 = np.maximum(0.0, -margins(np.asarray(x0, float)))
            start = np.concatenate([x0, slack0])
            bounds = self.bounds() + [(0.0, None)] * len(names)

            def objective(z):
                return float(weights @ z[n:])

            def constraint(z):
                return margins(z) + z[n:]

        count = iter(range(1, iterations + 1))

        def report(z):
            tell(progress, 0.5, f"SLSQP iteration {next(count)}: objective {objective(z):.6g}")

        found = minimize(
            objective,
            start,
            method="SLSQP",
            bounds=bounds,
            constraints=[{"type": "ineq", "fun": constraint}],
            options={"maxiter": iterations, "eps": FD_STEP, "ftol": 1e-8 if elastic else 1e-10},
            callback=report,
        )
        x = np.asarray(found.x[:n], float)
        slacks = {name: max(0.0, -at(x)[1][name]) for name in names}
        return x, slacks, str(found.message)

    def theta_of(self, x: np.ndarray) -> dict[str, float]:
        values = np.asarray(x) * self.scales()
        return dict(zip(self.family.names, map(float, values), strict=True))

    def start_point(self) -> np.ndarray:
        """The reference's release and ramp times, with M̂ from the angular-momentum balance
        H(t_f) = J_end ω_f (J_end = H/ω at the end of the reference schedule's run, the torque
        impulse M̂ (t_r + t_ramp/2)), at most half M_max; scaled."""
        x = np.ones(len(self.family.names))
        scales = self.scales()
        run = self.simulate(scales, rtol=DIAGNOSIS_RTOL)
        inertia = run.angular_momentum[-1] / run.omega[-1]
        impulse = inertia * self.req.omega_f - run.angular_momentum[0]
        _, release, ramp = scales
        torque = max(impulse / (release + 0.5 * ramp), 0.0)
        x[0] = min(torque, 0.5 * self.req.torque_max) / scales[0]
        return x

    def design(self, progress: Progress = None, previous: Solution | None = None) -> DesignResult:
        """A point inside the limits first, then the design from it (module doc)."""
        started = time.perf_counter()
        x = self.start_point()
        if not self.options.enforce_requirements:
            at = self.evaluator(self.req)
            found = minimize(lambda x: at(x)[0], x, method="L-BFGS-B", bounds=self.bounds())
            result = self.judged(self.theta_of(found.x), "requirements not imposed", 0.0)
            result.timings = {"design": time.perf_counter() - started}
            return result
        tell(progress, 0.05, "SLSQP: least violation of the requirements (elastic)")
        names = self.evaluator(self.req)(x)[1]
        x, together, _ = self.optimise(x, self.req, dict.fromkeys(names, 1.0), progress)
        if max(together.values(), default=0.0) > OUTSIDE:
            result = self.diagnosed(x, together, progress)
            result.timings = {"diagnosis": time.perf_counter() - started}
            return result
        aimed = self.req.tightened(self.options.backoff)
        for round_ in range(self.options.rounds):
            tell(progress, 0.3 + 0.6 * round_ / self.options.rounds, f"SLSQP, round {round_ + 1}")
            x, misses, message = self.optimise(x, aimed, progress=progress)
            result = self.judged(self.theta_of(x), f"SLSQP: {message}", self.options.backoff)
            if result.success or max(misses.values(), default=0.0) > OUTSIDE:
                break
            aimed = aimed.moved_past(result.verdicts)
        result.timings = {"design": time.perf_counter() - started}
        tell(progress, 1.0, result.status)
        return result

    def diagnosed(
        self, x: np.ndarray, together: dict[str, float], progress: Progress = None
    ) -> DesignResult:
        """The closest law ``x`` of the elastic problem, judged, with each binding requirement's
        violation together (``together``: scaled slacks) and alone, in its own units."""
        units = self.evaluator(self.req)(x)[2]
        bindings = []
        for name in [n for n, s in together.items() if s > OUTSIDE]:
            tell(progress, 0.9, f"least violation of {name} alone")
            weights = dict.fromkeys(together, OTHERS_FREE) | {name: 1.0}
            _, alone, _ = self.optimise(x, self.req, weights, progress)
            bindings.append(Binding(name, together[name] * units[name], alone[name] * units[name]))
        result = self.judged(self.theta_of(x), "infeasible", 0.0)
        result.bindings = bindings
        tell(progress, 1.0, result.status)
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
