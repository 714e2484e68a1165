"""The results store: ``save`` a :class:`RunRecord`, ``load`` it back, ``query`` runs as a table.

Every ``save`` is one transaction (case, run, metrics, trajectories): a run interrupted at any
point leaves nothing behind, and a failing write (full disk, lost server) leaves what was stored
before untouched and raises :class:`StoreError` with one readable line.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Sequence
from datetime import UTC, datetime

import pandas as pd
from sqlalchemy import Engine, exists, func, select
from sqlalchemy.dialects.postgresql import insert as postgresql_insert
from sqlalchemy.dialects.sqlite import insert as sqlite_insert
from sqlalchemy.exc import DBAPIError

from workbench.errors import InputError, StoreError

from .engine import (
    DISK_FULL,
    READ_ONLY,
    connect_engine,
    first_line,
    make_url_text,
    mask_passwords,
)
from .frames import FORMAT, frame_to_parquet, parquet_to_frame
from .keys import content_hash, json_safe, run_key, software_version
from .record import RUN_KINDS, RunRecord
from .schema import CaseRow, MetricRow, RunRow, TrajectoryRow

#: Statuses of runs that did not finish (worker lost, time limit, crash): a rerun recomputes them.
UNFINISHED = ("error", "timeout")
QUERY_COLUMNS = ("run_id", "kind", "status", "case_name", "created", "message", "parent", "key")
#: A run's law: the payload's (fits, designs), else the options' (runs given a law), else "".
LAW = func.coalesce(RunRow.payload["law"].as_string(), RunRow.options["law"].as_string(), "")
#: A run's verdict: the payload's "pass"/"fail" (judged runs), else its status.
VERDICT = func.coalesce(RunRow.payload["verdict"].as_string(), RunRow.status)
#: Sort keys by name, each a tuple of SQL expressions; "label" sorts by the parts of a run's
#: label the database holds (case, law, kind; not the edited values, which live in the case).
ORDER_COLUMNS = {
    "created": (RunRow.created,),
    "kind": (RunRow.kind,),
    "status": (RunRow.status,),
    "case_name": (RunRow.case_name,),
    "run_id": (RunRow.id,),
    "law": (LAW,),
    "verdict": (VERDICT,),
    "label": (RunRow.case_name, LAW, RunRow.kind),
}
#: Exact-value filters of ``query`` and ``count`` by keyword.
FILTER_COLUMNS = {
    "kind": RunRow.kind,
    "status": RunRow.status,
    "case": RunRow.case_name,
    "law": LAW,
    "verdict": VERDICT,
}


def _write_error(error: DBAPIError, url: str) -> StoreError:
    text = first_line(error.orig)
    where = f"store {url}"
    if any(marker in text.lower() for marker in DISK_FULL):
        return StoreError(where, f"disk full ({text}); the run was not stored", "free disk space")
    return StoreError(where, f"cannot write ({text}); the run was not stored", "check the database")


class Store:
    """Runs in one database (see :func:`open_store`)."""

    def __init__(self, engine: Engine):
        self.engine = engine
        self.url = make_url_text(engine.url.render_as_string(hide_password=False))

    def _reading(self):
        return self.engine.connect().execution_options(**{READ_ONLY: True})

    def _insert(self, table):
        dialect = self.engine.dialect.name
        if dialect == "postgresql":
            return postgresql_insert(table).on_conflict_do_nothing()
        if dialect == "sqlite":
            return sqlite_insert(table).on_conflict_do_nothing()
        raise StoreError(f"store {self.url}", f"dialect {dialect} is not supported")

    def _rows(self, record: RunRecord, encoded: dict[str, tuple[int, bytes]] | None = None) -> dict:
        """The table rows of one record (run id, key and created time chosen here); ``encoded``
        holds trajectories already encoded elsewhere (name -> (rows, Parquet bytes))."""
        if record.kind not in RUN_KINDS:
            raise InputError("record.kind", f"unknown kind {record.kind!r}", f"use {RUN_KINDS}")
        version_text = record.software_version or software_version()
        key = record.key or run_key(record.kind, record.case, record.options, version_text)
        run_id = uuid.uuid4().hex
        case = json_safe(record.case)
        case_hash = content_hash(case)
        run = {
            "id": run_id,
            "key": key,
            "kind": record.kind,
            "status": record.status,
            "message": mask_passwords(record.message),
            "case_name": record.case_name,
            "case_hash": case_hash,
            "options": mask_passwords(json_safe(record.options)),
            "payload": json_safe(record.payload),
            "timings": json_safe(record.timings),
            "software_version": version_text,
            "created": datetime.now(UTC),
            "parent": record.parent,
        }
        return {
            "case": {"hash": case_hash, "name": record.case_name, "definition": case},
            "run": run,
            "metrics": [
                {"run_id": run_id, "name": name, "value": _finite_or_none(value)}
                for name, value in record.metrics.items()
            ],
            "trajectories": [
                {"run_id": run_id, "name": name, "rows": rows, "format": FORMAT, "data": data}
                for name, (rows, data) in {**encode_frames(record), **(encoded or {})}.items()
            ],
        }

    def save(self, record: RunRecord) -> str:
        """Store ``record`` in one transaction; fills and returns its run id (and key, created)."""
        return self.save_many([record])[0]

    def save_many(self, records: list[RunRecord], encoded: list[dict] | None = None) -> list[str]:
        """Store several records in one transaction (all or none); their run ids in order.

        ``encoded[i]`` may carry record i's trajectories already encoded by
        :func:`encode_frames` (the batch workers do that, so the client only writes)."""
        encoded = encoded or [None] * len(records)
        rows = [self._rows(record, extra) for record, extra in zip(records, encoded, strict=True)]
        if not rows:
            return []
        try:
            with self.engine.begin() as connection:
                for row in rows:
                    connection.execute(self._insert(CaseRow.__table__), row["case"])
                    connection.execute(RunRow.__table__.insert(), row["run"])
                    if row["metrics"]:
                        connection.execute(MetricRow.__table__.insert(), row["metrics"])
                    if row["trajectories"]:
                        connection.execute(TrajectoryRow.__table__.insert(), row["trajectories"])
        except DBAPIError as error:
            raise _write_error(error, self.url) from None
        for record, row in zip(records, rows, strict=True):
            run = row["run"]
            record.run_id, record.key, record.created = run["id"], run["key"], run["created"]
            record.software_version = run["software_version"]
        return [row["run"]["id"] for row in rows]

    def resolve(self, run_id: str) -> str:
        """The full run id of ``run_id`` or of a unique prefix of one; InputError otherwise."""
        with self._reading() as connection:
            ids = connection.scalars(
                select(RunRow.id).where(RunRow.id.startswith(run_id, autoescape=True)).limit(2)
            ).all()
        if len(ids) == 1 and len(run_id) >= 4 or run_id in ids:
            return run_id if run_id in ids else ids[0]
        problem = "no such run" if not ids else "matches several runs"
        raise InputError(f"run {run_id}", problem, "give a run id from `workbench runs`")

    def load(self, run_id: str) -> RunRecord:
        """The stored run with its trajectories as DataFrames; InputError if unknown."""
        run_id = self.resolve(run_id)
        with self._reading() as connection:
            run = connection.execute(select(RunRow.__table__).where(RunRow.id == run_id)).one()
            case = connection.scalar(
                select(CaseRow.definition).where(CaseRow.hash == run.case_hash)
            )
            metrics = connection.execute(
                select(MetricRow.name, MetricRow.value).where(MetricRow.run_id == run_id)
            ).all()
            frames = connection.execute(
                select(TrajectoryRow.name, TrajectoryRow.data).where(TrajectoryRow.run_id == run_id)
            ).all()
        return RunRecord(
            kind=run.kind,
            case_name=run.case_name,
            case=case,
            options=mask_passwords(run.options),
            status=run.status,
            message=mask_passwords(run.message),
            metrics={name: math.nan if value is None else value for name, value in metrics},
            payload=run.payload,
            trajectories={name: parquet_to_frame(data) for name, data in frames},
            timings=run.timings,
            parent=run.parent,
            run_id=run.id,
            key=run.key,
            created=_utc(run.created),
            software_version=run.software_version,
        )

    @staticmethod
    def _filtered(statement, filters: dict[str, str | None], run_ids=None):
        """``statement`` restricted to the runs whose ``FILTER_COLUMNS`` equal ``filters``'
        values (None: any) and, where given, to ``run_ids``."""
        for name, value in filters.items():
            if value is not None:
                statement = statement.where(FILTER_COLUMNS[name] == value)
        if run_ids is not None:
            statement = statement.where(RunRow.id.in_(list(run_ids)))
        return statement

    def query(
        self,
        kind: str | None = None,
        status: str | None = None,
        case: str | None = None,
        run_ids: Sequence[str] | None = None,
        limit: int | None = None,
        offset: int = 0,
        order_by: str = "created",
        descending: bool = True,
        metrics: bool = True,
        law: str | None = None,
        verdict: str | None = None,
    ) -> pd.DataFrame:
        """One row per run (``QUERY_COLUMNS``) plus one column per metric of the returned runs
        (``metrics=False``: the run columns only, one indexed query, for pickers and lists),
        filtered by exact values (``FILTER_COLUMNS``) and sorted by ``ORDER_COLUMNS[order_by]``."""
        if order_by not in ORDER_COLUMNS:
            raise InputError(
                "order_by", f"unknown column {order_by!r}", f"use {list(ORDER_COLUMNS)}"
            )
        order = [c.desc() if descending else c.asc() for c in ORDER_COLUMNS[order_by]]
        filters = {"kind": kind, "status": status, "case": case, "law": law, "verdict": verdict}
        statement = self._filtered(
            select(
                RunRow.id.label("run_id"), RunRow.kind, RunRow.status, RunRow.case_name,
                RunRow.created, RunRow.message, RunRow.parent, RunRow.key,
            ),
            filters, run_ids,
        )  # fmt: skip
        statement = statement.order_by(*order, RunRow.id)
        statement = statement.offset(offset).limit(limit)
        with self._reading() as connection:
            runs = connection.execute(statement).all()
            ids = [row.run_id for row in runs] if metrics else []
            metrics = []
            for start in range(0, len(ids), 500):
                metrics += connection.execute(
                    select(MetricRow.run_id, MetricRow.name, MetricRow.value).where(
                        MetricRow.run_id.in_(ids[start : start + 500])
                    )
                ).all()
        frame = pd.DataFrame([tuple(row) for row in runs], columns=list(QUERY_COLUMNS))
        frame["message"] = frame["message"].map(mask_passwords)
        frame["created"] = pd.to_datetime(frame["created"].map(_utc), utc=True)
        if metrics:
            table = pd.DataFrame(metrics, columns=["run_id", "name", "value"])
            wide = table.pivot(index="run_id", columns="name", values="value").astype(float)
            frame = frame.join(wide, on="run_id")
        return frame

    def count(
        self,
        kind: str | None = None,
        status: str | None = None,
        case: str | None = None,
        law: str | None = None,
        verdict: str | None = None,
    ) -> int:
        """How many runs pass the filters of :meth:`query`."""
        filters = {"kind": kind, "status": status, "case": case, "law": law, "verdict": verdict}
        statement = self._filtered(select(func.count()).select_from(RunRow), filters)
        with self._reading() as connection:
            return int(connection.scalar(statement))

    def run_details(self, run_ids: Sequence[str]) -> pd.DataFrame:
        """Per run of ``run_ids``: its case hash, law (``LAW``; "" for none),
        verdict and verdicts (the payload's; None where absent), read from the JSON columns
        without loading the records (labels and the runs table of the dashboard)."""
        statement = select(
            RunRow.id.label("run_id"), RunRow.case_hash, LAW,
            RunRow.payload["verdict"].as_string(), RunRow.payload["verdicts"],
        ).where(RunRow.id.in_(list(run_ids)))  # fmt: skip
        with self._reading() as connection:
            rows = connection.execute(statement).all()
        columns = ["run_id", "case_hash", "law", "verdict", "verdicts"]
        return pd.DataFrame([tuple(row) for row in rows], columns=columns)

    def case_definitions(self, hashes: Sequence[str]) -> dict[str, dict]:
        """Stored case definitions by hash."""
        statement = select(CaseRow.hash, CaseRow.definition).where(CaseRow.hash.in_(list(hashes)))
        with self._reading() as connection:
            return dict(connection.execute(statement).all())

    def save_case(self, name: str, definition: dict) -> str:
        """Store a case definition under ``name`` without running it; its hash."""
        case = json_safe(definition)
        case_hash = content_hash(case)
        row = {"hash": case_hash, "name": name, "definition": case}
        try:
            with self.engine.begin() as connection:
                connection.execute(self._insert(CaseRow.__table__), row)
        except DBAPIError as error:
            raise _write_error(error, self.url) from None
        return case_hash

    def saved_cases(self) -> list[tuple[str, str]]:
        """(hash, name) of the stored cases that no run uses yet (saved by :meth:`save_case`)."""
        used = exists().where(RunRow.case_hash == CaseRow.hash)
        statement = select(CaseRow.hash, CaseRow.name).where(~used).order_by(CaseRow.name)
        with self._reading() as connection:
            return [tuple(row) for row in connection.execute(statement).all()]

    def find_key(self, key: str) -> str | None:
        """The newest finished run (status not in ``UNFINISHED``) with this key, or None."""
        statement = (
            select(RunRow.id)
            .where(RunRow.key == key, RunRow.status.not_in(UNFINISHED))
            .order_by(RunRow.created.desc())
            .limit(1)
        )
        with self._reading() as connection:
            return connection.scalar(statement)

    def close(self) -> None:
        self.engine.dispose()


def encode_frames(record: RunRecord) -> dict[str, tuple[int, bytes]]:
    """The record's trajectories as (rows, Parquet bytes) by name."""
    return {
        name: (len(frame), frame_to_parquet(frame)) for name, frame in record.trajectories.items()
    }


def _finite_or_none(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _utc(value):
    if isinstance(value, datetime) and value.tzinfo is None:
        return value.replace(tzinfo=UTC)
    return value


def open_store(url: str | None = None) -> Store:
    """The store at ``url`` (None: ``$WORKBENCH_DB``, else ``sqlite:///workbench.db``), migrated."""
    return Store(connect_engine(url))
