"""Tables of the results store (SQLAlchemy 2 declarative models).

``cases`` holds each validated case once, by the hash of its canonical JSON; ``runs`` one row per
run (kind, status, message, options, timings, payload, software version, created, parent run for
warm starts and fits, run key); ``metrics`` the scalar figures of a run, one row each, so they can
be filtered and compared in SQL; ``trajectories`` one Parquet blob per named DataFrame (see
``benchmarks/bench_batch.py`` for the blob-versus-rows measurement behind that choice).
The schema is created and upgraded by the Alembic migrations in ``migrations/versions``.
"""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import JSON, DateTime, Float, ForeignKey, Integer, LargeBinary, String, Text
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column


class Base(DeclarativeBase):
    pass


class CaseRow(Base):
    __tablename__ = "cases"

    hash: Mapped[str] = mapped_column(String(64), primary_key=True)
    name: Mapped[str] = mapped_column(String(200))
    definition: Mapped[dict] = mapped_column(JSON)


class RunRow(Base):
    __tablename__ = "runs"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    key: Mapped[str] = mapped_column(String(64), index=True)
    kind: Mapped[str] = mapped_column(String(20), index=True)
    status: Mapped[str] = mapped_column(String(40), index=True)
    message: Mapped[str] = mapped_column(Text)
    case_name: Mapped[str] = mapped_column(String(200), index=True)
    case_hash: Mapped[str] = mapped_column(ForeignKey("cases.hash"))
    options: Mapped[dict] = mapped_column(JSON)
    payload: Mapped[dict] = mapped_column(JSON)
    timings: Mapped[dict] = mapped_column(JSON)
    software_version: Mapped[str] = mapped_column(String(40))
    created: Mapped[datetime] = mapped_column(DateTime(timezone=True), index=True)
    parent: Mapped[str | None] = mapped_column(ForeignKey("runs.id"), nullable=True)


class MetricRow(Base):
    __tablename__ = "metrics"

    run_id: Mapped[str] = mapped_column(ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(100), primary_key=True)
    value: Mapped[float | None] = mapped_column(Float, nullable=True)


class TrajectoryRow(Base):
    __tablename__ = "trajectories"

    run_id: Mapped[str] = mapped_column(ForeignKey("runs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(100), primary_key=True)
    rows: Mapped[int] = mapped_column(Integer)
    data: Mapped[bytes] = mapped_column(LargeBinary)
    format: Mapped[str] = mapped_column(String(20), default="parquet")


__all__ = ["Base", "CaseRow", "MetricRow", "RunRow", "TrajectoryRow"]
