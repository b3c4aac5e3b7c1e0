"""The request path's database reads. Two ways in:

- `first` / `execute`: statements built once by the domains' statement builders (SQLAlchemy Core),
  compiled once per backend, run without an ORM session (asyncpg for PostgreSQL, a thread pool of
  sqlite3 connections for SQLite), each its own snapshot: the polled routes' one round trip.
- `session()`: an ORM session on SQLAlchemy's asyncio extension for every other read route;
  `await session.run(read, *args)` runs the domain's read function on it, nothing committed.

On PostgreSQL a failed connection is dropped and the read retried once. Tests that roll back a
transaction of their own pass a session factory, and the same statements run through it. Why two
ways: docs/bench.md."""

from __future__ import annotations

import asyncio
import logging
import sqlite3
import threading
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import partial
from typing import Any, Concatenate, ParamSpec, TypeVar

import anyio
import anyio.to_thread
from sqlalchemy import Select, Update, bindparam, event
from sqlalchemy.engine import URL, Dialect, make_url
from sqlalchemy.exc import DBAPIError, OperationalError
from sqlalchemy.ext.asyncio import AsyncEngine, AsyncSession, create_async_engine
from sqlalchemy.orm import Session, sessionmaker

Processor = Callable[[Any], Any] | None
Statement = Select[*tuple[Any, ...]] | Update
P = ParamSpec("P")
T = TypeVar("T")
log = logging.getLogger("safespeed.db")


@dataclass(frozen=True, slots=True)
class _Compiled:
    sql: str
    names: tuple[str, ...]
    defaults: Mapping[str, Any]
    binds: tuple[Processor, ...]
    results: tuple[Processor, ...]

    def arguments(self, params: Mapping[str, Any]) -> list[Any]:
        values = []
        for name, process in zip(self.names, self.binds):
            value = params[name] if name in params else self.defaults[name]
            values.append(value if process is None or value is None else process(value))
        return values

    def row(self, raw: Sequence[Any]) -> tuple[Any, ...]:
        return tuple(
            value if process is None or value is None else process(value) for value, process in zip(raw, self.results)
        )


def param(name: str, type_: Any) -> Any:
    """A runtime parameter of a Query. Not `required` at compile time: queries are compiled once,
    before any value exists (every run passes it)."""
    return bindparam(name, type_=type_, required=False)


class Query:
    """A read (or a small write) built once; its runtime parameters are named bindparams."""

    def __init__(self, statement: Statement) -> None:
        self.statement = statement
        self.width = len(getattr(statement, "selected_columns", ()))
        """The number of columns of a row it reads."""
        self._compiled: dict[str, _Compiled] = {}

    def compiled(self, dialect: Dialect) -> _Compiled:
        found = self._compiled.get(dialect.name)
        if found is None:
            found = self._compiled[dialect.name] = _compile(self.statement, dialect)
        return found


def _compile(statement: Statement, dialect: Dialect) -> _Compiled:
    compiled = statement.compile(dialect=dialect, compile_kwargs={"render_postcompile": True})
    names = tuple(compiled.positiontup or ())
    # An expanded IN parameter (name_1_2) has the type of its original (name_1).
    binds = tuple(
        compiled.binds[name if name in compiled.binds else name.rsplit("_", 1)[0]].type._cached_bind_processor(dialect)
        for name in names
    )
    columns = getattr(statement, "selected_columns", ())
    results = tuple(column.type._cached_result_processor(dialect, None) for column in columns)
    return _Compiled(compiled.string, names, dict(compiled.params), binds, results)


class ReadSession:
    """A read route's ORM session: `run(read, *args)` is read(session, *args), awaited. As a context
    manager (`async with reads.session() as db`) it is closed at the end of the block."""

    async def __aenter__(self) -> ReadSession:
        return self

    async def __aexit__(self, *_exc: object) -> None:
        await self.close()

    async def run(self, read: Callable[Concatenate[Session, P], T], *args: P.args, **kwargs: P.kwargs) -> T:
        raise NotImplementedError

    async def close(self) -> None:
        raise NotImplementedError


class _AsyncReadSession(ReadSession):
    def __init__(self, session: AsyncSession) -> None:
        self._session = session

    async def run(self, read: Callable[Concatenate[Session, P], T], *args: P.args, **kwargs: P.kwargs) -> T:
        return await self._session.run_sync(read, *args, **kwargs)

    async def close(self) -> None:
        """By now the route has answered: a connection lost since its last query (a database restart, a
        proxy's timeout) must not break that answer, so the failure is logged and the connection dropped
        from the pool (the server rolls back a dead connection's transaction itself). Shielded: the
        connection goes back to the pool even if the client left meanwhile."""
        with anyio.CancelScope(shield=True):
            try:
                await self._session.close()
            except DBAPIError as exc:
                log.warning("database connection lost before the read session closed: %s", exc.orig)
                await self._session.invalidate()


class Reads:
    """Runs Query objects (`first` for one row or None, `execute` for a write in autocommit) and makes
    the ORM sessions of the read routes (`session`)."""

    async def first(self, query: Query, **params: Any) -> tuple[Any, ...] | None:
        raise NotImplementedError

    async def execute(self, query: Query, **params: Any) -> None:
        raise NotImplementedError

    def session(self) -> ReadSession:
        raise NotImplementedError

    async def close(self) -> None:
        return None


class _LoopEngine:
    """One event loop's AsyncEngine and the driver connections it has open (its pool's events keep them)."""

    def __init__(self, engine: AsyncEngine) -> None:
        self.engine = engine
        self._connections: dict[int, Any] = {}
        pool = engine.sync_engine.pool
        event.listen(pool, "connect", self._opened)
        event.listen(pool, "close", self._closed)
        event.listen(pool, "close_detached", self._closed_detached)

    def _opened(self, dbapi_connection: Any, _record: Any) -> None:
        self._connections[id(dbapi_connection)] = dbapi_connection.driver_connection

    def _closed(self, dbapi_connection: Any, _record: Any) -> None:
        self._connections.pop(id(dbapi_connection), None)

    def _closed_detached(self, dbapi_connection: Any) -> None:
        self._connections.pop(id(dbapi_connection), None)

    def end(self) -> None:
        """Without the engine's loop (closed, or another one): each driver connection ended at once
        (asyncpg's terminate, aiosqlite's stop), as they cannot be closed through a loop that is gone."""
        connections, self._connections = self._connections, {}
        for driver in connections.values():
            end = getattr(driver, "terminate", None) or getattr(driver, "stop", None)
            try:
                if end is not None:
                    end()
            except Exception:
                pass
        self.engine.sync_engine.dispose(close=False)


class _AsyncEngines:
    """An AsyncEngine per event loop, made on first use: pooled connections belong to the loop that made
    them (one loop per process in production; the tests' clients each run their own, several at once).
    The engines of loops that have closed are ended when the next loop starts reading."""

    def __init__(self, make: Callable[[], AsyncEngine]) -> None:
        self._make = make
        self._by_loop: dict[asyncio.AbstractEventLoop, _LoopEngine] = {}
        self._lock = threading.Lock()  # loops of several threads (the tests') share this object

    def current(self) -> AsyncEngine:
        loop = asyncio.get_running_loop()
        found = self._by_loop.get(loop)
        if found is None:
            with self._lock:
                for closed in [other for other in self._by_loop if other.is_closed()]:
                    self._by_loop.pop(closed).end()
                found = self._by_loop[loop] = _LoopEngine(self._make())
        return found.engine

    def session(self) -> ReadSession:
        return _AsyncReadSession(AsyncSession(self.current(), expire_on_commit=False))

    async def close(self) -> None:
        loop = asyncio.get_running_loop()
        with self._lock:
            engines, self._by_loop = self._by_loop, {}
        for owner, engine in engines.items():
            if owner is loop:
                await engine.engine.dispose()
            else:
                engine.end()


class _Pool:
    """At most `size` connections of one event loop; idle ones are reused last-in first-out."""

    def __init__(self, connect: Callable[[], Any], size: int) -> None:
        self._connect = connect
        self._idle: list[Any] = []
        self._slots = asyncio.Semaphore(size)
        self.loop = asyncio.get_running_loop()

    async def run(self, use: Callable[[Any], Any]) -> Any:
        async with self._slots:
            connection = self._idle.pop() if self._idle else await self._connect()
            try:
                result = await use(connection)
            except BaseException:
                _terminate(connection)
                raise
            self._idle.append(connection)
            return result

    def close(self) -> None:
        idle, self._idle = self._idle, []
        for connection in idle:
            _terminate(connection)


def _terminate(connection: Any) -> None:
    try:
        connection.terminate()
    except Exception:
        pass


class PostgresReads(Reads):
    """asyncpg connections, one pool per event loop (asyncpg connections belong to the loop that made
    them; the tests' clients each run their own loop), a retry on a new connection after a failure."""

    def __init__(self, database_url: str, size: int) -> None:
        import asyncpg
        from sqlalchemy.dialects.postgresql.asyncpg import dialect

        url = make_url(database_url)
        self._connect_args = {
            "host": url.host or "127.0.0.1",
            "port": url.port or 5432,
            "user": url.username,
            "password": url.password,
            "database": url.database,
            "timeout": 5,
        }
        self._size = size
        self._pool: _Pool | None = None
        self.dialect = dialect()
        orm_url = url.set(drivername="postgresql+asyncpg")
        # At most `size` connections, as the statements' pool: a read waits for one rather than open more
        # (each PostgreSQL connection is a backend process). pool_pre_ping: a connection the database
        # dropped (a restart) is replaced, not handed out.
        self._engines = _AsyncEngines(
            partial(
                create_async_engine,
                orm_url,
                pool_size=size,
                max_overflow=0,
                pool_pre_ping=True,
                connect_args={"timeout": 5},
            )
        )
        self._connection_errors = (
            OSError,
            asyncio.TimeoutError,
            asyncpg.PostgresConnectionError,
            asyncpg.InterfaceError,
            asyncpg.exceptions.AdminShutdownError,
            asyncpg.exceptions.CannotConnectNowError,
            # Seen on a connection the server terminated while it sat idle in the pool (its protocol
            # state is off): a connection fault like the others, the read is retried on a new one.
            asyncpg.exceptions.InternalClientError,
        )

    def _current_pool(self) -> _Pool:
        loop = asyncio.get_running_loop()
        if self._pool is None or self._pool.loop is not loop:
            if self._pool is not None:
                self._pool.close()
            self._pool = _Pool(self._connect, self._size)
        return self._pool

    async def _connect(self) -> Any:
        import asyncpg

        # asyncpg prepares each statement once per connection and reuses it (statement_cache_size).
        return await asyncpg.connect(**self._connect_args, statement_cache_size=64)

    async def _run(self, query: Query, params: Mapping[str, Any]) -> Sequence[Any] | None:
        compiled = query.compiled(self.dialect)
        args = compiled.arguments(params)
        for attempt in (1, 2):
            try:
                return await self._current_pool().run(lambda connection: connection.fetchrow(compiled.sql, *args))
            except self._connection_errors as exc:
                if attempt == 2:
                    raise OperationalError(compiled.sql, args, exc) from exc
        raise AssertionError("unreachable")

    async def first(self, query: Query, **params: Any) -> tuple[Any, ...] | None:
        raw = await self._run(query, params)
        return None if raw is None else query.compiled(self.dialect).row(raw)

    async def execute(self, query: Query, **params: Any) -> None:
        await self._run(query, params)

    def session(self) -> ReadSession:
        return self._engines.session()

    async def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool = None
        await self._engines.close()


class SqliteReads(Reads):
    """sqlite3 has no asynchronous interface: statements run in a small pool of threads of our own,
    each with its own connection (a connection belongs to its thread), awaited from the event loop.
    Connections are in autocommit (no implicit BEGIN), so a read takes no lock: in WAL mode each
    statement reads its own snapshot, whoever is writing."""

    def __init__(self, database_url: str, size: int) -> None:
        from threading import local

        from sqlalchemy.dialects.sqlite.pysqlite import dialect

        url = make_url(database_url)
        self._path = url.database or ":memory:"
        self._size = size
        self._threads: ThreadPoolExecutor | None = None
        self._local = local()
        self.dialect = dialect()
        self._engines = _AsyncEngines(partial(_sqlite_async_engine, url.set(drivername="sqlite+aiosqlite")))

    def _connection(self) -> sqlite3.Connection:
        connection = getattr(self._local, "connection", None)
        if connection is None:
            connection = sqlite3.connect(self._path, timeout=15, isolation_level=None, check_same_thread=True)
            connection.execute("PRAGMA busy_timeout=15000")
            self._local.connection = connection
        return connection

    def _fetch(self, sql: str, args: list[Any]) -> tuple[Any, ...] | None:
        return self._connection().execute(sql, args).fetchone()

    def session(self) -> ReadSession:
        return self._engines.session()

    async def close(self) -> None:
        # The threads end, and with them their connections (closed when collected); a later read
        # (an app served again) starts new ones.
        threads, self._threads = self._threads, None
        if threads is not None:
            threads.shutdown(wait=False)
        await self._engines.close()

    async def _run(self, query: Query, params: Mapping[str, Any]) -> Sequence[Any] | None:
        compiled = query.compiled(self.dialect)
        args = compiled.arguments(params)
        try:
            if self._threads is None:
                self._threads = ThreadPoolExecutor(self._size, thread_name_prefix="sqlite-reads")
            return await asyncio.get_running_loop().run_in_executor(self._threads, self._fetch, compiled.sql, args)
        except sqlite3.OperationalError as exc:
            raise OperationalError(compiled.sql, args, exc) from exc

    async def first(self, query: Query, **params: Any) -> tuple[Any, ...] | None:
        raw = await self._run(query, params)
        return None if raw is None else query.compiled(self.dialect).row(raw)

    async def execute(self, query: Query, **params: Any) -> None:
        await self._run(query, params)


def _sqlite_async_engine(url: URL) -> AsyncEngine:
    """aiosqlite, as the sync engine connects (foreign keys, a wait for a writer's lock) but without its
    BEGIN IMMEDIATE: a read takes no write lock, and in WAL mode each statement reads a snapshot."""
    engine = create_async_engine(url, connect_args={"timeout": 15})

    @event.listens_for(engine.sync_engine, "connect")
    def _connect(dbapi_connection: Any, _record: Any) -> None:
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA foreign_keys=ON")
        cursor.execute("PRAGMA busy_timeout=15000")
        cursor.close()

    return engine


class _ThreadReadSession(ReadSession):
    def __init__(self, session: Session) -> None:
        self._session = session

    async def run(self, read: Callable[Concatenate[Session, P], T], *args: P.args, **kwargs: P.kwargs) -> T:
        return await anyio.to_thread.run_sync(partial(read, self._session, *args, **kwargs))

    async def close(self) -> None:
        with anyio.CancelScope(shield=True):
            await anyio.to_thread.run_sync(self._session.close)


class SessionReads(Reads):
    """The same statements through a session of the given factory, in a worker thread (tests)."""

    def __init__(self, session_factory: sessionmaker[Session]) -> None:
        self._factory = session_factory

    def _first(self, query: Query, params: Mapping[str, Any]) -> tuple[Any, ...] | None:
        with self._factory() as session:
            row = session.execute(query.statement, dict(params)).first()
            return None if row is None else tuple(row)

    def _execute(self, query: Query, params: Mapping[str, Any]) -> None:
        with self._factory() as session:
            session.execute(query.statement, dict(params))
            session.commit()

    async def first(self, query: Query, **params: Any) -> tuple[Any, ...] | None:
        return await anyio.to_thread.run_sync(self._first, query, params)

    async def execute(self, query: Query, **params: Any) -> None:
        await anyio.to_thread.run_sync(self._execute, query, params)

    def session(self) -> ReadSession:
        return _ThreadReadSession(self._factory())


def make_reads(database_url: str, size: int) -> Reads:
    backend = make_url(database_url).get_backend_name()
    if backend == "sqlite":
        return SqliteReads(database_url, size)
    if backend == "postgresql":
        return PostgresReads(database_url, size)
    raise ValueError(f"unsupported database {backend!r}")
