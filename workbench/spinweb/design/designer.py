"""Design a law to the requirements: the closed-loop OCP, confirmed by an event simulation.

:func:`design_law` chooses the free parameters of an MK-type family (Eqs. 4.1–4.3) that minimise
∫M² dt (``effort``) or ∫(M − M*(t))² dt (``closeness`` to the optimal torque history), both
divided by the optimum's J* = ∫M*² dt, subject to every requirement on the closed loop
(:mod:`.law_ocp`), every limit tightened by ``backoff``.  The LGL solution is then re-simulated
by the event simulator at rtol 1e-10 and judged against the case's own requirements; a design
that misses one by the collocation error is redesigned with that limit moved inwards by twice
the miss (:meth:`~workbench.spinweb.requirements.Requirements.moved_past`), up to ``rounds``
designs.

When no parameters of the family meet the requirements, the elastic problem (every
requirement's slack free, Σ s_r / scale_r minimised) says which requirements bind and by how
much together; each binding requirement is then minimised alone (the others free) for the
smallest violation it can reach, and the closest law is judged like a design.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from workbench.ps.mesh_solve import SolveOptions
from workbench.ps.solution import Solution
from workbench.ps.solve import solve
from workbench.sim.result import SimulationResult
from workbench.spinweb.requirements import (
    Judged,
    Requirements,
    Verdicts,
    evaluate,
    trajectory_of_simulation,
)

from .closed_loop import closed_loop_run
from .families import LawFamily, family
from .law_ocp import ClosedLoopOCP
from .reference import ReferenceTrajectory

Progress = Callable[[float, str], None] | None
#: Largest step [s] of the confirming simulation: fine enough to resolve the hub's dip below
#: ω_min between output samples (the verdict takes min ω over the samples).
CONFIRM_MAX_STEP = 0.05
#: IPOPT iterations allowed from the first start before the design restarts from the other one
#: (a closed-loop OCP that converges needs a few hundred).
FIRST_START_ITERATIONS = 600
Objective = Literal["effort", "closeness"]


class DesignOptions(BaseModel):
    """How a design is solved and confirmed."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    objective: Objective = "effort"
    backoff: float = Field(1e-3, gt=0, lt=0.5, description="tightening of every limit")
    rounds: int = Field(4, ge=1, le=8, description="designs tried, each aimed past the misses")
    confirm_rtol: float = Field(1e-10, gt=0, lt=1e-3, description="event-simulation rtol")
    mesh_tol: float = Field(1e-5, gt=0, lt=1e-2, description="LGL mesh error tolerance")
    max_mesh_iterations: int = Field(8, ge=1, le=30)
    #: False: the requirements are dropped from the OCP (every slack free at no cost) and only
    #: judged afterwards: how close the family can come at all (thesis Fig. 4.6).
    enforce_requirements: bool = True


@dataclass
class Binding:
    """A requirement the family cannot meet together with the others."""

    requirement: str
    together: float  # its violation at the elastic optimum, in the requirement's unit
    alone: float  # the least violation it reaches when every other requirement is free

    def to_dict(self) -> dict[str, float | str]:
        return dataclasses.asdict(self)


@dataclass
class DesignResult(Judged):
    """A designed law: parameters, pass/fail verdicts of its confirming run, and evidence."""

    law: str
    objective: str
    parameters: dict[str, float]
    fixed: dict[str, float]
    units: dict[str, str]
    verdicts: Verdicts
    run: SimulationResult
    effort_ratio: float
    closeness: float
    ocp_status: str
    backoff: float
    bindings: list[Binding] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    #: The closed-loop OCP solution behind the design (None when it failed).
    solution: Solution | None = None

    @property
    def message(self) -> str:
        text = f"{self.law} designed for {self.objective} (OCP {self.ocp_status}): "
        text += self.verdicts.message
        if self.bindings:
            text += "; no parameters meet the requirements, binding: " + ", ".join(
                f"{b.requirement} (misses by {b.together:.3g} with the others met, by "
                f"{b.alone:.3g} with them free)"
                for b in self.bindings
            )
        return text

    def summary(self) -> dict[str, Any]:
        """What ``workbench design --json`` prints (the ``fit --json`` keys plus verdicts)."""
        return {
            "law": self.law,
            "parameters": self.parameters,
            "fixed": self.fixed,
            "units": self.units,
            "status": self.status,
            "message": self.message,
            "verdicts": self.verdicts.summary(),
            "objective": self.objective,
            "effort_ratio": self.effort_ratio,
            "closeness": self.closeness,
            "ocp_status": self.ocp_status,
            "backoff": self.backoff,
            "bindings": [b.to_dict() for b in self.bindings],
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per requirement of the confirming run."""
        return self.verdicts.to_dataframe()

    def judged_against(self, req: Requirements) -> DesignResult:
        """This design with its confirming run judged against ``req`` (e.g. the case's own
        requirements, where the design aimed at moved ones)."""
        verdicts = evaluate(trajectory_of_simulation(self.run), req)
        return dataclasses.replace(self, verdicts=verdicts)


def tell(progress: Progress, fraction: float, text: str) -> None:
    if progress is not None:
        progress(fraction, text)


def torque_measures(run: SimulationResult, reference: ReferenceTrajectory, tf: float):
    """(∫M² dt / J*, ∫(M − M*)² dt / J*) of ``run`` over [t₀, t_f]."""
    keep = np.concatenate([[True], np.diff(run.t) > 0]) & (run.t <= tf)
    t, torque = run.t[keep], run.torque[keep]
    scale = max(reference.torque_squared_integral, 1e-300)
    gap = torque - np.interp(t, reference.t, reference.torque)
    return float(np.trapezoid(torque**2, t) / scale), float(np.trapezoid(gap**2, t) / scale)


class Designer:
    """Designs one family on one reference for one requirement set (see module doc)."""

    def __init__(
        self,
        law: str,
        reference: ReferenceTrajectory,
        req: Requirements,
        options: DesignOptions | None = None,
    ) -> None:
        self.family: LawFamily = family(law)
        self.reference, self.req = reference, req
        self.options = options or DesignOptions()
        self.solve_options = SolveOptions(
            mesh_tol=self.options.mesh_tol,
            max_mesh_iterations=self.options.max_mesh_iterations,
        )

    # -- pieces ----------------------------------------------------------------------------------
    def ocp(self, req: Requirements) -> ClosedLoopOCP:
        reference = self.reference
        return ClosedLoopOCP(
            self.family,
            reference.parameters,
            req,
            reference.torque_squared_integral,
            (reference.t, reference.torque),
        )

    def start(self, within_omega_min: bool = False) -> tuple[dict[str, float], SimulationResult]:
        """The family's nominal start (peak optimal torque) with M̂ doubled (at most to M_max)
        until the arms straighten before the residual window.  ``within_omega_min``: then also
        until ω stays above ω_min, and bisected back three times to the least such M̂ (a start
        inside the ω_min bound spares IPOPT a restoration phase; the least such M̂ keeps clear
        of the oscillating high gains)."""
        theta = np.asarray(self.family.start(self.reference), dtype=float)
        theta[0] = min(theta[0], 0.5 * self.req.torque_max)
        run, low = self.simulate(theta, rtol=1e-8), None
        while not self.acceptable(run, within_omega_min) and theta[0] < self.req.torque_max:
            low = theta[0]
            theta[0] = min(2 * theta[0], self.req.torque_max)
            run = self.simulate(theta, rtol=1e-8)
        if within_omega_min and low is not None and self.acceptable(run, True):
            high = theta[0]
            for _ in range(3):
                theta[0] = 0.5 * (low + high)
                trial = self.simulate(theta, rtol=1e-8)
                if self.acceptable(trial, True):
                    high, run = theta[0], trial
                else:
                    low = theta[0]
            theta[0] = high
        return dict(zip(self.family.names, map(float, theta), strict=True)), run

    def acceptable(self, run: SimulationResult, within_omega_min: bool) -> bool:
        """Arms straight before the residual window (and ω ≥ ω_min throughout)."""
        window_start = self.req.final_time * (1 - self.req.residual_window)
        straight = run.straight_time is not None and run.straight_time < window_start
        if not within_omega_min:
            return straight
        return straight and float(np.min(run.omega)) >= self.req.omega_min

    def simulate(self, theta, rtol: float, max_step: float | None = None) -> SimulationResult:
        law = self.family.build(list(theta), self.reference)
        return closed_loop_run(
            law, self.reference, self.req.final_time, rtol, max_step, locked=True
        )

    def theta(self, solution: Solution) -> dict[str, float]:
        return {name: float(solution.parameters[name]) for name in self.family.names}

    def solve(
        self,
        ocp: ClosedLoopOCP,
        objective: str,
        start: tuple[dict[str, float], SimulationResult],
        previous: Solution | None,
        slack_weights: dict[str, float] | None = None,
        refine: bool = True,
        max_iterations: int | None = None,
    ) -> Solution:
        """Solve the closed-loop OCP (``slack_weights``: see :meth:`ClosedLoopOCP.problem`)."""
        problem = ocp.problem(objective, slack_weights)
        ocp.apply_guess(problem, *start)
        options = dataclasses.replace(
            self.solve_options,
            refine=refine,
            max_iterations=max_iterations or self.solve_options.max_iterations,
        )
        return solve(problem, options, previous=previous)

    def judged(self, theta: dict[str, float], ocp_status: str, backoff: float) -> DesignResult:
        """Confirm ``theta`` by an event simulation at the tight tolerance and judge it."""
        run = self.simulate(
            list(theta.values()), rtol=self.options.confirm_rtol, max_step=CONFIRM_MAX_STEP
        )
        verdicts = evaluate(trajectory_of_simulation(run), self.req)
        effort, closeness = torque_measures(run, self.reference, self.req.final_time)
        return DesignResult(
            law=self.family.key,
            objective=self.options.objective,
            parameters=theta,
            fixed=self.family.fixed(self.reference),
            units=self.family.units(),
            verdicts=verdicts,
            run=run,
            effort_ratio=effort,
            closeness=closeness,
            ocp_status=ocp_status,
            backoff=backoff,
        )

    # -- the design ------------------------------------------------------------------------------
    def design(self, progress: Progress = None, previous: Solution | None = None) -> DesignResult:
        """Design, confirm, and tighten until the confirming run passes (module doc).

        ``previous``: a neighbouring design's OCP solution to start from.
        """
        timings: dict[str, float] = {}
        started = time.perf_counter()
        tell(progress, 0.05, f"{self.family.key}: simulated start")
        nominal = self.start()
        if not self.options.enforce_requirements:
            return self.unconstrained(nominal, previous, progress)
        # a warm start brings its own guess; else start inside ω ≥ ω_min, which spares IPOPT a
        # restoration phase (from the nominal start, case 1's modified MK-law is lost)
        start = nominal if previous is not None else self.start(within_omega_min=True)
        result: DesignResult | None = None
        retried = False
        aimed = self.req.tightened(self.options.backoff)
        for round_ in range(self.options.rounds):
            tell(
                progress,
                0.1 + 0.6 * round_ / self.options.rounds,
                f"closed-loop OCP, round {round_ + 1}",
            )
            first_try = FIRST_START_ITERATIONS if result is None and not retried else None
            solution = self.solve(
                self.ocp(aimed), self.options.objective, start, previous, max_iterations=first_try
            )
            if not solution.success and result is None and not retried:
                # lost from the first start: once more, cold, from the other one
                other = nominal if start is not nominal else self.start(within_omega_min=True)
                start, previous, retried = other, None, True
                solution = self.solve(self.ocp(aimed), self.options.objective, start, None)
            if not solution.success:
                break
            previous = solution
            result = self.judged(self.theta(solution), solution.status, self.options.backoff)
            result.solution = solution
            if result.success:
                break
            aimed = aimed.moved_past(result.verdicts)
        timings["design"] = time.perf_counter() - started
        if result is None or not result.success:
            tell(progress, 0.8, "no design meets the requirements: elastic diagnosis")
            started = time.perf_counter()
            result = self.diagnose(start, result)
            timings["diagnosis"] = time.perf_counter() - started
        result.timings = timings
        tell(progress, 1.0, result.status)
        return result

    def unconstrained(self, start, previous: Solution | None, progress: Progress) -> DesignResult:
        """The objective alone, the requirements judged but not imposed."""
        started = time.perf_counter()
        ocp = self.ocp(self.req)
        solution = self.solve(ocp, self.options.objective, start, previous, slack_weights={})
        theta = self.theta(solution) if solution.success else start[0]
        result = self.judged(theta, f"{solution.status}, requirements not imposed", 0.0)
        result.solution = solution if solution.success else None
        result.timings = {"design": time.perf_counter() - started}
        tell(progress, 1.0, result.status)
        return result

    def diagnose(
        self, start: tuple[dict[str, float], SimulationResult], last: DesignResult | None
    ) -> DesignResult:
        """The elastic problem: which requirements bind, together and alone (module doc)."""
        ocp = self.ocp(self.req)
        weights = dict.fromkeys(ocp.slacks, 1.0)
        together = self.solve(ocp, "elastic", start, None, weights, refine=False)
        if not together.success:
            if last is not None:
                return last
            return self.judged(start[0], f"elastic {together.status}", 0.0)
        slacks = {name: together.parameters[s.symbol.name] for name, s in ocp.slacks.items()}
        binding = [name for name, s in ocp.slacks.items() if slacks[name] > 1e-6 * s.scale]
        bindings = []
        for name in binding:
            alone_weights = dict.fromkeys(ocp.slacks, 1e-6) | {name: 1.0}
            alone = self.solve(ocp, "elastic", start, together, alone_weights, refine=False)
            reached = alone.parameters[ocp.slacks[name].symbol.name]
            bindings.append(Binding(name, slacks[name], reached if alone.success else math.nan))
        result = self.judged(self.theta(together), "infeasible", 0.0)
        result.bindings = bindings
        return result


def make_designer(
    law: str,
    reference: ReferenceTrajectory,
    req: Requirements,
    options: DesignOptions | None = None,
) -> Designer:
    """The designer of ``law``: the closed-loop OCP for the MK-type families, the constrained
    optimisation of simulations for the time-scheduled spool law (:mod:`.spool_design`, which
    builds on this module)."""
    if family(law).model == "spool-coiled":
        from .spool_design import SpoolDesigner

        return SpoolDesigner(law, reference, req, options)
    return Designer(law, reference, req, options)


def design_law(
    reference: ReferenceTrajectory,
    law: str,
    req: Requirements,
    options: DesignOptions | None = None,
    progress: Progress = None,
) -> DesignResult:
    """Design the family ``law`` on ``reference`` to ``req`` (module doc)."""
    return make_designer(law, reference, req, options).design(progress)
