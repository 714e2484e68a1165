"""Design requirements of a deployment and their verdicts on any trajectory.

The thesis (§4.1, §5) asks of a deployment law: keep the hub above ω_min and never reverse it,
bring it to ω_f, leave the arms straight (α = α̇ = 0 at t_f, Eq. 3.43's straight regime) without
the residual oscillation of paper 2, and keep 0 ≤ M ≤ M_max (optionally |dM/dt| ≤ Ṁ_max and
M ω ≤ P_max, Eq. 3.5).  The ``[requirements]`` table of a web or spool case states the limits;
what it leaves out defaults from the case's own OCP data (ω_min, ω_f, M_max, t_f).

:func:`evaluate` judges one :class:`Trajectory` (an event simulation, an FE run, an OCP solution)
over [t₀, t_f] and returns, for each requirement, the value, the limit, the margin (positive
inside the limit, in the value's unit) and pass or fail.  A requirement whose quantity the
trajectory does not carry (the FE history has no arm angle) is listed as not measured.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from workbench.errors import InputError
from workbench.results import Verdict

from .parameters import WebParameters, web_parameters_from_table
from .spool_locked import deployment_time

#: A margin counts as met down to this share of the limit's scale: the accuracy of the LGL
#: solutions (mesh tolerance 1e-6) and of the simulations.
RESOLUTION = 1e-6


#: Every requirement :func:`evaluate` can judge, in report order (the last three are optional:
#: the torque-rate and power bounds where given, "deployed" on spool runs).
REQUIREMENT_NAMES = (
    "reaches_final_time",
    "omega_min",
    "hub_reversal",
    "final_omega",
    "final_angle",
    "final_angle_rate",
    "residual_oscillation",
    "torque_min",
    "torque_max",
    "torque_rate",
    "power",
    "deployed",
)


class RequirementsSection(BaseModel):
    """The ``[requirements]`` table; ``None`` takes the case's own value (see module doc)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    omega_min: float | None = Field(None, ge=0, description="ω ≥ ω_min throughout [rad/s]")
    omega_f: float | None = Field(None, gt=0, description="target final rate ω_f [rad/s]")
    final_omega_tolerance: float = Field(0.01, gt=0, description="|ω(t_f) − ω_f| / ω_f bound [-]")
    final_angle_tolerance: float = Field(0.01, gt=0, description="|α(t_f)| bound [rad]")
    final_angle_rate_tolerance: float = Field(0.001, gt=0, description="|α̇(t_f)| bound [rad/s]")
    residual_window: float = Field(0.2, gt=0, le=1, description="share of the run at its end [-]")
    residual_amplitude: float = Field(0.01, gt=0, description="max |α| over the window [rad]")
    torque_max: float | None = Field(None, gt=0, description="M ≤ M_max [N m]")
    torque_rate_max: float | None = Field(None, gt=0, description="|dM/dt| ≤ Ṁ_max [N m/s]")
    power_max: float | None = Field(None, gt=0, description="M ω ≤ P_max [W]")
    final_time: float | None = Field(None, gt=0, description="t_f of the judged run [s]")


@dataclass(frozen=True)
class Requirements:
    """The resolved limits (every default filled in)."""

    omega_min: float
    omega_f: float
    final_omega_tolerance: float
    final_angle_tolerance: float
    final_angle_rate_tolerance: float
    residual_window: float
    residual_amplitude: float
    torque_max: float
    final_time: float
    torque_rate_max: float | None = None
    power_max: float | None = None

    def to_dict(self) -> dict[str, float | None]:
        return dataclasses.asdict(self)

    def tightened(self, share: float) -> Requirements:
        """The limits moved inwards by ``share`` of each (a design's safety back-off)."""
        keep = 1.0 - share

        def inner(value: float | None) -> float | None:
            return None if value is None else value * keep

        return Requirements(
            omega_min=self.omega_min + share * max(self.omega_min, 1e-3 * self.omega_f),
            omega_f=self.omega_f,
            final_omega_tolerance=self.final_omega_tolerance * keep,
            final_angle_tolerance=self.final_angle_tolerance * keep,
            final_angle_rate_tolerance=self.final_angle_rate_tolerance * keep,
            residual_window=self.residual_window,
            residual_amplitude=self.residual_amplitude * keep,
            torque_max=self.torque_max * keep,
            final_time=self.final_time,
            torque_rate_max=inner(self.torque_rate_max),
            power_max=inner(self.power_max),
        )

    def moved_past(self, verdicts: Verdicts, factor: float = 2.0) -> Requirements:
        """These limits moved inwards by ``factor`` × the miss of each requirement that
        ``verdicts`` fails (a design confirmed by simulation that missed by the collocation
        error aims that much further inside next time); a tolerance keeps at least a tenth of
        itself."""
        changes: dict[str, float] = {}
        for item in verdicts.failing:
            field_name = LIMIT_FIELDS.get(item.name)
            if field_name is None or not np.isfinite(item.margin):
                continue
            value, step = getattr(self, field_name), factor * abs(item.margin)
            if item.name == "omega_min":
                changes[field_name] = value + step
            else:
                changes[field_name] = max(value - step, 0.1 * value)
        return dataclasses.replace(self, **changes)


#: The limit each requirement's margin is measured against (the ones a design can move).
LIMIT_FIELDS = {
    "omega_min": "omega_min",
    "final_omega": "final_omega_tolerance",
    "final_angle": "final_angle_tolerance",
    "final_angle_rate": "final_angle_rate_tolerance",
    "residual_oscillation": "residual_amplitude",
    "torque_max": "torque_max",
    "torque_rate": "torque_rate_max",
    "power": "power_max",
}


def resolve(section: RequirementsSection | None, parameters: WebParameters) -> Requirements:
    """Fill the table's blanks from the case: ω_min, ω_f, M_max (torque_bound), t_f."""
    section = section or RequirementsSection()
    given = section.model_dump()
    defaults = {
        "omega_min": parameters.omega_min,
        "omega_f": parameters.omega_f,
        "torque_max": parameters.torque_bound,
        "final_time": parameters.final_time,
    }
    values = {key: given[key] if given[key] is not None else defaults.get(key) for key in given}
    return Requirements(**values)


def requirements_from_table(
    table: Mapping[str, Any] | None, parameters: WebParameters
) -> Requirements:
    """The ``[requirements]`` table of a case file, validated and resolved."""
    from .cases import _validated

    return resolve(_validated(RequirementsSection, table or {}, "[requirements]"), parameters)


def case_requirements(case: Mapping[str, Any]) -> Requirements:
    """The requirements of a parsed case (web OCP, spool, physics or FE case file); their
    defaults (ω_min, ω_f, M_max, t_f) do not depend on a(L), b(L), so a case calibrated from
    an FE mesh (``calibrate_from_fe``) is judged by the same requirements."""
    pattern = case.get("model", {}).get("pattern", "star")
    parameters = web_parameters_from_table(case.get("parameters", {}), pattern=pattern)
    return requirements_from_table(case.get("requirements"), parameters)


@dataclass
class Trajectory:
    """What a verdict needs: t, ω, the arm angle and rate (None where unmeasured), M."""

    t: np.ndarray
    omega: np.ndarray
    torque: np.ndarray
    angle: np.ndarray | None = None
    angle_rate: np.ndarray | None = None
    source: str = "simulation"
    #: When spool arms were fully out (inf: never); None where not judged (hub-coiled, FE).
    deployed_at: float | None = None

    def __post_init__(self) -> None:
        order = np.argsort(np.asarray(self.t, float), kind="stable")
        t = np.asarray(self.t, float)[order]
        keep = np.concatenate([[True], np.diff(t) > 0])

        def sorted_(values):
            return None if values is None else np.asarray(values, float)[order][keep]

        self.t = t[keep]
        self.omega, self.torque = sorted_(self.omega), sorted_(self.torque)
        self.angle, self.angle_rate = sorted_(self.angle), sorted_(self.angle_rate)
        if self.t.size < 2:
            raise InputError("trajectory", "needs at least two samples to be judged")


def trajectory_of_simulation(run) -> Trajectory:
    """A :class:`~workbench.sim.result.SimulationResult` (hub-coiled α or spool φ, with the
    time the spool arms were fully out)."""
    spool = "phi" in run.states
    angle = "phi" if spool else "alpha"
    return Trajectory(
        run.t,
        run.omega,
        run.torque,
        run.states[angle],
        run.states[f"{angle}_dot"],
        "simulation",
        deployment_time(run) if spool else None,
    )


def trajectory_of_reference(reference) -> Trajectory:
    """A :class:`~workbench.spinweb.design.reference.ReferenceTrajectory` (e.g. the optimum)."""
    angle = "alpha" if "alpha" in reference.states else "phi"
    states = reference.states
    return Trajectory(
        reference.t,
        states["omega"],
        reference.torque,
        states[angle],
        states[f"{angle}_dot"],
        reference.source,
    )


def trajectory_of_fe(history: pd.DataFrame) -> Trajectory:
    """An FE run's history (columns t, omega, torque; the FE history has no arm angle)."""
    return Trajectory(history["t"], history["omega"], history["torque"], source="fe")


@dataclass(frozen=True)
class RequirementVerdict:
    """One requirement judged: ``margin`` > 0 inside the limit; ``measured`` False: no data."""

    name: str
    description: str
    unit: str
    value: float
    limit: float
    margin: float
    passed: bool
    measured: bool = True

    def to_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "limit": self.limit,
            "margin": self.margin,
            "pass": self.passed,
            "measured": self.measured,
            "unit": self.unit,
            "description": self.description,
        }


@dataclass
class Verdicts:
    """Every requirement's verdict on one trajectory; passes only if every measured one does."""

    items: list[RequirementVerdict]
    source: str
    requirements: Requirements
    unmeasured: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(item.passed for item in self.items if item.measured)

    @property
    def status(self) -> Verdict:
        return "pass" if self.passed else "fail"

    @property
    def success(self) -> bool:
        return self.passed

    @property
    def failing(self) -> list[RequirementVerdict]:
        return [item for item in self.items if item.measured and not item.passed]

    def __getitem__(self, name: str) -> RequirementVerdict:
        for item in self.items:
            if item.name == name:
                return item
        known = ", ".join(item.name for item in self.items)
        raise KeyError(f"no requirement {name!r}; known: {known}")

    @property
    def message(self) -> str:
        """One line: pass, or the failing requirements with their margins."""
        if self.passed:
            text = f"all {sum(i.measured for i in self.items)} requirements met"
        else:
            text = "fails " + "; ".join(
                f"{item.name} (value {item.value:.6g} {item.unit}, limit {item.limit:.6g}, "
                f"margin {item.margin:.3g})"
                for item in self.failing
            )
        if self.unmeasured:
            text += f" (not measured on the {self.source}: {', '.join(self.unmeasured)})"
        return text

    def summary(self) -> dict[str, dict[str, Any]]:
        """Requirement name -> value, limit, margin, pass (what ``--json`` prints)."""
        return {item.name: item.to_dict() for item in self.items}

    def margins(self) -> dict[str, float]:
        """``margin_<name>`` -> margin, one column per requirement (NaN where unmeasured)."""
        return {f"margin_{item.name}": item.margin for item in self.items}

    def to_dataframe(self) -> pd.DataFrame:
        rows = [{"requirement": item.name, **item.to_dict()} for item in self.items]
        return pd.DataFrame(rows)


class Judged:
    """A result whose status and success are those of its verdicts (``judged``, default the
    ``verdicts`` attribute): "pass" exactly when every measured requirement holds."""

    @property
    def judged(self) -> Verdicts:
        return self.verdicts

    @property
    def status(self) -> Verdict:
        return self.judged.status

    @property
    def passed(self) -> bool:
        return self.judged.passed

    @property
    def success(self) -> bool:
        return self.judged.passed


def _judge(
    name: str,
    description: str,
    unit: str,
    value: float,
    limit: float,
    upper: bool,
    scale: float | None = None,
) -> RequirementVerdict:
    """``value ≤ limit`` (``upper``) or ``value ≥ limit``, met down to RESOLUTION × scale
    (``scale`` 0: strictly inside)."""
    margin = (limit - value) if upper else (value - limit)
    scale = abs(limit) if scale is None else scale
    slack = RESOLUTION * scale
    passed = bool(np.isfinite(margin) and (margin >= -slack if scale > 0 else margin > 0))
    return RequirementVerdict(name, description, unit, float(value), float(limit), margin, passed)


def _unmeasured(name: str, description: str, unit: str, limit: float) -> RequirementVerdict:
    nan = float("nan")
    return RequirementVerdict(name, description, unit, nan, float(limit), nan, False, False)


def _angle_verdicts(
    traj: Trajectory, req: Requirements, t: np.ndarray, inside: np.ndarray, reached: bool
) -> list[RequirementVerdict]:
    """Arms straight at t_f (|α|, |α̇|) and the residual oscillation over the final window."""
    specs = [
        ("final_angle", "arms straight at t_f: |α(t_f)|", "rad", req.final_angle_tolerance),
        (
            "final_angle_rate",
            "arms at rest at t_f: |α̇(t_f)|",
            "rad/s",
            req.final_angle_rate_tolerance,
        ),
        (
            "residual_oscillation",
            f"max |α| over the last {100 * req.residual_window:g} % of the run",
            "rad",
            req.residual_amplitude,
        ),
    ]
    if traj.angle is None or traj.angle_rate is None:
        return [_unmeasured(*spec) for spec in specs]
    tf = min(req.final_time, float(t[-1]))
    final_angle = abs(float(np.interp(tf, t, traj.angle))) if reached else math.inf
    final_rate = abs(float(np.interp(tf, t, traj.angle_rate))) if reached else math.inf
    window = t >= req.final_time - req.residual_window * (req.final_time - float(t[0]))
    window &= inside
    amplitude = float(np.max(np.abs(traj.angle[window]))) if window.any() and reached else math.inf
    values = (final_angle, final_rate, amplitude)
    return [
        _judge(*spec[:3], value, spec[3], True) for spec, value in zip(specs, values, strict=True)
    ]


def evaluate(traj: Trajectory, req: Requirements) -> Verdicts:
    """Judge ``traj`` over [t₀, t_f] against ``req`` (module doc: the requirements)."""
    t = traj.t
    inside = t <= req.final_time * (1 + 1e-12)
    reached = bool(t[-1] >= req.final_time * (1 - 1e-9))
    omega, torque = traj.omega[inside], traj.torque[inside]
    omega_low = float(np.min(omega))
    omega_end = float(np.interp(req.final_time, t, traj.omega)) if reached else math.nan
    final_error = abs(omega_end - req.omega_f) / req.omega_f if reached else math.inf
    items = [
        _judge(
            "reaches_final_time",
            "the run reaches t_f",
            "s",
            float(t[-1]),
            req.final_time,
            False,
        ),
        _judge("omega_min", "ω ≥ ω_min throughout", "rad/s", omega_low, req.omega_min, False),
        _judge(
            "hub_reversal",
            "the hub never reverses: min ω > 0",
            "rad/s",
            omega_low,
            0.0,
            False,
            scale=0.0,
        ),
        _judge(
            "final_omega",
            "|ω(t_f) − ω_f| / ω_f",
            "1",
            final_error,
            req.final_omega_tolerance,
            True,
        ),
        *_angle_verdicts(traj, req, t, inside, reached),
        _judge(
            "torque_min",
            "M ≥ 0 throughout",
            "N m",
            float(np.min(torque)),
            0.0,
            False,
            scale=req.torque_max,
        ),
        _judge(
            "torque_max", "M ≤ M_max throughout", "N m", float(np.max(torque)), req.torque_max, True
        ),
    ]
    if req.torque_rate_max is not None:
        dt = np.diff(t[inside])
        rate = float(np.max(np.abs(np.diff(torque) / dt))) if dt.size else 0.0
        items.append(
            _judge("torque_rate", "|dM/dt| ≤ Ṁ_max", "N m/s", rate, req.torque_rate_max, True)
        )
    if req.power_max is not None:
        power = float(np.max(torque * omega))
        items.append(_judge("power", "M ω ≤ P_max", "W", power, req.power_max, True))
    if traj.deployed_at is not None:
        text, at = "spool arms fully out by t_f", traj.deployed_at
        items.append(_judge("deployed", text, "s", at, req.final_time, True))
    unmeasured = [item.name for item in items if not item.measured]
    return Verdicts(items, traj.source, req, unmeasured)
