"""The fast lane for what safety-management systems poll: a bearer-token `GET /vessels/{id}/chart`
without options, and `POST /estimate/chart` whose chart this process has already computed.

FastAPI's routing, dependency solving, thread hops and the ORM session cost about 1.5 ms of CPU per
request, which caps two cores below the 1,000 req/s these endpoints are asked for. This ASGI layer
answers those two requests from the same statements (the token lookup, the chart lookup with its
tenancy rule) and the same per-process caches as the routes. It answers only when the route would
answer the same, a 200 (or 304) from the cache; anything else (no bearer token, a cookie session, a
query string, a body that does not validate, an unknown or revoked token, a token whose last-used
time is due to be written, a chart not cached, a database error, no connection free within a
second) goes on to the application unchanged, whose full path then answers with its own error
handling.

It sits inside the hardening middlewares, so the headers, size, NUL and depth limits apply to it."""

from __future__ import annotations

import asyncio
import json
import re
import uuid
from collections import Counter, deque
from collections.abc import Awaitable, Callable
from typing import Any, Protocol

import anyio.to_thread
import psycopg
from pydantic import ValidationError
from sqlalchemy.dialects.postgresql.psycopg import dialect as psycopg_dialect
from sqlalchemy.engine import URL
from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import Session, sessionmaker
from starlette.types import ASGIApp, Receive, Scope, Send

from . import chart_cache
from .accounts.service import TOKEN_LOOKUP, principal_from_token, token_lookup_params, token_principal
from .problems import Problem
from .vessels.schemas import EstimateChartRequest
from .web import replaying

ANSWERED: Counter[str] = Counter()
"""Requests this process's fast lane answered, by endpoint ("chart", "estimate")."""

_UUID = "[0-9a-fA-F]{8}-?[0-9a-fA-F]{4}-?[0-9a-fA-F]{4}-?[0-9a-fA-F]{4}-?[0-9a-fA-F]{12}"


class Reads(Protocol):
    async def chart(self, token: str, vessel_id: uuid.UUID) -> tuple[str, bytes] | None:
        """(digest, body) of the vessel's current chart if the token may see it and it is cached."""

    async def authenticated(self, token: str) -> bool:
        """The token is valid, and its last-used time is not due to be written."""

    async def close(self) -> None: ...


class SessionReads:
    """SQLite (one file and its own locking) and the tests' rolled-back transactions: the
    application's sessions in a worker thread, through the routes' own functions."""

    def __init__(self, session_factory: sessionmaker[Session]) -> None:
        self.session_factory = session_factory

    async def chart(self, token: str, vessel_id: uuid.UUID) -> tuple[str, bytes] | None:
        def read() -> tuple[str, bytes] | None:
            with self.session_factory() as db:
                principal = principal_from_token(db, token)
                if principal is None:
                    return None
                found = chart_cache.lookup(db, principal, vessel_id, None)
                return chart_cache.cached(found) if found is not None else None

        return await self._in_thread(read)

    async def authenticated(self, token: str) -> bool:
        def read() -> bool:
            with self.session_factory() as db:
                return principal_from_token(db, token) is not None

        return bool(await self._in_thread(read))

    async def _in_thread(self, read: Callable[[], Any]) -> Any:
        try:
            return await anyio.to_thread.run_sync(read)
        except DBAPIError:
            return None

    async def close(self) -> None:
        pass


class PostgresReads:
    """PostgreSQL: a few autocommit psycopg connections used straight from the event loop, so no
    thread hop, no ORM and no BEGIN/ROLLBACK (each statement is one read); the statements are the
    routes' own, compiled once for psycopg, and psycopg prepares them on the server.

    With every connection busy a request waits up to wait_s for one (a read takes well under a
    millisecond, so the wait is short), then takes the full path. A connection that fails (the
    server restarted, say) is dropped and the next one is made anew."""

    def __init__(self, url: URL, size: int, wait_s: float = 1.0) -> None:
        self.conninfo = url.set(drivername="postgresql").render_as_string(hide_password=False)
        self.size = size
        self.wait_s = wait_s
        self.idle: list[psycopg.AsyncConnection] = []
        self.opened = 0
        """Connections that exist or are being made (idle, in use, or promised to a waiter)."""
        self.waiters: deque[asyncio.Future[psycopg.AsyncConnection | None]] = deque()
        self._dialect = psycopg_dialect()
        self._token_sql = str(TOKEN_LOOKUP.compile(dialect=self._dialect))
        self._lookup_sql = {inspector: str(chart_cache.lookup_statement(inspector).compile(dialect=self._dialect))
                            for inspector in (False, True)}

    async def chart(self, token: str, vessel_id: uuid.UUID) -> tuple[str, bytes] | None:
        async def read(connection: psycopg.AsyncConnection) -> tuple[str, bytes] | None:
            principal = await self._principal(connection, token)
            if principal is None:
                return None
            sql = self._lookup_sql[principal.is_inspector]
            row = await (await connection.execute(sql, chart_cache.lookup_params(principal, vessel_id, None))).fetchone()
            return chart_cache.cached(chart_cache.Lookup(row[0], row[1])) if row is not None else None

        return await self._with_connection(read)

    async def authenticated(self, token: str) -> bool:
        async def read(connection: psycopg.AsyncConnection) -> bool:
            return await self._principal(connection, token) is not None

        return bool(await self._with_connection(read))

    async def _principal(self, connection: psycopg.AsyncConnection, token: str):
        row = await (await connection.execute(self._token_sql, token_lookup_params(token))).fetchone()
        if row is None:
            return None
        principal, touch = token_principal(row)
        return None if touch else principal  # the full path writes the last-used time

    async def _with_connection(self, read: Callable[[psycopg.AsyncConnection], Awaitable[Any]]) -> Any:
        """read(connection), or None when no connection came free in time or the database fails."""
        try:
            connection = await self._acquire()
        except psycopg.Error:
            return None
        if connection is None:
            return None
        reusable = False
        try:
            result = await read(connection)
            reusable = True
            return result
        except psycopg.Error:
            return None
        finally:  # also on cancellation: a connection interrupted mid-statement is not reused
            if reusable:
                self._hand_on(connection)
            else:
                await connection.close()  # only closes the socket: it does not suspend
                self._hand_on(None)

    async def _acquire(self) -> psycopg.AsyncConnection | None:
        """An idle connection, a new one while fewer than size exist, else the next one released;
        None after wait_s without one."""
        if self.idle:
            return self.idle.pop()
        if self.opened < self.size:
            self.opened += 1
        else:
            waiter: asyncio.Future[psycopg.AsyncConnection | None] = asyncio.get_running_loop().create_future()
            self.waiters.append(waiter)
            try:
                async with asyncio.timeout(self.wait_s):
                    handed = await waiter
            except BaseException as exc:
                if waiter.done() and not waiter.cancelled():  # handed over just as this gave up
                    self._hand_on(waiter.result())
                elif waiter in self.waiters:
                    self.waiters.remove(waiter)
                if isinstance(exc, TimeoutError):
                    return None
                raise
            if handed is not None:
                return handed
            # None: a dropped connection's place, to be made anew by this request
        try:
            return await psycopg.AsyncConnection.connect(self.conninfo, autocommit=True, connect_timeout=5)
        except BaseException:
            self._hand_on(None)
            raise

    def _hand_on(self, connection: psycopg.AsyncConnection | None) -> None:
        """Give a released connection (or, None, the place of a dropped one) to the longest waiter."""
        while self.waiters:
            waiter = self.waiters.popleft()
            if not waiter.done():
                waiter.set_result(connection)
                return
        if connection is None:
            self.opened -= 1
        else:
            self.idle.append(connection)

    async def close(self) -> None:
        idle, self.idle = self.idle, []
        self.opened -= len(idle)
        for connection in idle:
            await connection.close()


def _headers(scope: Scope) -> tuple[str | None, str | None, bytes]:
    """(bearer token or None, If-None-Match or None, media type) of a request; the first of each
    header, as the routes read them."""
    authorization = if_none_match = content_type = None
    for name, value in scope["headers"]:
        if name == b"authorization" and authorization is None:
            authorization = value.decode("latin-1")
        elif name == b"if-none-match" and if_none_match is None:
            if_none_match = value.decode("latin-1")
        elif name == b"content-type" and content_type is None:
            content_type = value
    token = None
    if authorization is not None:
        scheme, _, secret = authorization.partition(" ")
        token = secret.strip() if scheme.lower() == "bearer" and secret.strip() else None
    return token, if_none_match, (content_type or b"").split(b";")[0].strip().lower()


class FastLane:
    def __init__(self, app: ASGIApp, api_prefix: str, reads: Reads) -> None:
        self.app = app
        self.reads = reads
        self.chart_path = re.compile(rf"{re.escape(api_prefix)}/vessels/({_UUID})/chart")
        self.estimate_path = f"{api_prefix}/estimate/chart"

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            if scope["method"] == "GET" and not scope["query_string"]:
                match = self.chart_path.fullmatch(scope["path"])
                if match is not None and await self._chart(scope, send, uuid.UUID(match.group(1))):
                    return
            elif scope["method"] == "POST" and scope["path"] == self.estimate_path:
                receive = await self._estimate(scope, receive, send)
                if receive is None:
                    return
        await self.app(scope, receive, send)

    async def _chart(self, scope: Scope, send: Send, vessel_id: uuid.UUID) -> bool:
        token, if_none_match, _ = _headers(scope)
        hit = await self.reads.chart(token, vessel_id) if token is not None else None
        if hit is None:
            return False
        digest, body = hit
        etag = f'"{digest}"'
        if chart_cache.not_modified(etag, if_none_match):
            await _respond(send, 304, [(b"etag", etag.encode())], b"")
        else:
            await _respond(send, 200, [(b"etag", etag.encode())], body)
        ANSWERED["chart"] += 1
        return True

    async def _estimate(self, scope: Scope, receive: Receive, send: Send) -> Receive | None:
        """None when answered; else the receive to hand on (the body, once read, is replayed)."""
        token, _, content_type = _headers(scope)
        if token is None or content_type != b"application/json":
            return receive
        chunks: list[bytes] = []
        while True:  # bounded: the body size limit runs outside
            message = await receive()
            if message["type"] != "http.request":
                return replaying(b"".join(chunks), receive)
            chunks.append(message.get("body", b""))
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        try:
            # As FastAPI does: json.loads, then the model (so that both accept exactly the same bodies).
            inputs = chart_cache.estimate_inputs(EstimateChartRequest.model_validate(json.loads(body)))
        except (ValueError, ValidationError, Problem):  # JSONDecodeError is a ValueError
            return replaying(body, receive)
        cached = chart_cache.cached_estimate_body(*inputs)
        if cached is None or not await self.reads.authenticated(token):
            return replaying(body, receive)
        await _respond(send, 200, [], cached)
        ANSWERED["estimate"] += 1
        return None


async def _respond(send: Send, status: int, headers: list[tuple[bytes, bytes]], body: bytes) -> None:
    """The head Starlette's Response(body, media_type="application/json") sends (none for a 304)."""
    head = [(b"content-length", str(len(body)).encode()), (b"content-type", b"application/json")] if status == 200 else []
    await send({"type": "http.response.start", "status": status, "headers": head + headers})
    await send({"type": "http.response.body", "body": body})
