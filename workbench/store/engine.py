"""Engines for the store: URL choice, SQLite settings (WAL, immediate write locks), migrations.

The URL is the ``--db`` value, else ``$WORKBENCH_DB``, else ``sqlite:///workbench.db``.  A bare
path (``runs.db``) means an SQLite file.  SQLite connections run in WAL mode with a busy timeout
and take the write lock at ``BEGIN`` (``BEGIN IMMEDIATE``), so concurrent writers queue instead of
failing on a lock upgrade; ``synchronous=FULL`` makes each committed run survive a power cut.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Engine, create_engine, event, text
from sqlalchemy.engine import make_url
from sqlalchemy.exc import ArgumentError, DBAPIError, NoSuchModuleError

from workbench.errors import InputError, StoreError

DEFAULT_URL = "sqlite:///workbench.db"
ENVIRONMENT = "WORKBENCH_DB"
MIGRATIONS = Path(__file__).resolve().parent / "migrations"
SQLITE_BUSY_MS = 60_000
#: PostgreSQL advisory lock id that serialises concurrent schema upgrades.
MIGRATION_LOCK = 7_246_013
#: Execution option marking a read-only connection (SQLite then begins without the write lock).
READ_ONLY = "workbench_read_only"
#: What the drivers say when the disk is full (a system failure, not bad input).
DISK_FULL = ("disk is full", "no space left", "could not extend file", "disk full")


def resolve_url(url: str | None = None) -> str:
    """The store URL: the argument, else ``$WORKBENCH_DB``, else the default SQLite file."""
    url = url or os.environ.get(ENVIRONMENT) or DEFAULT_URL
    return url if "://" in url else f"sqlite:///{url}"


def _sqlite_settings(engine: Engine) -> None:
    @event.listens_for(engine, "connect")
    def _on_connect(dbapi_connection, _record):
        dbapi_connection.isolation_level = None  # we issue BEGIN ourselves
        cursor = dbapi_connection.cursor()
        cursor.execute(f"PRAGMA busy_timeout = {SQLITE_BUSY_MS}")
        cursor.execute("PRAGMA journal_mode = WAL")
        cursor.execute("PRAGMA synchronous = FULL")
        cursor.execute("PRAGMA foreign_keys = ON")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _on_begin(connection):
        reading = connection.get_execution_options().get(READ_ONLY, False)
        connection.exec_driver_sql("BEGIN" if reading else "BEGIN IMMEDIATE")


def _alembic_config(connection) -> Config:
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS))
    config.attributes["connection"] = connection
    return config


def head_revision() -> str:
    return ScriptDirectory.from_config(_alembic_config(None)).get_current_head()


def migrate(engine: Engine) -> None:
    """Upgrade the schema to the newest migration (no-op when current)."""
    head = head_revision()
    with engine.connect().execution_options(**{READ_ONLY: True}) as connection:
        if MigrationContext.configure(connection).get_current_revision() == head:
            return
    with engine.begin() as connection:
        if engine.dialect.name == "postgresql":
            connection.execute(text(f"SELECT pg_advisory_xact_lock({MIGRATION_LOCK})"))
        command.upgrade(_alembic_config(connection), "head")


def connect_engine(url: str | None = None) -> Engine:
    """An engine for ``url`` with the schema migrated; InputError when it cannot be used."""
    url = resolve_url(url)
    where = f"--db {make_url_text(url)}"
    try:
        parsed = make_url(url)
        if parsed.get_backend_name() == "sqlite" and parsed.database not in (None, "", ":memory:"):
            folder = Path(parsed.database).expanduser().resolve().parent
            if not folder.is_dir():
                raise InputError(where, f"folder {folder} does not exist", "create it first")
        engine = create_engine(parsed, pool_pre_ping=parsed.get_backend_name() != "sqlite")
    except (ArgumentError, NoSuchModuleError, ValueError) as error:
        if isinstance(error, InputError):
            raise
        raise InputError(
            where, f"not a usable database URL ({error})", "use sqlite:///FILE or postgresql://..."
        ) from None
    if engine.dialect.name == "sqlite":
        _sqlite_settings(engine)
    try:
        migrate(engine)
    except DBAPIError as error:
        engine.dispose()
        text = first_line(error.orig)
        if any(marker in text.lower() for marker in DISK_FULL):
            raise StoreError(where, f"disk full ({text})", "free disk space") from None
        raise InputError(
            where,
            f"cannot open the database ({first_line(error.orig)})",
            "check the URL, that the server runs and the credentials",
        ) from None
    return engine


def make_url_text(url: str) -> str:
    """The URL with any password hidden (for messages)."""
    try:
        return make_url(url).render_as_string(hide_password=True)
    except ArgumentError:
        return url


#: ``scheme://user:PASSWORD@host``: the password part of a URL.
_PASSWORD = re.compile(r"([A-Za-z][A-Za-z0-9+.-]*://[^:/@\s]*:)([^@\s]+)(@)")


def mask_passwords(value: Any) -> Any:
    """``value`` (text or JSON data) with the password of every URL in it shown as ``***``."""
    if isinstance(value, str):
        return _PASSWORD.sub(r"\1***\3", value)
    if isinstance(value, dict):
        return {key: mask_passwords(item) for key, item in value.items()}
    if isinstance(value, list):
        return [mask_passwords(item) for item in value]
    return value


def first_line(error: BaseException | None) -> str:
    return (str(error).strip().splitlines() or [type(error).__name__])[0]
