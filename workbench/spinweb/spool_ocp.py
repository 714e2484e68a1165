"""The optimal deployment of spool-coiled arms (thesis §3.2.3, Eqs. 3.32–3.35) as an OCP.

One phase on :func:`~workbench.spinweb.spool_coiled.spool_rhs` (the physics model's own
equations): states (ω, φ, φ̇, L, L̇), controls the hub torque 0 ≤ M ≤ M_max and the total spool
tension 0 ≤ nN ≤ nN_max (a spool can only pull).  The arms pay out from L₀ (at rest relative to
the hub, φ = φ̇ = L̇ = 0) to L_max, where they arrive at rest: L = L_max, L̇ = 0, φ = 0, φ̇ = 0,
ω = ω_f at the fixed t_f; ω ≥ ω_min and L̇ ≥ 0 throughout.

Cost (assumption, the thesis states none for spools): ∫ (M² + (r nN)²) dt, the tension counted
as the torque it would exert at the hub radius, which keeps the problem regular in nN.
The first guess is the spool-hedgepeth law's forward simulation, held at its end state once the
arms are out.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from workbench.laws import make_law
from workbench.mathns import MathNamespace
from workbench.ocp.casefile import OCPCase, SolverSpec
from workbench.ocp.model import Problem
from workbench.ps.solution import Solution
from workbench.sim.options import SimulationOptions
from workbench.sim.result import SimulationResult
from workbench.sim.simulate import simulate

from .models import MODELS, spool_initial_state
from .ocp import PhaseMesh
from .ocp_terms import (
    TORQUE,
    TORQUE_RATE,
    BolzaTerms,
    TermBuilder,
    dense_minimum,
    dense_values,
    node_values,
    parameter_constants,
    torque_as_state,
    torque_rate_series,
)
from .parameters import WebParameters
from .spool_coiled import spool_rhs

STATES = ("omega", "phi", "phi_dot", "L", "L_dot")
CONTROLS = ("torque", "tension")
DEPLOY = "deploy"


class SpoolGuessLaw(BaseModel):
    """The spool-hedgepeth law that simulates the first guess (its parameters, SI units)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    torque_max: float = Field(1000.0, ge=0, description="M̂, peak torque of the guess law [N m]")
    release_time: float = Field(60.0, gt=0, description="time the guess law releases the spool [s]")
    ramp_time: float = Field(20.0, gt=0, description="ramp time of the guess law's torque [s]")
    slow_rate: float = Field(0.5, ge=0, description="L̇ of the slow deployment [m/s]")
    fast_rate: float = Field(1.0, gt=0, description="L̇ of the fast deployment [m/s]")


#: The cost when a spool case states none (the module docstring's assumption).
SPOOL_COST = "torque^2 + (hub_radius*tension)^2"


class SpoolOCPSection(BolzaTerms):
    """The ``[ocp]`` table of a spool optimal-control case file (cost and constraints as in
    :class:`~.ocp_terms.BolzaTerms`; with neither lagrange nor mayer, :data:`SPOOL_COST`)."""

    default_lagrange: ClassVar[str] = SPOOL_COST
    tension_bound: float = Field(2e4, gt=0, description="nN_max [N]")
    phi_bound: float = Field(1.5, gt=0, description="|φ| bound keeping the NLP bounded [rad]")
    rate_bound: float = Field(10.0, gt=0, description="|φ̇| and L̇ bound [rad/s, m/s]")
    omega_upper: float = Field(
        10.0, gt=0, description="upper bound of ω keeping the NLP bounded [rad/s]"
    )
    #: Segments growing 6% each: short ones where the arms start paying out (on 40 equal ones a
    #: refinement pass took 1364 IPOPT iterations moving the pay-out start; docs/web-ocp.md).
    mesh: PhaseMesh = PhaseMesh(segments=40, nodes=6, grading=1.06)
    guess: SpoolGuessLaw = SpoolGuessLaw()


def _vector_field(p) -> Any:
    def vector_field(env: Mapping[str, Any], m: MathNamespace) -> dict[str, Any]:
        x = [env[name] for name in STATES]
        u = [env[name] for name in CONTROLS]
        return dict(zip(STATES, spool_rhs(x, u, p, m), strict=True))

    return vector_field


def spool_ocp(params: WebParameters, ocp: SpoolOCPSection, name: str = "spool") -> Problem:
    """The one-phase spool deployment OCP of the module docstring."""
    p = params.constants()
    x0, _ = spool_initial_state(params)
    length_max = float(p.max_length)
    problem = Problem(name, constants=parameter_constants(params))
    phase = problem.add_phase(DEPLOY, initial_time=0.0, final_time=params.final_time)
    phase.mesh = ocp.mesh.mesh()
    rate = ocp.rate_bound
    phase.add_state("omega", params.omega_min, ocp.omega_upper, initial=x0[0], final=params.omega_f)
    phase.add_state("phi", -ocp.phi_bound, ocp.phi_bound, initial=0.0, final=0.0)
    phase.add_state("phi_dot", -rate, rate, initial=0.0, final=0.0)
    phase.add_state("L", x0[3], length_max, initial=x0[3], final=length_max)
    phase.add_state("L_dot", 0.0, rate, initial=0.0, final=0.0)
    phase.add_control(TORQUE, 0.0, params.torque_bound)
    phase.add_control("tension", 0.0, ocp.tension_bound)
    phase.set_dynamics(_vector_field(p))
    if ocp.torque_rate_bound is not None:
        torque_as_state(phase, ocp.torque_rate_bound, start_at_rest=True)
    TermBuilder(problem, MODELS["spool-coiled"], {DEPLOY: "spool"}, CONTROLS, p).apply(
        ocp, ocp.integrand
    )
    return problem.validate()


def spool_guess_simulation(params: WebParameters, ocp: SpoolOCPSection) -> SimulationResult:
    """Forward simulation under the guess law (stops when the arms are fully out)."""
    law = make_law("spool-hedgepeth", **ocp.guess.model_dump())
    x0, regime = spool_initial_state(params)
    options = SimulationOptions(t_end=params.final_time)
    return simulate(MODELS["spool-coiled"], params.constants(), law, x0, regime, options)


def apply_spool_guess(problem: Problem, simulation: SimulationResult) -> None:
    """The simulated trajectory as first guess, held at its last state after it ends."""
    t = simulation.t
    series = {name: simulation.states[name] for name in STATES}
    series[TORQUE], series["tension"] = simulation.torque, simulation.tension
    rate_t, rate = torque_rate_series(t, simulation.torque)
    series[TORQUE_RATE] = np.interp(t, rate_t, rate)

    def trajectory(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.clip(np.asarray(times, float), t[0], t[-1])
        return {name: np.interp(times, t, values) for name, values in series.items()}

    problem.phase(DEPLOY).guess_function = trajectory


@dataclass
class SpoolOCPCase(OCPCase):
    """A loaded spool OCP case (``[model] kind = "spool-coiled"``), first guess applied; solved
    directly with refinement (no continuation or diagnosis for spools yet)."""

    parameters: WebParameters
    ocp: SpoolOCPSection
    solver: SolverSpec

    kind: ClassVar[str] = "spool-ocp"
    #: SI units of the states and controls, for axis titles.
    units: ClassVar[dict[str, str]] = {
        "omega": "rad/s",
        "phi": "rad",
        "phi_dot": "rad/s",
        "L": "m",
        "L_dot": "m/s",
        "torque": "N m",
        "tension": "N",
    }

    def summary(self, solution: Solution) -> dict[str, Any]:
        """Torque and tension peaks, and the lowest ω and spool tension nN of the dense
        interpolation."""
        phase = solution.phase(DEPLOY)
        p = self.parameters.constants()
        return {
            "torque_peak": float(node_values(phase, TORQUE).max()),
            "tension_peak": float(node_values(phase, "tension").max()),
            "omega_min": float(dense_values(phase)["omega"].min()),
            "omega_min_bound": self.parameters.omega_min,
            "tension_min": dense_minimum(
                solution, MODELS["spool-coiled"], {DEPLOY: "spool"}, CONTROLS, p, "nN"
            ),
        }


def build_spool_case(
    name: str, parameters: WebParameters, ocp: SpoolOCPSection, solver: SolverSpec
) -> SpoolOCPCase:
    """The spool case with its simulated first guess applied."""
    problem = spool_ocp(parameters, ocp, name)
    apply_spool_guess(problem, spool_guess_simulation(parameters, ocp))
    return SpoolOCPCase(problem, parameters, ocp, solver)
