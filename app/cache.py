"""The dashboard's disk cache: background-job results and figures too costly to rebuild."""

from __future__ import annotations

import tempfile
from pathlib import Path

import diskcache

_CACHE: dict[str, diskcache.Cache] = {}


def configure(directory: str | Path | None) -> diskcache.Cache:
    """Open the cache in ``directory`` (None: a folder in the system's temp dir)."""
    folder = Path(directory or Path(tempfile.gettempdir()) / "workbench-dash-cache")
    _CACHE["cache"] = diskcache.Cache(str(folder))
    return _CACHE["cache"]


def get_cache() -> diskcache.Cache:
    return _CACHE["cache"] if "cache" in _CACHE else configure(None)
