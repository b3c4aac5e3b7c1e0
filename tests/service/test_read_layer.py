"""The read routes as deployed (an app over a migrated database of its own, not the tests' rolled-back
transaction): every GET of the API that only reads is an `async def` on the read layer's ORM sessions
(SQLAlchemy's asyncio extension: asyncpg on PostgreSQL, aiosqlite on SQLite), and not one statement of
theirs runs on the writes' synchronous engine. The few GETs that are not are named here with the reason."""

from __future__ import annotations

import importlib
import inspect
import threading
from collections import Counter
from collections.abc import Iterator

import pytest
from fastapi import APIRouter
from fastapi.routing import APIRoute
from sqlalchemy import event
from sqlalchemy.engine import Engine

from safespeed.accounts.deps import DbSession
from safespeed.app import ROUTER_MODULES
from safespeed.db import get_db, migrate
from tests.conftest import Factory, deployed_app, service_settings
from tests.forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from tests.recordings import synth

API = "/api/v1"

# GET routes that are not reads of the read layer, and why.
NOT_READS = {
    "/verify/{number}": "counts the caller's lookups (the rate limit is a write)",
    "/vessels/{vessel_id}/briefing": "the briefing engine (numpy) runs with its reads in a worker thread",
    "/vessels/{vessel_id}/briefing.pdf": "the briefing above in a worker thread, then the render process",
    "/vessels/{vessel_id}/routes/{route_id}/departures": "a briefing per departure (numpy), in a worker thread",
    "/vessels/{vessel_id}/routes/{route_id}/departures.pdf": "the departures above in a worker thread, then rendered",
    "/vessels/{vessel_id}/recordings/{recording_id}/file": "decompresses a file of up to many MB: in a worker thread",
    "/validation": "no database; the first call computes the whole report (CPU): in a worker thread",
}


def _dependencies(dependant) -> Iterator:
    for sub in dependant.dependencies:
        yield sub.call
        yield from _dependencies(sub)


def sync_reads(routers: list[APIRouter]) -> list[str]:
    """The GET routes outside NOT_READS that are sync, or that use the writes' session (get_db)."""
    found = []
    for router in routers:
        for route in router.routes:
            if not isinstance(route, APIRoute) or "GET" not in route.methods or route.path in NOT_READS:
                continue
            if not inspect.iscoroutinefunction(route.endpoint) or get_db in set(_dependencies(route.dependant)):
                found.append(route.path)
    return found


def test_every_read_route_is_async_and_off_the_writes_session():
    routers = [importlib.import_module(module).router for module in ROUTER_MODULES]
    assert sync_reads(routers) == []
    assert all(path in {r.path for router in routers for r in router.routes} for path in NOT_READS)


def test_the_check_finds_a_sync_read_and_one_on_the_writes_session():
    router = APIRouter()

    @router.get("/sync")
    def sync_read() -> None:
        return None

    @router.get("/writes-session")
    async def on_writes_session(db: DbSession) -> None:
        return None

    assert sync_reads([router]) == ["/sync", "/writes-session"]


@pytest.fixture
def deployed(empty_database_url) -> Iterator[Factory]:
    migrate(service_settings(empty_database_url))
    yield from deployed_app(empty_database_url, events_worker_enabled=False)


def test_read_routes_as_deployed_run_on_the_async_engine_only(deployed):
    factory = deployed
    organisation = factory.organisation("operator")
    admin = factory.login(factory.user(organisation, "org_admin"))
    reviewer = factory.reviewer()
    vessel = factory.vessel(admin)
    submission = admin.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    route = admin.post(f"{API}/vessels/{vessel['id']}/routes", json={
        "name": "Satsuma offshore", "length_km": 29.0, "waypoints": [{"lat": a, "lon": o} for a, o in WAYPOINTS]}).json()
    forecast = csv_forecast(now_hour(), 24, lambda k: 0.8, lambda k: 4.5, issued_at=now_hour())
    assert admin.post(f"{API}/vessels/{vessel['id']}/routes/{route['id']}/forecast",
                      files={"file": ("forecast.csv", forecast, "text/csv")}).status_code == 201
    recording = admin.post(f"{API}/vessels/{vessel['id']}/recordings",
                           files={"file": ("crossing.csv", synth.physics_toolbox_csv(synth.crossing(100, 120, seed=7)),
                                           "text/csv")},
                           data={"seat_row": "row 1", "hs_m": "1.0"})
    assert recording.status_code == 201, recording.text
    assert admin.post(f"{API}/submissions/{submission['id']}/recordings",
                      json={"recording_id": recording.json()["id"]}).status_code == 201
    token = admin.post(f"{API}/tokens", json={"name": "sms", "role": "viewer"}).json()

    reads = {
        admin: [
            "/me", "/auth/session", "/tokens", f"/tokens/{token['id']}", "/users", "/vessels",
            f"/vessels/{vessel['id']}", f"/vessels/{vessel['id']}/revisions", f"/vessels/{vessel['id']}/revisions/1",
            f"/vessels/{vessel['id']}/routes", f"/vessels/{vessel['id']}/routes/{route['id']}",
            f"/vessels/{vessel['id']}/routes/{route['id']}/forecast", "/forecast-provider",
            f"/vessels/{vessel['id']}/recordings", f"/vessels/{vessel['id']}/recordings/summary",
            f"/vessels/{vessel['id']}/recordings/{recording.json()['id']}", "/submissions",
            f"/submissions/{submission['id']}", f"/submissions/{submission['id']}/recordings", "/audit",
            "/events", "/webhooks",
        ],
        reviewer: ["/submissions", f"/submissions/{submission['id']}", f"/vessels/{vessel['id']}", "/audit"],
    }
    stranger = factory.operator()
    writes_engine = factory.app.state.engine
    statements: Counter[str] = Counter()
    threads: set[str] = set()

    def count(conn, _cursor, _statement, _parameters, _context, _executemany) -> None:
        if conn.engine is writes_engine:
            statements["writes engine"] += 1
        elif conn.engine.dialect.is_async:
            statements["async engine"] += 1
            threads.add(threading.current_thread().name)

    event.listen(Engine, "before_cursor_execute", count)
    try:
        for client, paths in reads.items():
            for path in paths:
                response = client.get(API + path)
                assert response.status_code == 200, (path, response.text[:300])
        # Tenancy holds on this path too: another operator sees none of it.
        assert stranger.get(f"{API}/vessels/{vessel['id']}").status_code == 404
        assert stranger.get(f"{API}/vessels").json()["total"] == 0
        assert stranger.get(f"{API}/submissions/{submission['id']}").status_code == 404
    finally:
        event.remove(Engine, "before_cursor_execute", count)
    assert statements["writes engine"] == 0, statements
    assert statements["async engine"] >= len(reads[admin]), statements
    # On the event loop's thread, not in the pool of worker threads where sync routes run.
    assert threads and not any(name.startswith("AnyIO worker thread") for name in threads), threads


def test_reads_store_nothing_cold_charts_sheets_and_briefings_included(deployed):
    """A GET writes nothing (the token's throttled last-used time and a rendered sheet's take from the
    caller's rate bucket aside): a cold chart, sheet or briefing of a revision with no stored chart is
    computed and kept in the process, and reads the same again."""
    factory = deployed
    operator = factory.operator("editor")
    vessel = factory.vessel(operator)
    route = operator.post(f"{API}/vessels/{vessel['id']}/routes", json={
        "name": "Satsuma offshore", "length_km": 29.0, "waypoints": [{"lat": a, "lon": o} for a, o in WAYPOINTS]}).json()
    forecast = csv_forecast(now_hour(), 12, lambda k: 0.6 + 0.1 * k, lambda k: 4.5, issued_at=now_hour())
    assert operator.post(f"{API}/vessels/{vessel['id']}/routes/{route['id']}/forecast",
                         files={"file": ("forecast.csv", forecast, "text/csv")}).status_code == 201
    base = f"{API}/vessels/{vessel['id']}"
    paths = [f"{base}/chart", f"{base}/chart.pdf", f"{base}/chart.html", f"{base}/briefing?hs=1.2",
             f"{base}/briefing.pdf?hs=1.2&issued_at=2026-12-16T05:00:00Z",
             f"{base}/routes/{route['id']}/departures?hours=6",
             f"{base}/routes/{route['id']}/departures.pdf?hours=6"]
    writes: list[str] = []

    def count(_conn, _cursor, statement, _parameters, _context, _executemany) -> None:
        words = statement.split(None, 3)
        if words[0].upper() in {"INSERT", "UPDATE", "DELETE"} and "rate_buckets" not in words[2:3]:
            writes.append(statement[:80])

    event.listen(Engine, "before_cursor_execute", count)
    try:
        first = [operator.get(path) for path in paths]
        again = [operator.get(path) for path in paths]
    finally:
        event.remove(Engine, "before_cursor_execute", count)
    assert [r.status_code for r in first + again] == [200] * (2 * len(paths)), [r.text[:200] for r in first]
    assert writes == []
    assert [r.headers.get("etag") for r in first[:5]] == [r.headers.get("etag") for r in again[:5]]
    assert first[0].content == again[0].content and first[1].content == again[1].content
    # The briefing is bounded by the very chart the chart route answers.
    assert first[3].json()["bounding_chart"]["digest"] == first[0].json()["digest"]


@pytest.mark.parametrize("fault", ["connection does not exist", "protocol state"])
def test_a_statement_on_a_dead_pooled_connection_is_retried_on_a_new_one(postgres_url, fault):
    """The server terminated an idle pooled connection (a restart, pg_terminate_backend): asyncpg then
    fails the next statement on it, as ConnectionDoesNotExistError or, seen under load, as an
    InternalClientError about its protocol state. The read is retried once on a new connection."""
    import anyio
    import asyncpg

    from safespeed.app import _READY
    from safespeed.reads import PostgresReads

    errors = {"connection does not exist": asyncpg.exceptions.ConnectionDoesNotExistError("gone"),
              "protocol state": asyncpg.exceptions.InternalClientError(
                  "cannot switch to state 12; another operation (2) is in progress")}
    reads = PostgresReads(postgres_url, 2)
    real_connect = reads._connect
    connections: list[str] = []

    class Dead:
        async def fetchrow(self, *_args):
            raise errors[fault]

        def terminate(self) -> None:
            connections.append("terminated")

    async def connect():
        connections.append("connected")
        return Dead() if len(connections) == 1 else await real_connect()

    reads._connect = connect

    async def main() -> tuple | None:
        try:
            return await reads.first(_READY)
        finally:
            await reads.close()

    results: list = []
    # A thread of its own: an earlier test (Playwright's) may leave an event loop on this one.
    driver = threading.Thread(target=lambda: results.append(anyio.run(main)))
    driver.start()
    driver.join(timeout=30)
    assert results == [(1,)]
    assert connections == ["connected", "terminated", "connected"]
