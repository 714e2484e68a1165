"""The dashboard's one door to the results store (``workbench.store.open_store``).

The URL is fixed once when the app is built (``--db`` / ``$WORKBENCH_DB`` / the default file);
callbacks share one store object, background jobs (other processes) open their own.
"""

from __future__ import annotations

import os
from functools import lru_cache

_URL: dict[str, str | None] = {"url": None}


def configure(url: str | None) -> None:
    """Use the store at ``url`` (None: ``$WORKBENCH_DB``, else the default file)."""
    _URL["url"] = url or os.environ.get("WORKBENCH_DB")
    get_store.cache_clear()


def store_url() -> str | None:
    return _URL["url"]


@lru_cache(maxsize=1)
def get_store():
    """The shared store of this process."""
    from workbench.store import open_store

    return open_store(_URL["url"])


def fresh_store():
    """A new store connection (for a background job running in another process)."""
    from workbench.store import open_store

    return open_store(_URL["url"])
