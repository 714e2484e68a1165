"""Run keys: the hash of a run's validated inputs, options and software version."""

from __future__ import annotations

import hashlib
import json
import math
from importlib.metadata import PackageNotFoundError, version
from typing import Any

DISTRIBUTION = "spinweb-workbench"


def software_version() -> str:
    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        return "unknown"


def json_safe(value: Any) -> Any:
    """Plain JSON data: non-finite floats become None, tuples lists, numpy scalars Python ones."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, str | bytes):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def canonical_json(value: Any) -> str:
    return json.dumps(json_safe(value), sort_keys=True, separators=(",", ":"))


def content_hash(value: Any) -> str:
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()


def run_key(kind: str, case: dict, options: dict, version_text: str | None = None) -> str:
    """Same kind, case, options and software version → same key → the stored result is reused."""
    version_text = software_version() if version_text is None else version_text
    return content_hash(
        {"kind": kind, "case": case, "options": options, "software_version": version_text}
    )
