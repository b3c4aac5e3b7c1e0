"""Alembic environment. The URL comes from the Alembic config (set by `safespeed migrate` from
SAFESPEED_DATABASE_URL) or, run as plain `alembic`, from the settings; the tests hand in a connection."""

from __future__ import annotations

from alembic import context

from safespeed.all_models import metadata
from safespeed.db import make_engine

config = context.config


def _run(connection) -> None:
    context.configure(connection=connection, target_metadata=metadata, render_as_batch=True, compare_type=True)
    with context.begin_transaction():
        context.run_migrations()


def run_migrations_online() -> None:
    connection = config.attributes.get("connection")
    if connection is not None:
        _run(connection)
        return
    url = config.get_main_option("sqlalchemy.url")
    if not url:
        from safespeed.settings import Settings

        url = Settings().database_url
    engine = make_engine(url)
    try:
        with engine.connect() as connection:
            _run(connection)
    finally:
        engine.dispose()


if context.is_offline_mode():
    raise SystemExit("offline (--sql) migrations are not supported; run against a database")
run_migrations_online()
