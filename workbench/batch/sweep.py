"""Sweep files (TOML, validated with pydantic) and the points they expand to.

Schema (unknown keys are errors)::

    name = "case1-omega"            # optional, default the file's stem
    command = "solve"               # solve | simulate | fit | robust | fe
    case = "../cases/web-case1.toml"  # the base case, relative to the sweep file
    combine = "product"             # how the [[axis]] entries combine: "product" or "zip"
    time_limit = 600.0              # per point [s]; a point over it is stored as "timeout"
    retries = 2                     # re-runs of a point whose worker was lost
    warm_start = true               # solve: start each point from its neighbour's solution
    [options]                       # job options, e.g. solver = "ipopt", tol = 1e-6

    [[axis]]                        # a list ...
    parameter = "parameters.omega_min"
    values = [0.1, 0.15, 0.2]
    [[axis]]                        # ... or a range: num points from start to stop inclusive,
    parameter = "parameters.omega_f"  # or start, start + step, ... up to stop
    start = 0.8
    stop = 1.0
    num = 3
    [[axis]]                        # a zip: its members move together inside the product
    zip = [{ parameter = "law.torque_max", values = [2000.0, 3000.0] },
           { parameter = "simulation.t_end", values = [60.0, 90.0] }]

A parameter is the dotted path of a value in the case file (``section.key``; a
``{ value = ..., source = ... }`` entry gets its ``value`` replaced).
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from workbench.errors import InputError, input_error_from
from workbench.jobs import job_inputs, job_module, load_job
from workbench.limits import MAX_SWEEP_POINTS
from workbench.numbers import case_json
from workbench.store import run_key
from workbench.tomlfile import read_toml

COMMANDS = ("solve", "simulate", "fit", "robust", "fe")
Scalar = float | int | str | bool


class Axis(BaseModel):
    """One parameter and its values: a list, or a range (start, stop and num or step)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    parameter: str = Field(min_length=1)
    values: list[Scalar] | None = Field(None, max_length=MAX_SWEEP_POINTS)
    start: float | None = None
    stop: float | None = None
    num: int | None = Field(None, le=MAX_SWEEP_POINTS)
    step: float | None = None

    @model_validator(mode="after")
    def _one_form(self) -> Axis:
        ranged = (self.start, self.stop, self.num, self.step) != (None, None, None, None)
        if (self.values is None) == (not ranged):
            raise ValueError(f"{self.parameter}: give either values = [...] or start/stop/num")
        if ranged and (
            self.start is None or self.stop is None or (self.num is None) == (self.step is None)
        ):
            raise ValueError(f"{self.parameter}: a range needs start, stop and one of num, step")
        if ranged and self.step and abs((self.stop - self.start) / self.step) >= MAX_SWEEP_POINTS:
            raise ValueError(
                f"{self.parameter}: the range has more than {MAX_SWEEP_POINTS} points "
                "(the limit of a sweep); use a larger step"
            )
        return self

    def expanded(self) -> list[Scalar]:
        if self.values is not None:
            return list(self.values)
        if self.num is not None:
            if self.num == 1:
                return [self.start]
            width = (self.stop - self.start) / (self.num - 1)
            return [self.start + i * width for i in range(max(self.num, 0))]
        if self.step == 0 or (self.stop - self.start) * self.step < 0:
            return []
        count = math.floor((self.stop - self.start) / self.step * (1 + 1e-12)) + 1
        return [self.start + i * self.step for i in range(count)]


class ZipAxis(BaseModel):
    """Parameters that move together (equal lengths)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    zip: list[Axis] = Field(min_length=1)


class SweepFile(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str = ""
    command: Literal["solve", "simulate", "fit", "robust", "fe"]
    case: str
    combine: Literal["product", "zip"] = "product"
    time_limit: float = Field(600.0, gt=0)
    retries: int = Field(2, ge=0)
    warm_start: bool = True
    options: dict[str, Any] = Field(default_factory=dict)
    axis: list[Axis | ZipAxis] = Field(min_length=1)


@dataclass(frozen=True)
class SweepPoint:
    """One point: its place on the axes, the parameter values, the case it runs and its key."""

    index: int
    coordinates: tuple[int, ...]
    values: dict[str, Scalar]
    case: dict
    key: str
    #: Index of the neighbouring point (one step back on the last axis) for warm starts.
    neighbour: int | None


@dataclass(frozen=True)
class Sweep:
    name: str
    command: str
    source: str
    options: dict
    time_limit: float
    retries: int
    warm_start: bool
    points: list[SweepPoint]

    @property
    def parameters(self) -> list[str]:
        return list(self.points[0].values) if self.points else []


def set_parameter(case: dict, parameter: str, value: Scalar) -> None:
    """Set the dotted ``parameter`` in ``case`` (in place); tables on the way are created."""
    *tables, name = parameter.split(".")
    node = case
    for part in tables:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise InputError(f"axis {parameter}", f"{part!r} is not a table of the case")
    if isinstance(node.get(name), dict) and "value" in node[name]:
        node[name] = {**node[name], "value": value}
    else:
        node[name] = value


def _has_parameter(case: dict, parameter: str) -> bool:
    node: Any = case
    for part in parameter.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def _axis_values(entry: Axis | ZipAxis, where: str) -> list[dict[str, Scalar]]:
    axes = entry.zip if isinstance(entry, ZipAxis) else [entry]
    columns = [axis.expanded() for axis in axes]
    for axis, values in zip(axes, columns, strict=True):
        if not values:
            raise InputError(f"{where}: axis {axis.parameter}", "the axis is empty", "give values")
    if len({len(values) for values in columns}) > 1:
        sizes = ", ".join(f"{a.parameter} {len(v)}" for a, v in zip(axes, columns, strict=True))
        raise InputError(f"{where}: zip", f"zipped axes differ in length ({sizes})", "match them")
    return [
        {axis.parameter: values[i] for axis, values in zip(axes, columns, strict=True)}
        for i in range(len(columns[0]))
    ]


def _validated_file(data: dict, where: str) -> SweepFile:
    try:
        return SweepFile(**data)
    except ValidationError as error:
        raise input_error_from(error, where, separator=": ") from None


def _check_parameters(command: str, base: dict, source: str, axes, where: str) -> None:
    """Every axis value applied alone to the base case must validate (catches unknown names)."""
    has_loader = hasattr(job_module(command), "load")
    for values in axes:
        for parameter in values[0]:
            if not has_loader and not _has_parameter(base, parameter):
                raise InputError(f"{where}: axis {parameter}", "not in the base case", "fix it")
        for row in values if has_loader else []:
            case = copy.deepcopy(base)
            for parameter, value in row.items():
                set_parameter(case, parameter, value)
            try:
                load_job(command, case, source)
            except InputError as error:
                names = ", ".join(row)
                raise InputError(
                    f"{where}: axis {names} = {list(row.values())}", str(error)
                ) from None


def load_sweep(path: str | Path) -> Sweep:
    """Read, validate and expand a sweep file; InputError naming the field on bad input."""
    path = Path(path)
    where = str(path)
    data = read_toml(path)
    spec = _validated_file(data, where)
    case_json(spec.options, f"{where}: options")  # NaN, nesting and text limits
    case_path = (path.parent / spec.case).resolve()
    if not case_path.is_file():
        raise InputError(f"{where}: case", f"{case_path} not found", "give a path relative to it")
    base, source = job_inputs(spec.command, case_path)
    axes = [_axis_values(entry, where) for entry in spec.axis]
    points = math.prod(len(values) for values in axes) if spec.combine == "product" else 0
    if points > MAX_SWEEP_POINTS:
        raise InputError(
            f"{where}: axis",
            f"the axes make {points} points, above the limit of {MAX_SWEEP_POINTS}",
            "sweep fewer values or split the sweep",
        )
    _check_parameters(spec.command, base, source, axes, where)
    if spec.combine == "zip":
        if len({len(values) for values in axes}) > 1:
            raise InputError(f"{where}: combine", "zip needs axes of equal length", "match them")
        grid = [(i,) for i in range(len(axes[0]))]
        rows = [_merge(values[i] for values in axes) for (i,) in grid]
    else:
        grid = list(itertools.product(*(range(len(values)) for values in axes)))
        rows = [_merge(values[i] for values, i in zip(axes, at, strict=True)) for at in grid]
    position = {at: k for k, at in enumerate(grid)}
    points = []
    for k, (at, row) in enumerate(zip(grid, rows, strict=True)):
        case = copy.deepcopy(base)
        for parameter, value in row.items():
            set_parameter(case, parameter, value)
        back = (*at[:-1], at[-1] - 1)
        neighbour = position.get(back) if at[-1] > 0 else None
        key = run_key(spec.command, case, spec.options)
        points.append(SweepPoint(k, at, row, case, key, neighbour))
    return Sweep(
        name=spec.name or path.stem,
        command=spec.command,
        source=source,
        options=dict(spec.options),
        time_limit=spec.time_limit,
        retries=spec.retries,
        warm_start=spec.warm_start,
        points=points,
    )


def _merge(parts) -> dict[str, Scalar]:
    out: dict[str, Scalar] = {}
    for part in parts:
        out.update(part)
    return out
