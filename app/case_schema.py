"""What the schema says about each field of a case file: its unit, one-line help, symbol and
closed set of choices, read from the pydantic models the CLI's loaders validate with.

A field's description holds its unit in brackets ("ω_min, lowest rate [rad/s]"; "[-]" for a
number without unit) and may start with its symbol before a comma; :func:`field_doc` is the one
place that reads it.  A field of no schema (a free table: a law's parameters, a benchmark's
constants) is in "[case units]".  Closed sets come from ``Literal`` annotations and from the
registries (folding patterns, feedback laws, NLP backends, case kinds).
"""

from __future__ import annotations

import enum
import re
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, Field
from pydantic.fields import FieldInfo

from solvers import BACKENDS
from workbench.laws import LAWS
from workbench.ocp.casefile import CaseSpec, SolverSpec
from workbench.sim.options import SimulationOptions
from workbench.spinweb.case import KINDS
from workbench.spinweb.cases import CaseSection, InitialSection, ModelSection
from workbench.spinweb.fe.case import FESection
from workbench.spinweb.ocp import OCPSection
from workbench.spinweb.parameters import WebParameters
from workbench.spinweb.patterns import PATTERNS
from workbench.spinweb.requirements import RequirementsSection
from workbench.spinweb.spool_ocp import SpoolOCPSection

FREE_UNIT = "case units"
FREE_HELP = "a value of a free table of the case, in the case's own units"


class CaseTable(CaseSection):
    """The ``[case]`` table as a file writes it: :class:`CaseSection` plus its kind."""

    kind: Literal[KINDS] = Field("physics", description="which loader reads the case [-]")


_WEB = {"case": CaseTable, "model": ModelSection, "parameters": WebParameters}
_PHYSICS = {**_WEB, "initial": InitialSection, "simulation": SimulationOptions}
#: Case kind -> its sections' schemas (a benchmark OCP's file is one CaseSpec).
SECTIONS: dict[str, dict[str, type[BaseModel]]] = {
    "web-ocp": {
        **_WEB, "ocp": OCPSection, "solver": SolverSpec, "requirements": RequirementsSection
    },
    "spool-ocp": {
        **_WEB, "ocp": SpoolOCPSection, "solver": SolverSpec, "requirements": RequirementsSection
    },
    "physics": {**_PHYSICS, "requirements": RequirementsSection},
    "fe": {**_PHYSICS, "fe": FESection},
    "ocp": {"case": CaseTable, **CaseSpec.model_fields},
}  # fmt: skip
#: Fields whose values a registry names (by field name).
REGISTRIES = {"pattern": PATTERNS, "guess_law": LAWS, "solver": BACKENDS}


@dataclass(frozen=True)
class FieldDoc:
    """What the form and the labels show of a field."""

    unit: str  # "rad/s", "-" or "case units"
    help: str
    symbol: str  # "ω_min", else the field's name
    choices: tuple[str, ...] | None = None  # a closed set, else None


_UNIT = re.compile(r"\[([^\]]+)\]")
_SYMBOL = re.compile(r"^([^\s,]{1,12}), ")


def field_doc(name: str, info: FieldInfo | None) -> FieldDoc:
    """The unit, help, symbol and choices of the schema field ``name`` (None: a free table's)."""
    if info is None:
        return FieldDoc(FREE_UNIT, FREE_HELP, name)
    text = info.description or name.replace("_", " ")
    unit = _UNIT.search(text)
    symbol = _SYMBOL.match(text)
    return FieldDoc(
        unit.group(1) if unit else "-",
        text,
        symbol.group(1) if symbol else name,
        _choices(name, info.annotation),
    )


def _choices(name: str, annotation: Any) -> tuple[str, ...] | None:
    for kind in _alternatives(annotation):
        if typing.get_origin(kind) is Literal:
            return tuple(str(value) for value in typing.get_args(kind))
        if isinstance(kind, type) and issubclass(kind, enum.Enum):
            return tuple(str(member.value) for member in kind)
    return tuple(sorted(REGISTRIES[name])) if name in REGISTRIES else None


def _alternatives(annotation: Any) -> tuple[Any, ...]:
    """The members of a union (``X | None``), else the annotation itself."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return tuple(arg for arg in typing.get_args(annotation) if arg is not type(None))
    return (annotation,)


def _inner(annotation: Any, key: str) -> Any:
    """The annotation one step into ``annotation`` along the path part ``key``: a model's
    field, a list's item, a dict's value (None where the path leaves the schema)."""
    for kind in _alternatives(annotation):
        origin = typing.get_origin(kind)
        if isinstance(kind, type) and issubclass(kind, BaseModel):
            if key in kind.model_fields:
                return kind.model_fields[key]
        elif origin in (list, tuple) and key.isdigit():
            return typing.get_args(kind)[0]
        elif origin is dict:
            return typing.get_args(kind)[1]
    return None


def schema_field(kind: str, path: str) -> FieldInfo | None:
    """The schema field at a form path ("parameters/omega_min/value", "ocp/coil_off_mesh/nodes",
    "phase/0/states/x/lower") of a case of ``kind``; None for a free table's entry."""
    parts = path.split("/")
    if parts[-1] == "value" and len(parts) > 2:
        parts = parts[:-1]  # an inline table { value = ..., source = ... }
    sections = SECTIONS.get(kind, {})
    head = sections.get(parts[0])
    found: Any = head if isinstance(head, FieldInfo) else None
    current: Any = head.annotation if isinstance(head, FieldInfo) else head
    for part in parts[1:]:
        step = _inner(current, part) if current is not None else None
        found = step if isinstance(step, FieldInfo) else None
        current = step.annotation if isinstance(step, FieldInfo) else step
    return found


def doc_of(kind: str, path: str) -> FieldDoc:
    """:func:`field_doc` of the field at ``path`` of a case of ``kind``."""
    name = [part for part in path.split("/") if part != "value"][-1]
    return field_doc(name, schema_field(kind, path))
