"""Durable results: runs, cases, metrics and trajectories (SQLAlchemy)."""

from .record import RUN_KINDS, RunRecord

__all__ = ["RUN_KINDS", "RunRecord"]
