"""The validated parameter record of a spin-deployed web (thesis §4.1 data; defaults of
docs/references.md §1).

:class:`WebParameters` is the record users write (the ``[parameters]`` table of a case file);
:func:`web_parameters_from_table` builds it from a parsed TOML table, where each entry is a plain
number or an inline table ``{ value = ..., source = "thesis" | "assumption" }``.
:class:`ModelConstants` holds the numbers the equations use (with J_hub and L_max resolved); its
fields may be floats, NumPy arrays (batch runs) or CasADi symbols.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from workbench.errors import InputError, input_error_from

from .patterns import FoldingPattern, get_pattern

#: Allowed values of the ``source`` field of a case-file parameter.
SOURCES = ("thesis", "assumption")


class WebParameters(BaseModel):
    """Physical data of the hub, web and start of the deployment (SI units)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    pattern: str = Field(
        "star", description="folding pattern name (workbench.spinweb.patterns) [-]"
    )
    side_length: float = Field(100.0, gt=0, description="S, side of the square web [m] (thesis)")
    hub_radius: float = Field(6.3, gt=0, description="r, hub radius [m] (thesis)")
    hub_mass: float = Field(100.0, gt=0, description="m_h, hub mass [kg] (thesis)")
    hub_inertia: float | None = Field(
        None, gt=0, description="J_hub, hub inertia [kg m^2]; default m_h r^2 / 2 (REFERENCES §1)"
    )
    web_mass: float = Field(122.0, ge=0, description="m_w, web mass [kg] (thesis)")
    corner_mass: float = Field(4.0, ge=0, description="m_c, total of all corner masses [kg]")
    tether_mass: float = Field(0.0, ge=0, description="m_t, total tether mass [kg] (LOFT)")
    arms: int = Field(4, ge=1, description="n, number of arms [-] (thesis)")
    outer_radius: float | None = Field(
        None, gt=0, description="R, outer radius of a circular membrane/LOFT [m]; default S/2"
    )
    max_length: float | None = Field(
        None, gt=0, description="L_max, arm length override [m]; default from the folding pattern"
    )
    omega_0: float = Field(2 * math.pi / 5, gt=0, description="ω₀, initial hub rate [rad/s]")
    omega_f: float = Field(3 * math.pi / 10, gt=0, description="ω_f, target final rate [rad/s]")
    omega_min: float = Field(
        math.pi / 20, ge=0, description="ω_min, lowest hub rate (OCP case 1) [rad/s]"
    )
    torque_bound: float = Field(
        50e3, gt=0, description="M_max, upper torque bound of the OCP [N m]"
    )
    final_time: float = Field(200.0, gt=0, description="t_f, final time of the OCP [s]")
    initial_length: float = Field(0.5, gt=0, description="L₀, uncoiled length at start [m]")

    @property
    def hub_inertia_value(self) -> float:
        """J_hub, defaulting to a solid cylinder m_h r² / 2 (docs/references.md §1)."""
        if self.hub_inertia is not None:
            return self.hub_inertia
        return self.hub_mass * self.hub_radius**2 / 2

    @property
    def outer_radius_value(self) -> float:
        """R, defaulting to S/2."""
        return self.outer_radius if self.outer_radius is not None else self.side_length / 2

    @property
    def folding(self) -> FoldingPattern:
        """The folding pattern object."""
        return get_pattern(self.pattern)

    @property
    def max_length_value(self) -> float:
        """L_max: the override, else the pattern's rule (e.g. S/2 − π r / n for star arms)."""
        if self.max_length is not None:
            return self.max_length
        return self.folding.max_length(self)

    @model_validator(mode="after")
    def _check_lengths(self) -> WebParameters:
        get_pattern(self.pattern, "pattern")
        length = self.max_length_value
        if length <= 0:
            raise ValueError(
                f"max_length: the folding pattern gives L_max = {length:.6g} m <= 0; "
                "make the web larger than the hub (side_length/outer_radius)"
            )
        if self.initial_length >= length:
            raise ValueError(
                f"initial_length: L0 = {self.initial_length:g} m is not below "
                f"L_max = {length:.6g} m; choose 0 < L0 < L_max"
            )
        return self

    def constants(self) -> ModelConstants:
        """The numbers the model equations use."""
        return ModelConstants.from_parameters(self)


@dataclass(frozen=True)
class ModelConstants:
    """Resolved model numbers (floats, arrays for batches, or CasADi symbols) plus the pattern."""

    hub_radius: Any
    hub_inertia: Any
    web_mass: Any
    corner_mass: Any
    tether_mass: Any
    max_length: Any
    pattern: FoldingPattern

    @classmethod
    def from_parameters(cls, p: WebParameters) -> ModelConstants:
        return cls(
            hub_radius=p.hub_radius,
            hub_inertia=p.hub_inertia_value,
            web_mass=p.web_mass,
            corner_mass=p.corner_mass,
            tether_mass=p.tether_mass,
            max_length=p.max_length_value,
            pattern=p.folding,
        )

    def a(self, length: Any, m: Any) -> Any:
        """a(L): mass of the uncoiled part."""
        return self.pattern.deployed_mass(length, self, m)

    def b(self, length: Any, m: Any) -> Any:
        """b(L): first mass moment of the uncoiled part."""
        return self.pattern.first_moment(length, self, m)

    def deployable_mass(self, m: Any) -> Any:
        """a(L_max): all mass that leaves the hub."""
        return self.a(self.max_length, m)

    def fully_coiled_inertia(self, m: Any) -> Any:
        """J₀ = J_hub + a(L_max) r², everything on the hub (docs/references.md §2)."""
        return self.hub_inertia + self.deployable_mass(m) * self.hub_radius**2


def _value_and_source(name: str, entry: Any, where: str) -> tuple[Any, str | None]:
    if isinstance(entry, Mapping):
        unknown = set(entry) - {"value", "source", "note"}
        if unknown or "value" not in entry:
            raise InputError(
                f"{where}.{name}",
                "an inline table needs a 'value' (and optionally 'source', 'note')",
                f'write {name} = {{ value = <number>, source = "thesis" }}',
            )
        source = entry.get("source")
        if source is not None and source not in SOURCES:
            raise InputError(
                f"{where}.{name}.source",
                f"unknown source {source!r}",
                f"use one of {', '.join(SOURCES)}",
            )
        return entry["value"], source
    return entry, None


def parameter_sources(table: Mapping[str, Any]) -> dict[str, str | None]:
    """Name -> declared source ("thesis"/"assumption", None if a plain number) of each entry."""
    return {
        name: _value_and_source(name, entry, "[parameters]")[1] for name, entry in table.items()
    }


def web_parameters_from_table(
    table: Mapping[str, Any], where: str = "[parameters]", **overrides: Any
) -> WebParameters:
    """Validated :class:`WebParameters` from a parsed TOML table (plus keyword overrides).

    Raises :class:`InputError` with one line naming the field and the fix.
    """
    values = {name: _value_and_source(name, e, where)[0] for name, e in table.items()}
    values.update(overrides)
    for name, value in values.items():
        if isinstance(value, bool):
            raise InputError(f"{where}.{name}", "a boolean is not a number", "give a number")
    try:
        return WebParameters(**values)
    except ValidationError as error:
        fix = "give a physical value in SI units"
        raise input_error_from(error, where, fix, WebParameters.model_fields) from None
