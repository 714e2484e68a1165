"""Reading runs for the pages: the recent ones for pickers, whole records (cached) for plots."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence

import pandas as pd

from .store_access import get_store, store_url

PICKER_LIMIT = 50
_CACHE: OrderedDict[tuple, object] = OrderedDict()
_CACHE_SIZE = 32


def recent_runs(chosen: Sequence[str] = (), kinds: Sequence[str] | None = None) -> pd.DataFrame:
    """The chosen runs plus the newest ``PICKER_LIMIT`` runs (of ``kinds``), for a dropdown."""
    store = get_store()
    frames = [store.query(run_ids=list(chosen), metrics=False)] if chosen else []
    for kind in kinds or [None]:
        frames.append(store.query(kind=kind, limit=PICKER_LIMIT, metrics=False))
    frame = pd.concat(frames, ignore_index=True) if len(frames) > 1 else frames[0]
    return frame.drop_duplicates("run_id")


def load_record(run_id: str):
    """The stored run (records never change once stored, so they are cached by id)."""
    key = (store_url(), run_id)
    if key not in _CACHE:
        _CACHE[key] = get_store().load(run_id)
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(key)
    return _CACHE[key]


def load_records(run_ids: Sequence[str]) -> list:
    return [load_record(run_id) for run_id in run_ids]
