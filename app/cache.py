"""The dashboard's disk cache: background-job results and figures too costly to rebuild.

It lives in a private folder (mode 0700): by default a new one made for this server process
(``tempfile.mkdtemp``), never a predictable shared path, since the cache holds pickles that the
server loads.  A given folder is created 0700 and must belong to this user.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

import diskcache

from workbench.errors import InputError

_CACHE: dict[str, diskcache.Cache] = {}
_FOLDER: dict[str, Path] = {}


def private_folder(directory: str | Path | None) -> Path:
    """``directory`` made private (0700, ours), or a new private temporary folder."""
    if directory is None:
        return Path(tempfile.mkdtemp(prefix="workbench-dash-"))
    folder = Path(directory)
    folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    info = folder.stat()
    if info.st_uid != os.getuid():
        raise InputError(f"cache folder {folder}", "belongs to another user", "give your own")
    if stat.S_IMODE(info.st_mode) & 0o077:
        folder.chmod(0o700)
    return folder


def configure(directory: str | Path | None) -> diskcache.Cache:
    """Open the cache in ``directory`` (None: a new private folder in the system's temp dir)."""
    folder = private_folder(directory)
    _FOLDER["folder"] = folder
    _CACHE["cache"] = diskcache.Cache(str(folder))
    return _CACHE["cache"]


def get_cache() -> diskcache.Cache:
    return _CACHE["cache"] if "cache" in _CACHE else configure(None)


def cache_folder() -> Path:
    """The cache's folder (the job queue keeps its worker slots there too)."""
    get_cache()
    return _FOLDER["folder"]
