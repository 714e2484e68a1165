"""The front door for case files: :func:`load_case` reads any case (a path or parsed data) and
dispatches on its ``[case] kind`` to the loader of that kind.

Kinds: "ocp" (generic OCP, :mod:`workbench.ocp.casefile`), "web-ocp" and "spool-ocp"
(:mod:`.ocp_case`), "physics" (:mod:`.cases`) and "fe" (:mod:`.fe.case`).  Files written before
``kind`` existed are recognised by their sections (:func:`case_kind`).  Every kind loads to an
object with ``name``, ``kind`` and ``summary(outcome)``, plus ``solve`` (:class:`OCPCase`) or
``run`` (:class:`SimulationCase`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from workbench.errors import InputError
from workbench.ocp.casefile import benchmark_case
from workbench.tomlfile import read_toml

from .cases import apply_overrides, physics_case
from .fe.case import fe_case, overridden_fe_data
from .ocp_case import web_ocp_case

KINDS = ("ocp", "web-ocp", "spool-ocp", "physics", "fe")
#: The kinds solved by the web pipeline's relatives (the spin-web OCPs).
WEB_OCP_KINDS = ("web-ocp", "spool-ocp")
#: The optimal-control kinds (their cases have ``solve``).
OCP_KINDS = ("ocp", *WEB_OCP_KINDS)
#: The kinds that take ``--law`` and ``--set`` overrides.
SIMULATION_KINDS = ("physics", "fe")


@runtime_checkable
class Case(Protocol):
    """What every loaded case offers."""

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> str: ...

    def summary(self, outcome: Any) -> dict[str, Any]:
        """The case's own figures of a solution or simulation result."""
        ...


@runtime_checkable
class OCPCase(Case, Protocol):
    """An optimal-control case: ``solve(options, progress=None, previous=None)``."""

    def solve(self, options: Any, progress: Any = None, previous: Any = None) -> Any: ...


@runtime_checkable
class SimulationCase(Case, Protocol):
    """A simulation case: ``run()``."""

    def run(self) -> Any: ...


def case_kind(data: Mapping[str, Any]) -> str:
    """The ``[case] kind`` of parsed case data, or the kind its sections say (older files)."""
    declared = data.get("case", {}).get("kind")
    if declared is not None:
        if declared not in KINDS:
            raise InputError(
                "[case].kind", f"unknown case kind {declared!r}", f"use one of {', '.join(KINDS)}"
            )
        return declared
    if "ocp" in data:
        spool = data.get("model", {}).get("kind") == "spool-coiled"
        return "spool-ocp" if spool else "web-ocp"
    if "phase" in data:
        return "ocp"
    if "fe" in data:
        return "fe"
    return "physics"


def _without_kind(data: Mapping[str, Any]) -> dict[str, Any]:
    """The data with ``[case] kind`` taken out (the kind loaders do not know the key)."""
    out = dict(data)
    if "case" in out:
        meta = {k: v for k, v in out["case"].items() if k != "kind"}
        if meta or "name" not in out:
            out["case"] = meta
        else:
            del out["case"]  # a generic OCP case names itself at the top level
    return out


def _web_ocp(kind: str) -> Callable[[dict, str, Path | None], Any]:
    def load(data: dict, source: str, base: Path | None) -> Any:
        model = data.get("model", {}).get("kind", "hub-coiled")
        wanted = "spool-coiled" if kind == "spool-ocp" else "hub-coiled"
        if model != wanted:
            raise InputError(
                f"{source}: [model].kind",
                f"is {model!r}, but a {kind} case is {wanted}",
                f'set [model] kind = "{wanted}" or [case] kind to match',
            )
        return web_ocp_case(data, source, base)

    return load


LOADERS: dict[str, Callable[[dict, str, Path | None], Any]] = {
    "ocp": lambda data, source, base: benchmark_case(data, source),
    "web-ocp": _web_ocp("web-ocp"),
    "spool-ocp": _web_ocp("spool-ocp"),
    "physics": lambda data, source, base: physics_case(data, base),
    "fe": lambda data, source, base: fe_case(data, base),
}


def case_data(
    case: str | Path | Mapping[str, Any],
    law_name: str | None = None,
    settings: Mapping[str, Any] | None = None,
    as_fe: bool = False,
) -> dict[str, Any]:
    """A case file's (or parsed case's) data with ``--law`` and ``--set`` applied; ``as_fe``
    makes a physics case an FE case with the default ``[fe]`` table (``workbench fe``)."""
    data = dict(case) if isinstance(case, Mapping) else read_toml(case)
    kind = case_kind(data)
    if as_fe and kind == "physics":
        kind = "fe"
        if "kind" in data.get("case", {}):
            data["case"] = {**data["case"], "kind": kind}
    elif as_fe and kind != "fe":
        raise InputError("[case].kind", f"a {kind} case has no FE model", "give an FE case")
    if kind == "fe" and (as_fe or law_name is not None or settings):
        return overridden_fe_data(data, law_name, settings)
    if law_name is None and not settings:
        return data
    if kind not in SIMULATION_KINDS:
        raise InputError(
            "--law/--set", f"a {kind} case takes no overrides", "edit the case file instead"
        )
    return apply_overrides(data, law_name, settings)


def refuse_file_references(data: Mapping[str, Any], source: str) -> None:
    """InputError when the case names a file on this machine (a tabulated law's ``[law] file``,
    ``[model] calibrate_from_fe``): for cases that come from the dashboard, where no user input
    may name a server-side path."""
    references = [
        ("model", "calibrate_from_fe", "calibrate the case on the command line"),
        ("law", "file", "give the table as times = [...] and torques = [...]"),
    ]
    for section, key, fix in references:
        table = data.get(section)
        if isinstance(table, Mapping) and key in table:
            raise InputError(
                f"{source}: [{section}].{key}",
                "a case given to the dashboard cannot name a file on the server",
                fix,
            )


def load_case(
    case: str | Path | Mapping[str, Any],
    source: str | None = None,
    base: Path | None = None,
    law_name: str | None = None,
    settings: Mapping[str, Any] | None = None,
    kinds: tuple[str, ...] = KINDS,
    files: bool = True,
) -> Case:
    """Load a case file (or parsed case data) of one of ``kinds``, overrides applied.

    ``source`` names the case in messages (default: the path, or "case"); relative paths in
    the case (a torque table, ``calibrate_from_fe``) resolve against ``base`` (default: the
    folder of the file, or of the file ``source`` names, else the working directory);
    ``files=False`` refuses a case that names a file (:func:`refuse_file_references`).
    """
    if not isinstance(case, Mapping):
        source = source or str(case)
        base = base or Path(case).parent
    elif base is None and source is not None and Path(source).is_file():
        base = Path(source).parent
    source = source or "case"
    data = case_data(case, law_name, settings)
    if not files:
        refuse_file_references(data, source)
    kind = case_kind(data)
    if kind not in kinds:
        raise InputError(
            f"{source}: [case].kind", f"is {kind!r} here", f"give a {' or '.join(kinds)} case"
        )
    return LOADERS[kind](_without_kind(data), source, base)
