"""FE case files: a physics case (``workbench.spinweb.cases``) plus an ``[fe]`` table.

The web, hub, start and law come from the same ``[parameters]`` and ``[law]`` tables the
analytical model reads, so one file drives both models; ``[fe]`` adds the mesh, material,
folding and run options (``[case] kind = "fe"``).  ``--set fe.KEY=VALUE`` edits the ``[fe]``
table, other keys go to the physics case (:func:`overridden_fe_data`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from workbench.errors import InputError, input_error_from
from workbench.limits import MAX_FE_NODES, MAX_FE_SNAPSHOT_NODES
from workbench.spinweb.cases import PhysicsCase, apply_overrides, physics_case
from workbench.spinweb.fe.arms import arm_area, coiled_arms_model
from workbench.spinweb.fe.folded_arms import folded_arms_model
from workbench.spinweb.fe.folding import FoldedWeb, coiled_star, incomplete_star, star_web
from workbench.spinweb.fe.material import DENSITY, YOUNGS_MODULUS
from workbench.spinweb.fe.mesh import square_net
from workbench.spinweb.fe.model import FEModel, web_model
from workbench.spinweb.fe.run import run_case
from workbench.spinweb.fe.simulate import FEResult
from workbench.spinweb.parameters import WebParameters, web_parameters_from_table

CORNERS = 4


class FESection(BaseModel):
    """The ``[fe]`` table (docs/references.md §6 defaults)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    mesh_width: float = Field(2.5, gt=0, description="Δ, model mesh width [m]")
    youngs_modulus: float = Field(YOUNGS_MODULUS, gt=0, description="E_ca [Pa]")
    density: float = Field(DENSITY, gt=0, description="ρ_ca [kg/m³]")
    folding: Literal["coiled", "incomplete-star", "star", "arms", "folded-arms"] = Field(
        "coiled", description="how the web starts folded [-]"
    )
    fold_angle: float = Field(0.0, ge=0, le=3.141592653589793, description="θ of 'star' [rad]")
    separation: float = Field(0.01, ge=0, lt=0.05, description="ϑ/α of the coiled arms [-]")
    perturbation: float = Field(0.0, ge=0, description="relative random spread of ϑ per arm [-]")
    seed: int | None = Field(None, description="random seed of the perturbation [-]")
    contact: bool = Field(True, description="model contact between the web and the hub [-]")
    damping_beta: float = Field(0.0, ge=0, description="stiffness damping β [s]; 0 = off")
    t_end: float = Field(100.0, gt=0, description="simulated time [s]")
    history_every: int = Field(50, ge=1, description="steps between history rows [-]")
    snapshots: int = Field(
        200, ge=2, le=5000, description="node snapshots kept for the animation [-]"
    )
    compare: bool = Field(True, description="also run the analytical model [-]")
    threads: int = Field(1, ge=1, le=64, description="threads of the force pass; 1 = serial [-]")


@dataclass(frozen=True)
class FECase:
    """A loaded FE case: the physics case (analytical model, law), the FE options and the
    parameters the FE web is built from (the physics case's, before any ``[model]
    calibrate_from_fe`` gave the analytical model the mesh's J₀, a(L), b(L))."""

    name: str
    physics: PhysicsCase
    fe: FESection
    web: WebParameters

    kind: ClassVar[str] = "fe"

    def run(self, t_end: float | None = None, progress: bool = False) -> FEResult:
        """The FE simulation of the case (:func:`workbench.spinweb.fe.run.run_case`)."""
        return run_case(self, t_end, progress)

    def summary(self, result: FEResult) -> dict[str, Any]:
        """The figures of an FE run (``workbench fe --json``)."""
        return result.summary()

    def folded_web(self) -> FoldedWeb:
        p, fe = self.web, self.fe
        net = square_net(p.side_length, fe.mesh_width)
        if fe.folding in ("coiled", "folded-arms"):
            return coiled_star(net, fe.separation, fe.perturbation, fe.seed)
        if fe.folding == "incomplete-star":
            return incomplete_star(net)
        return star_web(net, fe.fold_angle)

    def model(self) -> FEModel:
        p, fe = self.web, self.fe
        if fe.folding == "arms":  # the analytical model's web (workbench.spinweb.fe.arms)
            (omega0, _, alpha_rate), _ = self.physics.initial_state(p)
            return coiled_arms_model(
                hub_radius=p.hub_radius,
                hub_inertia=p.hub_inertia_value,
                max_length=p.max_length_value,
                web_mass=p.web_mass,
                corner_mass=p.corner_mass,
                arms=p.arms,
                mesh_width=fe.mesh_width,
                youngs_modulus=fe.youngs_modulus,
                density=fe.density,
                omega0=omega0,
                contact=fe.contact,
                initial_length=p.initial_length,
                initial_alpha_rate=alpha_rate,
                damping_beta=fe.damping_beta,
            )
        folded = self.folded_web()
        web = web_model(
            folded,
            web_mass=p.web_mass,
            corner_mass=p.corner_mass / CORNERS,
            hub_inertia=p.hub_inertia_value,
            hub_radius=p.hub_radius,
            omega0=p.omega_0,
            youngs_modulus=fe.youngs_modulus,
            density=fe.density,
            contact=fe.contact,
            damping_beta=fe.damping_beta,
        )
        if fe.folding == "folded-arms":  # the star held folded (workbench.spinweb.fe.folded_arms)
            area = arm_area(p.web_mass, fe.density, p.arms, p.max_length_value)
            return folded_arms_model(folded, web, fe.youngs_modulus, area)
        return web


def fe_section(table: Mapping[str, Any]) -> FESection:
    """Validated ``[fe]`` table; InputError naming the field."""
    try:
        return FESection(**table)
    except ValidationError as error:
        fix = f"valid keys: {', '.join(FESection.model_fields)}"
        raise input_error_from(error, "[fe]", fix, FESection.model_fields) from None


def overridden_fe_data(
    data: Mapping[str, Any], law_name: str | None = None, settings: Mapping[str, Any] | None = None
) -> dict:
    """An FE case dict with ``--law`` and ``--set`` applied (``fe.*`` keys edit ``[fe]``, the
    others the physics tables)."""
    data = dict(data)
    fe_table = dict(data.pop("fe", {}))
    physics_settings = {}
    for key, value in (settings or {}).items():
        if key.startswith("fe."):
            fe_table[key.removeprefix("fe.")] = value
        else:
            physics_settings[key] = value
    return {**apply_overrides(data, law_name, physics_settings), "fe": fe_table}


def fe_case(data: Mapping[str, Any], base: Path | None = None) -> FECase:
    """The FE case of a case dict; relative paths in it resolve against ``base``."""
    physics = physics_case({k: v for k, v in data.items() if k != "fe"}, base)
    fe = fe_section(data.get("fe", {}))
    web = physics.parameters
    if physics.model.calibrate_from_fe is not None:
        web = web_parameters_from_table(data.get("parameters", {}), pattern=physics.model.pattern)
    check_fe_size(web, fe)
    return FECase(name=physics.name, physics=physics, fe=fe, web=web)


def check_fe_size(p: WebParameters, fe: FESection) -> None:
    """InputError when the web of parameters ``p`` at ``fe.mesh_width`` (the square net, or the
    arms of ``folding = "arms"``) has more than MAX_FE_NODES nodes, or its snapshots more than
    MAX_FE_SNAPSHOT_NODES node states (checked before the web is built)."""
    side_length = p.side_length
    if fe.folding == "arms":
        nodes = p.arms * (p.max_length_value / fe.mesh_width + 2)
        finest = p.arms * p.max_length_value / (MAX_FE_NODES - 2 * p.arms)
    else:
        nodes = (side_length / fe.mesh_width + 1) ** 2
        finest = side_length / (MAX_FE_NODES**0.5 - 1)
    if nodes > MAX_FE_NODES:
        raise InputError(
            "[fe].mesh_width",
            f"{fe.mesh_width:g} m on a {side_length:g} m web gives {nodes:.0f} nodes, above the "
            f"limit of {MAX_FE_NODES}",
            f"use mesh_width >= {finest:.3g} m",
        )
    if nodes * fe.snapshots > MAX_FE_SNAPSHOT_NODES:
        raise InputError(
            "[fe].snapshots",
            f"{fe.snapshots} snapshots of {nodes:.0f} nodes are above the limit of "
            f"{MAX_FE_SNAPSHOT_NODES} node states",
            f"keep at most {int(MAX_FE_SNAPSHOT_NODES // nodes)} snapshots",
        )
