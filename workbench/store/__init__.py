"""Durable results: runs, cases, metrics and trajectories (SQLAlchemy)."""

from .keys import run_key, software_version
from .record import RUN_KINDS, RunRecord, record_builder, to_record
from .store import UNFINISHED, Store, StoreError, open_store

__all__ = [
    "RUN_KINDS",
    "UNFINISHED",
    "RunRecord",
    "Store",
    "StoreError",
    "open_store",
    "record_builder",
    "run_key",
    "software_version",
    "to_record",
]
