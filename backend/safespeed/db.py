"""Database plumbing: one declarative Base for every domain, engines for SQLite and PostgreSQL,
the per-request session dependency, and the Alembic entry points."""

from __future__ import annotations

import datetime as dt
import logging
import uuid
from collections.abc import AsyncIterator
from pathlib import Path

import anyio.to_thread
from fastapi import Request
from sqlalchemy import DateTime, Engine, MetaData, create_engine, event
from sqlalchemy.engine import make_url
from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import DeclarativeBase, Session, sessionmaker
from sqlalchemy.types import TypeDecorator

from .reads import ReadSession
from .settings import Settings

# Stable constraint names so that Alembic migrations are the same on SQLite and PostgreSQL.
NAMING_CONVENTION = {
    "ix": "ix_%(column_0_label)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}


class Base(DeclarativeBase):
    metadata = MetaData(naming_convention=NAMING_CONVENTION)


class UTCDateTime(TypeDecorator):
    """Aware UTC datetimes on both backends (SQLite hands back naive ones)."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: dt.datetime | None, dialect) -> dt.datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime given to a UTC column")
        return value.astimezone(dt.timezone.utc)

    def process_result_value(self, value: dt.datetime | None, dialect) -> dt.datetime | None:
        if value is None:
            return None
        return value.replace(tzinfo=dt.timezone.utc) if value.tzinfo is None else value.astimezone(dt.timezone.utc)


def utcnow() -> dt.datetime:
    return dt.datetime.now(dt.timezone.utc)


def new_id() -> uuid.UUID:
    return uuid.uuid4()


def make_engine(
    database_url: str,
    pool_size: int = Settings.model_fields["database_pool_size"].default,
    max_overflow: int = Settings.model_fields["database_max_overflow"].default,
) -> Engine:
    url = make_url(database_url)
    if url.get_backend_name() == "sqlite":
        # The pool hands a connection to one thread at a time; requests run in a thread pool.
        engine = create_engine(url, connect_args={"timeout": 15, "check_same_thread": False})
        _use_real_sqlite_transactions(engine)
        return engine
    if url.drivername == "postgresql":
        url = url.set(drivername="postgresql+psycopg")
    # pool_size covers a worker's usual concurrency: connections beyond it (overflow)
    # are opened and closed per request, and each PostgreSQL connect forks a backend.
    return create_engine(
        url, pool_pre_ping=True, pool_size=pool_size, max_overflow=max_overflow, connect_args={"connect_timeout": 5}
    )


def _use_real_sqlite_transactions(engine: Engine) -> None:
    """pysqlite's own transaction handling breaks SAVEPOINT and defers BEGIN; take it over
    (the SQLAlchemy-documented recipe) and turn on foreign keys. BEGIN IMMEDIATE takes the write
    lock up front: SQLite has no row locks, and two deferred transactions that both read and then
    write would fail with "database is locked" instead of one waiting for the other."""

    @event.listens_for(engine, "connect")
    def _connect(dbapi_connection, _record) -> None:
        dbapi_connection.isolation_level = None
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA busy_timeout=15000")
        cursor.close()

    @event.listens_for(engine, "begin")
    def _begin(connection) -> None:
        connection.exec_driver_sql("BEGIN IMMEDIATE")


log = logging.getLogger("safespeed.db")


def close_session(session: Session) -> None:
    """Close (roll back) a request's session. By now the route has answered; a connection lost since its
    last query (a database restart, pg_terminate_backend, a proxy's timeout) must not turn that answer into
    a broken response, so the failure is logged and the connection dropped from the pool. An uncommitted
    transaction on a dead connection is rolled back by the server anyway."""
    try:
        session.close()
    except DBAPIError as exc:
        log.warning("database connection lost before the session closed: %s", exc.orig)
        session.invalidate()


def make_session_factory(engine: Engine) -> sessionmaker[Session]:
    return sessionmaker(bind=engine, expire_on_commit=False)


async def _close(session: Session) -> None:
    if not session.in_transaction():
        close_session(session)
    else:
        with anyio.CancelScope(shield=True):
            await anyio.to_thread.run_sync(close_session, session, limiter=anyio.CapacityLimiter(1))


async def get_db(request: Request) -> AsyncIterator[Session]:
    """FastAPI dependency: one session per request, closed (rolled back if uncommitted) at the end.
    async, so that making the session (no I/O: it connects on first use) costs no thread-pool hop.
    A session that holds no connection any more (its reads ended with a commit or rollback) closes
    without I/O, on the event loop. Otherwise closing talks to the database, so it runs in a thread,
    as FastAPI runs a sync dependency's exit: shielded from cancellation (the connection goes back
    to the pool even if the client left) and outside the pool's capacity limit (threads all waiting
    for a database connection must not keep the one that would return it from running)."""
    session = request.app.state.session_factory()
    try:
        yield session
    finally:
        await _close(session)


async def get_read_db(request: Request) -> AsyncIterator[ReadSession]:
    """FastAPI dependency of the read routes: an ORM session of the asynchronous read layer
    (safespeed/reads.py), closed at the end of the request without committing anything."""
    session = request.app.state.reads.session()
    try:
        yield session
    finally:
        await session.close()


def alembic_config(settings: Settings, connection=None):
    from alembic.config import Config

    config = Config()
    config.set_main_option("script_location", str(settings.migrations_dir))
    config.set_main_option("sqlalchemy.url", settings.database_url.replace("%", "%%"))
    config.attributes["settings"] = settings  # for migrations that need more than the URL (keys)
    if connection is not None:
        config.attributes["connection"] = connection
    return config


def migrate(settings: Settings, connection=None) -> None:
    """Bring the schema to the newest migration (what `safespeed migrate` and `serve` run)."""
    from alembic import command

    if not (settings.migrations_dir / "env.py").is_file():
        raise FileNotFoundError(
            f"no Alembic migrations in {settings.migrations_dir}; set SAFESPEED_MIGRATIONS_DIR to the repository's migrations/"
        )
    url = make_url(settings.database_url)
    if url.get_backend_name() == "sqlite" and url.database and url.database != ":memory:":
        Path(url.database).parent.mkdir(parents=True, exist_ok=True)
    command.upgrade(alembic_config(settings, connection), "head")
