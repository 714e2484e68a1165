"""The kinds of job and their modules (imported lazily: the FE kernel and CasADi load slowly).

Each module ``workbench.jobs.<kind>`` exposes ``run(case, source, options, progress)`` returning a
:class:`~workbench.store.RunRecord`; it may also expose ``execute`` (the same, returning the record
and the in-memory objects behind it), ``load(case, source)`` (validate the case,
raising InputError; the batch runner checks sweep points with it before submitting) and
``normalise(case, source)`` (make the case dict self-contained, e.g. read a torque table file).
"""

from __future__ import annotations

import importlib
import time
import traceback
from collections.abc import Callable, Mapping
from pathlib import Path
from types import ModuleType
from typing import Any

from workbench.errors import InputError
from workbench.store import RUN_KINDS, RunRecord, software_version
from workbench.store.keys import json_safe

#: Every kind the store knows maps to its job module.
JOB_MODULES = {kind: f"workbench.jobs.{kind}" for kind in RUN_KINDS}
JOB_KINDS = tuple(JOB_MODULES)

Progress = Callable[[float, str], None]


def job_module(kind: str) -> ModuleType:
    if kind not in JOB_MODULES:
        raise InputError("kind", f"unknown job kind {kind!r}", f"use one of {', '.join(JOB_KINDS)}")
    try:
        return importlib.import_module(JOB_MODULES[kind])
    except ModuleNotFoundError as error:
        if error.name != JOB_MODULES[kind]:
            raise
        raise InputError(
            "kind", f"the {kind} job is not available yet", "update the workbench"
        ) from None


def _read_case(case: str | Path | Mapping[str, Any], source: str) -> tuple[dict, str]:
    if isinstance(case, Mapping):
        return json_safe(dict(case)), source
    from workbench.tomlfile import read_toml

    return json_safe(read_toml(case)), str(case)


def job_inputs(
    kind: str, case: str | Path | Mapping[str, Any], source: str = "case"
) -> tuple[dict, str]:
    """The case as the self-contained JSON dict that is run, keyed and stored, and its source."""
    data, source = _read_case(case, source)
    normalise = getattr(job_module(kind), "normalise", None)
    return (normalise(data, source) if normalise else data), source


def load_job(kind: str, case: dict, source: str = "case") -> None:
    """Validate a case for ``kind`` without running it (InputError naming the field)."""
    load = getattr(job_module(kind), "load", None)
    if load is not None:
        load(case, source)


def failed_record(kind: str, case: dict, options: dict, status: str, message: str) -> RunRecord:
    """A run that did not produce a result (bad input, crash, time limit): status and message."""
    name = str(case.get("case", {}).get("name", "") or case.get("name", "")) if case else ""
    return RunRecord(
        kind=kind,
        case_name=name,
        case=case,
        options=options,
        status=status,
        message=message,
        software_version=software_version(),
    )


def run_job(
    kind: str,
    case: str | Path | Mapping[str, Any],
    options: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
    source: str = "case",
    **extra: Any,
) -> RunRecord:
    """Run one job; failures come back as records (status "invalid" for bad input, "error" for
    a crash, with a one-line message), never as exceptions.  ``extra`` goes to the job's
    ``execute`` (e.g. ``previous=`` for a solve warm start)."""
    return execute_job(kind, case, options, progress, source, **extra)[0]


def execute_job(
    kind: str,
    case: str | Path | Mapping[str, Any],
    options: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
    source: str = "case",
    **extra: Any,
) -> tuple[RunRecord, dict[str, Any]]:
    """:func:`run_job` plus the in-memory objects the job made (for figures and warm starts)."""
    options = json_safe(dict(options or {}))
    data: dict = case if isinstance(case, Mapping) else {}
    start = time.perf_counter()
    try:
        data, source = job_inputs(kind, case, source)
        module = job_module(kind)
        if hasattr(module, "execute"):
            record, objects = module.execute(data, source, options, progress, **extra)
        else:
            record, objects = module.run(data, source, options, progress), {}
    except InputError as error:
        return failed_record(kind, data, options, "invalid", str(error)), {}
    except Exception as error:  # a crash is a result with a status, not a traceback
        where = traceback.extract_tb(error.__traceback__)[-1]
        text = f"{type(error).__name__}: {error} (at {Path(where.filename).name}:{where.lineno})"
        return failed_record(kind, data, options, "error", text.splitlines()[0]), {}
    record.timings.setdefault("total", time.perf_counter() - start)
    record.software_version = record.software_version or software_version()
    return record, objects
