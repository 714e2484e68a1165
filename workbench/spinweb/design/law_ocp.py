"""The closed loop as an optimal-control problem: law parameters subject to the requirements.

With the torque replaced by the law, M = law(ω; θ) (Eqs. 4.1–4.3), the hub-coiled deployment
(Eqs. 3.41–3.43) has no free control: its decisions are the law's static parameters θ and the
switch time.  Three phases: "coil-off" (until α = −π/2), "straight", and "tail", the last
``residual_window`` share of the run, on which the residual-oscillation bound acts.  Every
requirement of :mod:`workbench.spinweb.requirements` is a bound, a path or a boundary constraint
with its own static slack s_r ≥ 0: fixed at zero in a design (the requirements are hard
constraints, not penalties), free in the elastic problem that measures how far an infeasible
requirement set is from being met.  The problem goes to the LGL core, so IPOPT gets exact
derivatives.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from workbench.errors import InputError
from workbench.mathns import MathNamespace
from workbench.ocp.expr import Expr, Symbol, final, fmax, sqrt
from workbench.ocp.model import PhaseTime, Problem
from workbench.sim.result import SimulationResult
from workbench.spinweb import hub_coiled as hc
from workbench.spinweb.models import hub_coiled_initial_state
from workbench.spinweb.ocp import PhaseMesh
from workbench.spinweb.parameters import WebParameters
from workbench.spinweb.requirements import Requirements

from .families import LawFamily

STATES = ("omega", "alpha", "alpha_dot")
COIL_OFF, STRAIGHT, TAIL = "coil-off", "straight", "tail"
#: Smallest droop 1 − ω/ω₀ in the power law: d^γ stays differentiable in γ at d = 0.
DROOP_FLOOR = 1e-12
#: δ [N m] of the smooth max(0, u) ≈ (u + √(u² + δ²)) / 2 of the modified MK-law: IPOPT needs
#: a differentiable law where ω crosses ω_f; it moves M by at most δ/2 (the event simulation
#: that confirms a design uses the exact law).
KINK_SMOOTHING = 1.0
#: |α̇| bound that keeps the NLP bounded (as the web OCP's alpha_dot_bound).
ALPHA_DOT_BOUND = 10.0
OMEGA_UPPER = 10.0

MESHES = {
    COIL_OFF: PhaseMesh(segments=16, nodes=6, grading=1.25),
    STRAIGHT: PhaseMesh(segments=30, nodes=8),
    TAIL: PhaseMesh(segments=10, nodes=8),
}


@dataclass(frozen=True, eq=False)
class ModelQuantity(Expr):
    """An expression computed by model code ``fn(env, m)`` (derivatives, tabulated data)."""

    fn: Callable[[Mapping[str, Any], MathNamespace], Any]
    names: frozenset[str]

    def evaluate(self, env, m):
        return self.fn(env, m)

    def symbols(self):
        return set(self.names)


def law_torque(key: str, fixed: Mapping[str, float]) -> Expr:
    """M(ω; θ) of the family ``key`` as an expression over ω and the free parameters."""
    torque_max, omega = Symbol("torque_max"), Symbol("omega")
    if key == "mk":
        return torque_max * (1 - omega / fixed["omega_0"])
    if key == "mk-power":
        droop = fmax(1 - omega / fixed["omega_0"], DROOP_FLOOR)
        return torque_max * droop ** Symbol("exponent")
    if key == "mk-modified":
        drive = torque_max * (1 - omega / Symbol("omega_f"))
        return 0.5 * (drive + sqrt(drive**2 + KINK_SMOOTHING**2))
    raise InputError(
        "--law", f"law {key!r} has no closed-loop OCP", "use mk, mk-power, mk-modified"
    )


def law_slope(key: str, fixed: Mapping[str, float], env: Mapping[str, Any], m) -> Any:
    """∂M/∂ω of the family ``key`` (for dM/dt = ∂M/∂ω · ω̇)."""
    torque_max, omega = env["torque_max"], env["omega"]
    if key == "mk":
        return -torque_max / fixed["omega_0"] + 0 * omega
    if key == "mk-power":
        gamma, omega_0 = env["exponent"], fixed["omega_0"]
        droop = m.fmax(1 - omega / omega_0, DROOP_FLOOR)
        return -torque_max * gamma / omega_0 * droop ** (gamma - 1)
    drive = torque_max * (1 - omega / env["omega_f"])
    active = 0.5 * (1 + drive / m.sqrt(drive**2 + KINK_SMOOTHING**2))
    return -active * torque_max / env["omega_f"]


@dataclass(frozen=True)
class Slack:
    """A requirement's slack parameter and the scale its violation is measured in."""

    requirement: str
    scale: float

    @property
    def symbol(self) -> Symbol:
        return Symbol(f"slack_{self.requirement}")


class ClosedLoopOCP:
    """Builds the closed-loop problem of ``family`` on ``parameters`` for requirements ``req``.

    ``reference_torque`` (t, M) enables the closeness objective ∫(M − M*(t))² dt.
    """

    def __init__(
        self,
        family: LawFamily,
        parameters: WebParameters,
        req: Requirements,
        effort_scale: float,
        reference_torque: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        self.family, self.parameters, self.req = family, parameters, req
        self.fixed = family.fixed_values(parameters, {})
        self.torque = law_torque(family.key, self.fixed)
        self.effort_scale = effort_scale
        self.reference_torque = reference_torque
        self.window_start = req.final_time * (1 - req.residual_window)
        self.slacks = self._slacks()

    def _slacks(self) -> dict[str, Slack]:
        req = self.req
        scales = {
            "omega_min": max(req.omega_min, 1e-3 * req.omega_f),
            "final_omega": req.final_omega_tolerance,
            "final_angle": req.final_angle_tolerance,
            "final_angle_rate": req.final_angle_rate_tolerance,
            "residual_oscillation": req.residual_amplitude,
            "torque_min": req.torque_max,
            "torque_max": req.torque_max,
        }
        if req.torque_rate_max is not None:
            scales["torque_rate"] = req.torque_rate_max
        if req.power_max is not None:
            scales["power"] = req.power_max
        return {name: Slack(name, scale) for name, scale in scales.items()}

    # -- the problem ---------------------------------------------------------------------------
    def problem(
        self, objective: str = "effort", slack_weights: Mapping[str, float] | None = None
    ) -> Problem:
        """The OCP for ``objective`` ("effort", "closeness" or "elastic").

        ``slack_weights`` None: every slack is fixed at zero (a design).  Otherwise every slack
        is free and the cost adds Σ w_r s_r / scale_r (the elastic problem, objective
        "elastic"; a requirement missing from the weights is free at no cost).
        """
        p, req = self.parameters, self.req
        x0, _ = hub_coiled_initial_state(p)
        problem = Problem(f"design {self.family.key}", constants=dict(self.fixed))
        for name, low, high in zip(
            self.family.names, self.family.lower, self.family.upper, strict=True
        ):
            upper = req.torque_max if name == "torque_max" else high
            problem.add_parameter(name, low, upper if math.isfinite(upper) else 10.0)
        for slack in self.slacks.values():
            upper = 0.0 if slack_weights is None else math.inf
            problem.add_parameter(slack.symbol.name, 0.0, upper, guess=0.0)
        if self.window_start <= 1e-3:
            raise InputError("[requirements].residual_window", "the window covers the whole run")
        switch = PhaseTime(1e-3, self.window_start, 0.05 * req.final_time)
        coil = problem.add_phase(COIL_OFF, initial_time=0.0, final_time=switch)
        straight = problem.add_phase(
            STRAIGHT,
            initial_time=PhaseTime(1e-3, self.window_start, switch.guess),
            final_time=self.window_start,
        )
        tail = problem.add_phase(TAIL, initial_time=self.window_start, final_time=req.final_time)
        for phase in (coil, straight, tail):
            phase.mesh = MESHES[phase.name].mesh()
        half_pi = math.pi / 2
        coil.add_state("omega", 0.0, OMEGA_UPPER, initial=x0[0])
        coil.add_state("alpha", x0[1], -half_pi, initial=x0[1], final=-half_pi)
        coil.add_state("alpha_dot", -ALPHA_DOT_BOUND, ALPHA_DOT_BOUND, initial=x0[2])
        for phase in (straight, tail):
            phase.add_state("omega", 0.0, OMEGA_UPPER)
            phase.add_state("alpha", -half_pi, half_pi)
            phase.add_state("alpha_dot", -ALPHA_DOT_BOUND, ALPHA_DOT_BOUND)
        constants = p.constants()
        for phase, rhs in (
            (coil, hc.coiled_clockwise_rhs),
            (straight, hc.straight_rhs),
            (tail, hc.straight_rhs),
        ):
            phase.set_dynamics(self._vector_field(rhs, constants))
            phase.set_lagrange(self._integrand(objective))
            self._path(phase, rhs, constants)
        self._residual(tail)
        problem.link(COIL_OFF, STRAIGHT)
        problem.link(STRAIGHT, TAIL, time=False)
        self._final_conditions(problem)
        if slack_weights is not None:
            problem.minimize(
                sum(
                    slack_weights.get(name, 0.0) * slack.symbol / slack.scale
                    for name, slack in self.slacks.items()
                )
            )
        return problem.validate()

    def _vector_field(self, rhs, constants) -> Callable:
        torque = self.torque

        def vector_field(env: Mapping[str, Any], m: MathNamespace) -> dict[str, Any]:
            x = [env[name] for name in STATES]
            return dict(zip(STATES, rhs(x, [torque.evaluate(env, m)], constants, m), strict=True))

        return vector_field

    def _names(self) -> frozenset[str]:
        return frozenset({*STATES, *self.family.names})

    def _integrand(self, objective: str) -> Expr:
        if objective == "elastic":
            return 1e-9 * self.torque**2 / self.effort_scale
        if objective == "effort":
            return self.torque**2 / self.effort_scale
        if objective != "closeness":
            raise InputError(
                "--objective", f"unknown objective {objective!r}", "use effort or closeness"
            )
        if self.reference_torque is None:
            raise InputError("--objective", "closeness needs the optimal torque history")
        times, values = self.reference_torque
        torque, scale = self.torque, self.effort_scale

        def gap(env, m):
            return (torque.evaluate(env, m) - _interpolate(times, values, env["t"], m)) ** 2 / scale

        return ModelQuantity(gap, self._names() | {"t"})

    def _slack(self, name: str) -> Expr:
        return self.slacks[name].symbol

    def _path(self, phase, rhs, constants) -> None:
        req, torque = self.req, self.torque
        phase.add_path(
            Symbol("omega") + self._slack("omega_min"), req.omega_min, math.inf, "omega_min"
        )
        phase.add_path(torque + self._slack("torque_min"), 0.0, math.inf, "torque_min")
        phase.add_path(torque - self._slack("torque_max"), -math.inf, req.torque_max, "torque_max")
        if req.power_max is not None:
            phase.add_path(
                torque * Symbol("omega") - self._slack("power"), -math.inf, req.power_max, "power"
            )
        if req.torque_rate_max is not None:
            key, fixed = self.family.key, self.fixed

            def rate(env, m):
                x = [env[name] for name in STATES]
                omega_dot = rhs(x, [torque.evaluate(env, m)], constants, m)[0]
                return law_slope(key, fixed, env, m) * omega_dot

            limit, slack = req.torque_rate_max, self._slack("torque_rate")
            quantity = ModelQuantity(rate, self._names())
            phase.add_path(quantity - slack, -math.inf, limit, "torque_rate upper")
            phase.add_path(quantity + slack, -limit, math.inf, "torque_rate lower")

    def _residual(self, tail) -> None:
        amplitude, slack = self.req.residual_amplitude, self._slack("residual_oscillation")
        alpha = Symbol("alpha")
        tail.add_path(alpha - slack, -math.inf, amplitude, "residual_oscillation upper")
        tail.add_path(alpha + slack, -amplitude, math.inf, "residual_oscillation lower")

    def _final_conditions(self, problem: Problem) -> None:
        req = self.req
        relative = (final("omega", TAIL) - req.omega_f) / req.omega_f
        pairs = (
            ("final_omega", relative, req.final_omega_tolerance),
            ("final_angle", final("alpha", TAIL), req.final_angle_tolerance),
            ("final_angle_rate", final("alpha_dot", TAIL), req.final_angle_rate_tolerance),
        )
        for name, value, tolerance in pairs:
            slack = self._slack(name)
            problem.add_boundary(value - slack, -math.inf, tolerance, f"{name} upper")
            problem.add_boundary(value + slack, -tolerance, math.inf, f"{name} lower")

    # -- first guess ---------------------------------------------------------------------------
    def apply_guess(
        self, problem: Problem, theta: Mapping[str, float], run: SimulationResult
    ) -> None:
        """Start from the law's own simulated closed loop at ``theta``."""
        switch = run.straight_time
        if switch is None or switch >= self.window_start:
            raise InputError(
                "design start",
                "the starting law does not straighten the arms before the residual window",
                "raise the starting torque_max",
            )
        t = run.t
        keep = np.concatenate([[True], np.diff(t) > 0])
        t = t[keep]
        states = {name: run.states[name][keep] for name in STATES}

        def trajectory(times: np.ndarray) -> dict[str, np.ndarray]:
            times = np.clip(np.asarray(times, float), t[0], t[-1])
            return {name: np.interp(times, t, values) for name, values in states.items()}

        for phase in problem.phases:
            phase.guess_function = trajectory
        problem.phase(COIL_OFF).final_time.guess = switch
        problem.phase(STRAIGHT).initial_time.guess = switch
        for name, value in theta.items():
            problem.parameters[name].guess = float(value)


def _interpolate(times: np.ndarray, values: np.ndarray, t: Any, m: MathNamespace) -> Any:
    """M*(t) by linear interpolation, for numbers or CasADi rows."""
    if m.name != "casadi":
        return np.interp(t, times, values)
    import casadi as ca

    table = ca.interpolant("reference_torque", "linear", [times], values)
    return table.map(t.shape[1])(t)
