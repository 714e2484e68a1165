"""Physics case files (TOML): model, parameters, law, simulation options.

Schema (every section optional, unknown keys rejected)::

    [case]        kind = "physics", name, description
    [model]       kind = "hub-coiled" | "spool-coiled"; pattern = "star" | ...;
                  coiling = "clockwise" | "counterclockwise"; calibrate_from_fe = "fe.toml"
    [parameters]  WebParameters fields, each a number or { value = ..., source = "thesis" |
                  "assumption" }
    [initial]     omega (default ω₀), alpha_dot (default the start-up limit), hub-coiled only
    [law]         name = "<law>", the law's parameters, and optional sub-tables
                  [law.delay] delay, [law.saturation] lower/upper, [law.rate_limit] max_rate,
                  time_constant; a tabulated law may give file = "torque.csv" (columns t, torque)
    [simulation]  SimulationOptions fields (t_end, rtol, stop_on_hub_reversal, ...)
    [requirements] the design requirements (:mod:`workbench.spinweb.requirements`)

:func:`model_section_from_table` and :func:`~workbench.spinweb.parameters.web_parameters_from_table`
are reusable by other case formats (the optimal-control cases).  Files are read and dispatched
by the front door :func:`workbench.spinweb.case.load_case`.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from workbench.errors import InputError, input_error_from
from workbench.laws import LAWS, FeedbackLaw, law_from_table
from workbench.laws.registry import law_fields
from workbench.sim.options import SimulationOptions
from workbench.sim.result import SimulationResult
from workbench.sim.simulate import simulate

from .models import MODELS, hub_coiled_initial_state, spool_initial_state
from .parameters import WebParameters, parameter_sources, web_parameters_from_table
from .requirements import Requirements, requirements_from_table

SECTIONS = ("case", "model", "parameters", "initial", "law", "simulation", "requirements")


class ModelSection(BaseModel):
    """The ``[model]`` table."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    kind: Literal["hub-coiled", "spool-coiled"] = Field(
        "hub-coiled", description="the physics model: a hub-coiled or a spool-coiled web [-]"
    )
    pattern: str = Field(
        "star", description="folding pattern name (workbench.spinweb.patterns) [-]"
    )
    coiling: Literal["clockwise", "counterclockwise"] = Field(
        "clockwise", description="direction the arms coil around the hub [-]"
    )
    calibrate_from_fe: str | dict[str, Any] | None = Field(
        None,
        description=(
            "FE case file (relative to this one) whose folded mesh gives J₀, a(L), b(L) "
            "(workbench.spinweb.fe.calibration); a stored run holds the parsed file [-]"
        ),
    )


class InitialSection(BaseModel):
    """The ``[initial]`` table."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    alpha_dot: float | None = Field(
        None, description="α̇₀, initial arm rate; default from the model [rad/s]"
    )
    omega: float | None = Field(None, description="ω₀, initial hub rate instead of omega_0 [rad/s]")


class CaseSection(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = Field(
        "", max_length=200, description="the case's name, which its runs are stored under [-]"
    )
    description: str = Field("", description="one line on what the case is [-]")


def _validated(cls: type[BaseModel], table: Mapping[str, Any], where: str) -> Any:
    try:
        return cls(**table)
    except ValidationError as error:
        raise input_error_from(error, where, known=cls.model_fields) from None


def model_section_from_table(table: Mapping[str, Any]) -> ModelSection:
    """Validated ``[model]`` section."""
    return _validated(ModelSection, table, "[model]")


def case_parameters(data: Mapping[str, Any], base: Path | None = None) -> WebParameters:
    """The analytical web of a parsed case: its ``[parameters]`` with ``[model].pattern``, or,
    when ``[model].calibrate_from_fe`` names an FE case (a file relative to ``base``, the case
    file's folder, default the working directory; or that file parsed, as a job stores it:
    :func:`inline_calibration`), with J₀, a(L), b(L) and L_max of its folded mesh
    (Eqs. 3.21–3.22 fitted, :mod:`workbench.spinweb.fe.calibration`).  Every job that builds the
    web from a case's tables reads it here: simulate, fe, solve, fit, design, robust."""
    model = model_section_from_table(data.get("model") or {})
    table = data.get("parameters", {})
    parameters = web_parameters_from_table(table, pattern=model.pattern)
    reference = model.calibrate_from_fe
    if reference is None:
        return parameters
    from .fe.calibration import calibrated_parameters, read_fe_case

    if isinstance(reference, str):
        path = (base or Path.cwd()) / reference
        fe_case, source = read_fe_case(path), str(path)
    else:
        fe_case, source = reference, "the inline FE case"
    overrides = calibrated_parameters(fe_case, source, parameters.hub_radius)
    return web_parameters_from_table(table, **overrides)


def inline_calibration(data: dict[str, Any], folder: Path) -> dict[str, Any]:
    """The case with a ``[model].calibrate_from_fe`` path (relative to ``folder``) replaced by
    the FE case file it names, parsed: the case a job runs, keys and stores then stands alone
    (a later design from the stored run needs no file) and its key changes with the FE web."""
    model = data.get("model")
    if not isinstance(model, Mapping) or not isinstance(model.get("calibrate_from_fe"), str):
        return data
    from .fe.calibration import read_fe_case

    fe_case = read_fe_case(folder / model["calibrate_from_fe"])
    return {**data, "model": {**model, "calibrate_from_fe": fe_case}}


@dataclass(frozen=True)
class PhysicsCase:
    """A loaded, validated physics case."""

    name: str
    model: ModelSection
    parameters: WebParameters
    sources: dict[str, str | None]
    initial: InitialSection
    law: FeedbackLaw
    simulation: SimulationOptions
    requirements: Requirements

    kind: ClassVar[str] = "physics"

    def initial_state(self, parameters: WebParameters | None = None) -> tuple[list[float], str]:
        """(x0, regime) for this case's (or the given, e.g. dispersed) parameters."""
        parameters = parameters or self.parameters
        if self.model.kind == "spool-coiled":
            return spool_initial_state(parameters)
        x0, regime = hub_coiled_initial_state(
            parameters, self.model.coiling, self.initial.alpha_dot
        )
        if self.initial.omega is not None:
            x0[0] = self.initial.omega
        return x0, regime

    def run(self) -> SimulationResult:
        """Simulate the case (never raises on a numerical failure)."""
        x0, regime = self.initial_state()
        model = MODELS[self.model.kind]
        return simulate(model, self.parameters.constants(), self.law, x0, regime, self.simulation)

    def summary(self, result: SimulationResult) -> dict[str, Any]:
        """The figures of a simulation of this case (``workbench simulate --json``)."""
        return result.summary()


def _read_tabulated(law: dict[str, Any], base: Path) -> None:
    """Replace ``file = "..."`` of a tabulated law by its ``times`` and ``torques`` columns."""
    path = base / str(law.pop("file"))
    try:
        data = np.genfromtxt(path, delimiter=",", names=True)
        law["times"], law["torques"] = data["t"].tolist(), data["torque"].tolist()
    except (OSError, ValueError) as error:
        raise InputError(
            "[law] file", f"cannot read {path}: {error}", "give a CSV with columns t,torque"
        ) from None


def physics_case(data: Mapping[str, Any], base: Path | None = None) -> PhysicsCase:
    """Build a :class:`PhysicsCase` from a parsed case (paths relative to ``base``)."""
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise InputError(f"[{unknown[0]}]", "unknown section", f"use {', '.join(SECTIONS)}")
    meta = _validated(CaseSection, data.get("case", {}), "[case]")
    model = model_section_from_table(data.get("model", {}))
    parameters = case_parameters(data, base)
    initial = _validated(InitialSection, data.get("initial", {}), "[initial]")
    law_table = dict(data.get("law", {}))
    if "file" in law_table:
        _read_tabulated(law_table, base or Path.cwd())
    defaults = {"omega_0": parameters.omega_0, "omega_f": parameters.omega_f}
    law = law_from_table(law_table, defaults)
    simulation = _validated(SimulationOptions, data.get("simulation", {}), "[simulation]")
    requirements = requirements_from_table(data.get("requirements"), parameters)
    return PhysicsCase(
        name=meta.name,
        model=model,
        parameters=parameters,
        sources=parameter_sources(data.get("parameters", {})),
        initial=initial,
        law=law,
        simulation=simulation,
        requirements=requirements,
    )


def parse_value(text: str) -> Any:
    """A ``--set`` value as TOML (number, bool, array, string); bare words stay strings."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _plain_key_section(key: str, law_name: str) -> str:
    law_class = LAWS.get(law_name)
    if law_class is not None and key in {f.name for f in law_fields(law_class)}:
        return "law"
    if key in WebParameters.model_fields:
        return "parameters"
    if key in SimulationOptions.model_fields:
        return "simulation"
    raise InputError(
        f"--set {key}",
        "not a parameter of the law, the web or the simulation",
        "use a dotted key such as parameters.web_mass or law.torque_max",
    )


def apply_overrides(
    data: Mapping[str, Any], law_name: str | None = None, settings: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """A copy of a parsed case with ``--law`` and ``--set KEY=VALUE`` applied.

    A different ``law_name`` keeps only the wrapper tables of the case's law.  Keys are dotted
    paths (``law.delay.delay``) or plain names looked up in the law, then the parameters, then
    the simulation options.
    """
    out = copy.deepcopy(dict(data))
    if law_name is not None:
        old = out.get("law", {})
        if old.get("name", "none") != law_name:
            old = {k: v for k, v in old.items() if isinstance(v, Mapping)}
        out["law"] = {**old, "name": law_name}
    current_law = out.get("law", {}).get("name", "none")
    for key, value in (settings or {}).items():
        path = key.split(".") if "." in key else [_plain_key_section(key, current_law), key]
        if path[0] not in SECTIONS:
            raise InputError(f"--set {key}", f"unknown section {path[0]!r}", f"use {SECTIONS}")
        node = out
        for part in path[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise InputError(f"--set {key}", f"{part!r} is not a table")
        node[path[-1]] = value
    return out
