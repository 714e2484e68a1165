"""Alembic migrations of the store schema, run programmatically by :func:`open_store`."""
