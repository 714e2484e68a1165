"""Laws by name: :func:`make_law` builds a validated law, :func:`wrap_law` adds wrappers."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from workbench.errors import InputError

from .base import FeedbackLaw, as_number
from .laws import ConstantTorque, NoTorque, TabulatedTorque
from .wrappers import Delay, RateLimit, Saturation

#: Laws by case-file name; domain packages add theirs with :func:`register_law`.
LAWS: dict[str, type[FeedbackLaw]] = {
    cls.name: cls for cls in (NoTorque, ConstantTorque, TabulatedTorque)
}


def register_law(cls: type[FeedbackLaw]) -> type[FeedbackLaw]:
    """Class decorator: make ``cls`` reachable by its ``name`` in :data:`LAWS`."""
    LAWS[cls.name] = cls
    return cls


#: Wrapper table names and the keys each accepts (case files: ``[law.saturation]`` etc.).
WRAPPERS: dict[str, type[FeedbackLaw]] = {cls.name: cls for cls in (Saturation, RateLimit, Delay)}


def law_fields(cls: type[FeedbackLaw]) -> list[dataclasses.Field]:
    """The parameter fields of a law or wrapper class (without the wrapped ``law``)."""
    return [f for f in dataclasses.fields(cls) if f.name != "law"]


def _required(field: dataclasses.Field) -> bool:
    return field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING


def _convert(cls: type[FeedbackLaw], params: Mapping[str, Any], where: str) -> dict[str, Any]:
    fields = {f.name: f for f in law_fields(cls)}
    unknown = sorted(set(params) - set(fields))
    if unknown:
        known = ", ".join(fields) or "no parameters"
        raise InputError(
            f"{where}.{unknown[0]}", f"unknown parameter of law {cls.name!r}", f"use {known}"
        )
    missing = [name for name, f in fields.items() if _required(f) and name not in params]
    if missing:
        raise InputError(
            f"{where}.{missing[0]}",
            f"law {cls.name!r} needs {', '.join(missing)}",
            f"set {missing[0]} = <number>",
        )
    values: dict[str, Any] = {}
    for name, value in params.items():
        if isinstance(value, list | tuple):
            values[name] = tuple(as_number(f"{where}.{name}", item) for item in value)
        else:
            values[name] = as_number(f"{where}.{name}", value)
    return values


def make_law(name: str, **params: Any) -> FeedbackLaw:
    """The law ``name`` (see :data:`LAWS`) with numeric ``params``; InputError on bad input."""
    try:
        cls = LAWS[name]
    except KeyError:
        known = ", ".join(LAWS)
        raise InputError("law.name", f"unknown law {name!r}", f"use one of {known}") from None
    return cls(**_convert(cls, params, "law"))


def wrap_law(law: FeedbackLaw, wrappers: Mapping[str, Mapping[str, Any]]) -> FeedbackLaw:
    """Wrap ``law`` by the wrapper tables given, inner to outer: delay, saturation, rate_limit.

    The controller acts on a delayed measurement, its command is clipped to the actuator range,
    and the actuator slews towards it no faster than ``max_rate``.
    """
    unknown = sorted(set(wrappers) - set(WRAPPERS))
    if unknown:
        raise InputError(
            f"law.{unknown[0]}", "unknown wrapper", f"use one of {', '.join(WRAPPERS)}"
        )
    for key in ("delay", "saturation", "rate_limit"):
        if key in wrappers:
            cls = WRAPPERS[key]
            law = cls(law, **_convert(cls, wrappers[key], f"law.{key}"))
    return law


def law_from_table(
    table: Mapping[str, Any], defaults: Mapping[str, Any] | None = None
) -> FeedbackLaw:
    """A law from a ``[law]`` table: ``name``, its parameters and optional wrapper sub-tables.

    Parameters the table leaves out are taken from ``defaults`` where the law has such a field
    (e.g. ``omega_0`` and ``omega_f`` from the case parameters).
    """
    name = table.get("name", "none")
    if not isinstance(name, str):
        raise InputError("law.name", f"expected a law name, got {name!r}")
    wrappers = {k: v for k, v in table.items() if isinstance(v, Mapping)}
    params = {k: v for k, v in table.items() if k != "name" and k not in wrappers}
    cls = LAWS.get(name)
    if cls is not None and defaults:
        for field in law_fields(cls):
            if field.name not in params and field.name in defaults:
                params[field.name] = defaults[field.name]
    return wrap_law(make_law(name, **params), wrappers)


def innermost(law: FeedbackLaw) -> FeedbackLaw:
    """The base law under all wrappers."""
    while hasattr(law, "law"):
        law = law.law
    return law
