"""The kinds of job and their modules (imported lazily: the FE kernel and CasADi load slowly).

Each module ``workbench.jobs.<kind>`` exposes ``run(case, source, options, progress)`` returning a
:class:`~workbench.store.RunRecord`; it may also expose ``execute`` (the same, returning the record
and the in-memory objects behind it), ``load(case, source)`` (validate the case,
raising InputError; the batch runner checks sweep points with it before submitting) and
``normalise(case, source)`` (make the case dict self-contained, e.g. read a torque table file).
A module whose ``execute`` reads stored runs sets ``READS_STORE = True`` and gets the store URL
as ``store_url=``, never as an option (a URL may carry a password; options are keyed and stored).
Options that may name a file on this machine are listed in its ``FILE_OPTIONS``; with
``files=False`` (the dashboard) such an option given as a path is refused.

The case and the options are run, keyed and stored as :func:`workbench.numbers.case_json` makes
them: a NaN is an InputError, ±inf stays "inf"/"-inf"; nothing is dropped before validation.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from types import ModuleType
from typing import Any

from workbench.errors import InputError, crash_line
from workbench.numbers import case_json
from workbench.store import RUN_KINDS, RunRecord, software_version

from .common import case_folder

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
        return case_json(dict(case), source), source
    from workbench.tomlfile import read_toml

    return case_json(read_toml(case), str(case)), str(case)


def job_inputs(
    kind: str, case: str | Path | Mapping[str, Any], source: str = "case", files: bool = True
) -> tuple[dict, str]:
    """The case as the self-contained JSON dict that is run, keyed and stored, and its source
    (an FE case named by ``[model] calibrate_from_fe`` is read into it).

    ``files=False`` (the dashboard) refuses a case that names a file on this machine (a torque
    table): no user input names a server-side path."""
    data, source = _read_case(case, source)
    if not files:
        from workbench.spinweb.case import refuse_file_references

        refuse_file_references(data, source)
    from workbench.spinweb.cases import inline_calibration

    data = inline_calibration(data, case_folder(source))
    normalise = getattr(job_module(kind), "normalise", None)
    return (normalise(data, source) if normalise else data), source


def refuse_file_options(module: ModuleType, options: Mapping[str, Any], kind: str) -> None:
    """InputError for an option of ``FILE_OPTIONS`` given as a path (``files=False``)."""
    for name in getattr(module, "FILE_OPTIONS", ()):
        if isinstance(options.get(name), str):
            raise InputError(
                f"{kind} options.{name}",
                "names a file on the server",
                "give the case itself as a JSON object",
            )


def job_options(options: Mapping[str, Any] | None, kind: str) -> dict:
    """Options as the JSON object that is run, keyed and stored (:func:`case_json`)."""
    return case_json(dict(options or {}), f"{kind} options")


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
    a crash, with a one-line message), never as exceptions.  ``extra`` goes to
    :func:`execute_job` (``store_url``, ``files``) and the job's ``execute`` (e.g.
    ``previous=`` for a solve warm start)."""
    return execute_job(kind, case, options, progress, source, **extra)[0]


def execute_job(
    kind: str,
    case: str | Path | Mapping[str, Any],
    options: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
    source: str = "case",
    store_url: str | None = None,
    files: bool = True,
    **extra: Any,
) -> tuple[RunRecord, dict[str, Any]]:
    """:func:`run_job` plus the in-memory objects the job made (for figures and warm starts).

    ``store_url`` is the store a job that reads stored runs opens (``READS_STORE``); ``files``
    as for :func:`job_inputs`."""
    options = dict(options or {})
    data: dict = dict(case) if isinstance(case, Mapping) else {}
    start = time.perf_counter()
    try:
        options = job_options(options, kind)
        data, source = job_inputs(kind, case, source, files)
        module = job_module(kind)
        if not files:
            refuse_file_options(module, options, kind)
        if getattr(module, "READS_STORE", False):
            extra["store_url"] = store_url
        if hasattr(module, "execute"):
            record, objects = module.execute(data, source, options, progress, **extra)
        else:
            record, objects = module.run(data, source, options, progress), {}
    except InputError as error:
        return failed_record(kind, data, options, "invalid", str(error)), {}
    except Exception as error:  # a crash is a result with a status, not a traceback
        return failed_record(kind, data, options, "error", crash_line(error)), {}
    record.timings.setdefault("total", time.perf_counter() - start)
    record.software_version = record.software_version or software_version()
    return record, objects
