"""The optimal deployment-control problem of the hub-coiled web (thesis §4.1, paper 3).

Two phases built from the physics model's own regime functions (no second copy of the
equations): "coil-off" integrates :func:`~workbench.spinweb.hub_coiled.coiled_clockwise_rhs`
from the coiled start until α = −π/2, "straight" integrates
:func:`~workbench.spinweb.hub_coiled.straight_rhs` with α ≥ −π/2 to the fixed (or free) final
time.  The phases are linked by continuity of (ω, α, α̇) and time at the free switch time; the
final conditions are α = 0, α̇ = 0, ω = ω_f; ω ≥ ω_min on both phases; 0 ≤ M ≤ M_max.
Cost (Eq. 3.44) and further constraints as the case states them (:mod:`.ocp_terms`), e.g.
∫ M² dt (cases 1, 2) or ∫ (M² + w (ω − ω_f)²) dt (case 3); ``torque_rate_bound`` makes M a state
starting from 0 with |Ṁ| bounded; ``free_final_time`` frees t_f within its bounds.

The first guess comes from a forward simulation under a feasible feedback law (the modified
MK-law with a large M̂ by default), with the switch time taken from the simulated event.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from workbench.laws import make_law, wrap_law
from workbench.limits import MAX_NODES_PER_SEGMENT, MAX_SEGMENTS, MAX_TOTAL_NODES
from workbench.mathns import MathNamespace
from workbench.ocp.model import Mesh, PhaseTime, Problem
from workbench.sim.options import SimulationOptions
from workbench.sim.result import SimulationResult
from workbench.sim.simulate import simulate

from . import hub_coiled as hc
from .models import MODELS, hub_coiled_initial_state
from .ocp_terms import (
    TORQUE,
    TORQUE_RATE,
    BolzaTerms,
    TermBuilder,
    parameter_constants,
    torque_as_state,
    torque_rate_series,
)
from .parameters import ModelConstants, WebParameters

STATES = ("omega", "alpha", "alpha_dot")
COIL_OFF, STRAIGHT = "coil-off", "straight"
#: The physics regime each phase integrates (its derived quantities, :mod:`.ocp_terms`).
REGIMES = {COIL_OFF: "coiled_clockwise", STRAIGHT: "straight"}


class PhaseMesh(BaseModel):
    """Initial mesh of a phase: segments whose widths grow geometrically by ``grading``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    segments: int = Field(12, ge=1, le=MAX_SEGMENTS, description="segments of the initial mesh [-]")
    nodes: int = Field(8, ge=3, le=MAX_NODES_PER_SEGMENT, description="LGL nodes per segment [-]")
    grading: float = Field(
        1.0, gt=0, le=100, description="width ratio of neighbouring segments [-]"
    )

    @property
    def total_nodes(self) -> int:
        return self.segments * (self.nodes - 1) + 1

    @model_validator(mode="after")
    def _size(self) -> PhaseMesh:
        if self.total_nodes > MAX_TOTAL_NODES:
            raise ValueError(
                f"the mesh has {self.total_nodes} nodes (segments x (nodes - 1) + 1), above the "
                f"limit of {MAX_TOTAL_NODES}; use fewer segments or nodes"
            )
        return self

    def mesh(self) -> Mesh:
        widths = self.grading ** np.arange(self.segments)
        fractions = np.concatenate([[0.0], np.cumsum(widths) / widths.sum()])
        fractions[-1] = 1.0
        return Mesh(tuple(float(f) for f in fractions), (self.nodes - 1,) * self.segments)


#: The built-in costs (Eq. 3.44) as Lagrange integrands of the expression language.
COST_PRESETS = {
    "torque": "torque^2",
    "torque-and-rate": "torque^2 + rate_weight*(omega - omega_f)^2",
}


class OCPSection(BolzaTerms):
    """The ``[ocp]`` table of a web optimal-control case file.

    The cost is ``lagrange`` and ``mayer`` (:class:`~.ocp_terms.BolzaTerms`), or a preset
    ``cost`` (:data:`COST_PRESETS`); with neither, ∫ M² dt.
    """

    default_lagrange: ClassVar[str] = COST_PRESETS["torque"]
    cost: Literal["torque", "torque-and-rate"] | None = Field(
        None, description="a preset cost (COST_PRESETS) instead of lagrange [-]"
    )
    rate_weight: float = Field(
        0.0, ge=0, description="w, weight of the case-3 cost [N² m² s² / rad²]"
    )
    free_final_time: bool = Field(
        False, description="t_f free between final_time_lower and final_time_upper [-]"
    )
    final_time_lower: float = Field(1.0, gt=0, description="lower bound of a free t_f [s]")
    final_time_upper: float | None = Field(
        None, gt=0, description="upper bound of a free t_f; default 2 t_f [s]"
    )
    alpha_dot_bound: float = Field(
        10.0, gt=0, description="|α̇| bound keeping the NLP bounded [rad/s]"
    )
    omega_upper: float = Field(
        10.0, gt=0, description="upper bound of ω keeping the NLP bounded [rad/s]"
    )
    coil_off_mesh: PhaseMesh = PhaseMesh(segments=12, nodes=8, grading=1.3)
    straight_mesh: PhaseMesh = PhaseMesh(segments=24, nodes=8, grading=1.0)
    guess_law: str = Field(
        "mk-modified",
        description="feedback law that simulates the first guess (workbench.laws) [-]",
    )
    guess_torque_max: float = Field(20e3, gt=0, description="M̂, torque_max of the guess law [N m]")

    @model_validator(mode="after")
    def _mesh_size(self) -> OCPSection:
        check_total_nodes(self.coil_off_mesh.total_nodes + self.straight_mesh.total_nodes)
        if self.cost is not None and self.lagrange is not None:
            raise ValueError("cost: give cost (a preset) or lagrange, not both")
        return self

    @property
    def integrand(self) -> str | None:
        """The Lagrange integrand: ``cost``'s preset, else as :class:`~.ocp_terms.BolzaTerms`
        (∫ M² when neither ``lagrange`` nor ``mayer`` is given)."""
        if self.cost is not None:
            return COST_PRESETS[self.cost]
        return super().integrand


def check_total_nodes(total: int) -> None:
    """ValueError (pydantic's) when an initial web mesh has more than MAX_TOTAL_NODES nodes."""
    if total > MAX_TOTAL_NODES:
        raise ValueError(
            f"coil_off_mesh: the initial meshes have {total} nodes, above the limit of "
            f"{MAX_TOTAL_NODES}; use fewer segments or nodes"
        )


def _vector_field(rhs: Callable, p: ModelConstants) -> Callable:
    """Wrap a regime right-hand side ``rhs(x, u, p, m)`` as a phase vector field."""

    def vector_field(env: Mapping[str, Any], m: MathNamespace) -> dict[str, Any]:
        x = [env[name] for name in STATES]
        return dict(zip(STATES, rhs(x, [env[TORQUE]], p, m), strict=True))

    return vector_field


def web_ocp(params: WebParameters, ocp: OCPSection, name: str = "web") -> Problem:
    """The two-phase hub-coiled OCP for ``params`` (docs/references.md §1 defaults), with the
    case's cost and constraints (:mod:`.ocp_terms`)."""
    p = params.constants()
    x0, _ = hub_coiled_initial_state(params)
    half_pi = math.pi / 2
    t_final = params.final_time
    final_time = (
        PhaseTime(ocp.final_time_lower, ocp.final_time_upper or 2 * t_final, t_final)
        if ocp.free_final_time
        else t_final
    )
    constants = {**parameter_constants(params), "rate_weight": ocp.rate_weight}
    problem = Problem(name, constants=constants)
    coil = problem.add_phase(
        COIL_OFF, initial_time=0.0, final_time=PhaseTime(1e-3, t_final, 0.1 * t_final)
    )
    straight = problem.add_phase(
        STRAIGHT, initial_time=PhaseTime(1e-3, t_final, 0.1 * t_final), final_time=final_time
    )
    coil.mesh, straight.mesh = ocp.coil_off_mesh.mesh(), ocp.straight_mesh.mesh()
    rate = ocp.alpha_dot_bound
    coil.add_state("omega", params.omega_min, ocp.omega_upper, initial=x0[0])
    coil.add_state("alpha", x0[1], -half_pi, initial=x0[1], final=-half_pi)
    coil.add_state("alpha_dot", -rate, rate, initial=x0[2])
    straight.add_state("omega", params.omega_min, ocp.omega_upper, final=params.omega_f)
    straight.add_state("alpha", -half_pi, half_pi, final=0.0)
    straight.add_state("alpha_dot", -rate, rate, final=0.0)
    for phase, rhs in ((coil, hc.coiled_clockwise_rhs), (straight, hc.straight_rhs)):
        phase.add_control(TORQUE, 0.0, params.torque_bound)
        phase.set_dynamics(_vector_field(rhs, p))
        if ocp.torque_rate_bound is not None:
            torque_as_state(phase, ocp.torque_rate_bound, start_at_rest=phase is coil)
    terms = TermBuilder(problem, MODELS["hub-coiled"], REGIMES, (TORQUE,), p)
    terms.apply(ocp, ocp.integrand)
    problem.link(COIL_OFF, STRAIGHT)
    return problem.validate()


def guess_simulation(params: WebParameters, ocp: OCPSection) -> SimulationResult:
    """Forward simulation under the guess law (feasible for the defaults), slewing no faster
    than ``torque_rate_bound`` when the case bounds the torque rate."""
    law = make_law(ocp.guess_law, torque_max=ocp.guess_torque_max, omega_f=params.omega_f)
    if ocp.torque_rate_bound is not None:
        law = wrap_law(law, {"rate_limit": {"max_rate": ocp.torque_rate_bound}})
    x0, regime = hub_coiled_initial_state(params)
    options = SimulationOptions(t_end=params.final_time)
    return simulate(MODELS["hub-coiled"], params.constants(), law, x0, regime, options)


def apply_simulation_guess(problem: Problem, simulation: SimulationResult) -> float:
    """Use the simulated trajectory as first guess; returns the guessed switch time."""
    switch = simulation.straight_time
    if switch is None:
        raise ValueError("the guess simulation never reached straight arms")
    t, torque = simulation.t, simulation.torque
    rate_t, rate = torque_rate_series(t, torque)

    def trajectory(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.clip(np.asarray(times, float), t[0], t[-1])
        values = {name: np.interp(times, t, simulation.states[name]) for name in STATES}
        values[TORQUE] = np.interp(times, t, torque)
        values[TORQUE_RATE] = np.interp(times, rate_t, rate)
        return values

    coil, straight = problem.phase(COIL_OFF), problem.phase(STRAIGHT)
    coil.final_time.guess = switch
    straight.initial_time.guess = switch
    coil.guess_function = straight.guess_function = trajectory
    return switch
