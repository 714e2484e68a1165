"""Options of a forward simulation: span, tolerances, safety caps and stop conditions."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from workbench.numbers import Bound


class SimulationOptions(BaseModel):
    """How to integrate; the caps make a blow-up end as status "diverged", never a hang."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    t_start: float = Field(0.0, description="start time [s]")
    t_end: float = Field(300.0, description="end time [s]")
    method: Literal["DOP853", "RK45", "Radau", "BDF", "LSODA"] = Field(
        "DOP853", description="integration method (scipy solve_ivp) [-]"
    )
    rtol: float = Field(1e-9, gt=0, lt=1, description="relative tolerance of the integrator [-]")
    atol: float = Field(
        1e-9, gt=0, description="absolute tolerance of the integrator [state units]"
    )
    max_step: Bound = Field(math.inf, gt=0, description="largest solver step [s] (inf: none)")
    max_rhs_evaluations: int = Field(3_000_000, gt=0, description="cap on model evaluations [-]")
    max_wall_seconds: float = Field(60.0, gt=0, description="cap on wall-clock time [s]")
    max_events: int = Field(10_000, gt=0, description="cap on regime switches (chattering) [-]")
    omega_limit: float = Field(1e3, gt=0, description="|ω| above this counts as diverged [rad/s]")
    stop_on_hub_reversal: bool = Field(False, description="stop when the hub turns back [-]")
    stop_on_recoil: bool = Field(False, description="stop when the arms recoil [-]")
    stop_when_straight: bool = Field(False, description="stop when the arms are straight [-]")
    deployed_alpha_tolerance: float | None = Field(None, gt=0, description="|α| band [rad]")
    deployed_alpha_rate_tolerance: float | None = Field(None, gt=0, description="|α̇| [rad/s]")
    deployed_hold_time: float = Field(0.0, ge=0, description="time inside the band [s]")

    @model_validator(mode="after")
    def _check(self) -> SimulationOptions:
        if not self.t_end > self.t_start:
            raise ValueError("t_end: must be greater than t_start; give a later end time")
        tolerances = (self.deployed_alpha_tolerance, self.deployed_alpha_rate_tolerance)
        if (tolerances[0] is None) != (tolerances[1] is None):
            raise ValueError("deployed_alpha_tolerance: give both deployed tolerances or neither")
        return self

    @property
    def stops_when_deployed(self) -> bool:
        return self.deployed_alpha_tolerance is not None
