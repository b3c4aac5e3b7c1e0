"""The fast lane (safespeed.fast_lane) answers a token's chart and cached-estimate requests exactly as
the routes do, and hands everything else to them: other tenants, revoked tokens, inspectors before a
submission, stale charts, bad bodies and database trouble all get the full path's answer.

Three set-ups: the application's sessions on SQLite and on PostgreSQL (the tests' rolled-back
transaction), and on PostgreSQL with the fast lane's own autocommit connections, as deployed (a
private database, committed for real)."""

from __future__ import annotations

import asyncio
import datetime as dt
import uuid
from collections.abc import Callable, Coroutine, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

import psycopg
import pytest
from sqlalchemy import create_engine, text, update
from sqlalchemy.engine import make_url

from safespeed import fast_lane
from safespeed.fast_lane import PostgresReads
from tests.conftest import Factory, exship1_vessel_body, private_postgres_database, service_settings

API = "/api/v1"
T = TypeVar("T")
ESTIMATE = {k: v for k, v in exship1_vessel_body().items() if k in ("particulars", "seat_rows")}


def _run(coroutine: Coroutine[Any, Any, T]) -> T:
    """asyncio.run in a thread of its own: the browser tests' Playwright keeps a loop running in this one."""
    with ThreadPoolExecutor(1) as thread:
        return thread.submit(asyncio.run, coroutine).result()


@pytest.fixture(scope="module")
def deployed_postgres_url() -> Iterator[str]:
    from safespeed.db import migrate

    with private_postgres_database() as url:
        migrate(service_settings(url))
        yield url


@pytest.fixture
def deployed_factory(deployed_postgres_url) -> Iterator[Factory]:
    """The application as `safespeed serve` makes it: its own engine, and the fast lane's own connections."""
    from safespeed.app import create_app

    app = create_app(service_settings(deployed_postgres_url))
    assert isinstance(app.state.fast_lane_reads, PostgresReads)
    db = app.state.session_factory()
    made = Factory(app, db)
    yield made
    made.close()
    db.close()
    _run(app.state.fast_lane_reads.close())
    app.state.engine.dispose()


@pytest.fixture(params=["sqlite", "postgres", "deployed"])
def database(request):
    """conftest's backends, and one more: PostgreSQL as deployed."""
    return request.getfixturevalue("postgres_database" if request.param == "deployed" else f"{request.param}_database")


@pytest.fixture
def lane(request, database) -> Factory:
    if request.node.callspec.params["database"] == "deployed":
        return request.getfixturevalue("deployed_factory")
    return request.getfixturevalue("factory")


def _answered(kind: str) -> int:
    return fast_lane.ANSWERED[kind]


def _head(response) -> dict[str, str]:
    return {k: v for k, v in response.headers.items() if k != "date"}


def test_a_token_chart_is_answered_by_the_fast_lane_exactly_as_by_the_route(lane):
    org = lane.organisation()
    browser = lane.operator("editor", org)  # a cookie session: always the full path
    vessel = lane.vessel(browser)
    sms = lane.token_client(org)
    url = f"{API}/vessels/{vessel['id']}/chart"
    warmed = sms.get(url)  # not cached yet: the full path answers and caches
    before = _answered("chart")
    fast, full = sms.get(url), browser.get(url)
    assert _answered("chart") == before + 1
    assert fast.status_code == full.status_code == warmed.status_code == 200
    assert fast.content == full.content == warmed.content
    assert _head(fast) == _head(full)
    assert fast.headers["etag"] == f'"{fast.json()["digest"]}"'

    etag = fast.headers["etag"]
    fast_304 = sms.get(url, headers={"If-None-Match": f'W/"other", {etag}'})
    full_304 = browser.get(url, headers={"If-None-Match": f'W/"other", {etag}'})
    assert fast_304.status_code == full_304.status_code == 304 and fast_304.content == b""
    assert _head(fast_304) == _head(full_304)
    assert _answered("chart") == before + 2
    assert sms.get(url, headers={"If-None-Match": '"something else"'}).content == full.content


def test_a_cached_estimate_is_answered_by_the_fast_lane_exactly_as_by_the_route(lane):
    org = lane.organisation()
    browser, sms = lane.operator("editor", org), lane.token_client(org)
    first = sms.post(f"{API}/estimate/chart", json=ESTIMATE)  # computes (full path) or is cached already
    before = _answered("estimate")
    fast, full = sms.post(f"{API}/estimate/chart", json=ESTIMATE), browser.post(f"{API}/estimate/chart", json=ESTIMATE)
    assert _answered("estimate") == before + 1
    assert fast.status_code == full.status_code == first.status_code == 200
    assert fast.content == full.content == first.content
    assert _head(fast) == _head(full)

    changed = {**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "deadrise_deg": 13.0 + uuid.uuid4().int % 1000 / 1e4}}
    response = sms.post(f"{API}/estimate/chart", json=changed)  # a new chart: the full path computes it
    assert response.status_code == 200 and response.content != fast.content
    assert _answered("estimate") == before + 1
    assert response.json()["hull"]["deadrise_deg"] == changed["particulars"]["deadrise_deg"]


@pytest.mark.parametrize("body, status", [
    ({**ESTIMATE, "seat_rows": []}, 422),
    ({**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "lpp_m": "twenty"}}, 422),
    ({**ESTIMATE, "seat_rows": [ESTIMATE["seat_rows"][0]] * 2}, 422),
    ({**ESTIMATE, "surplus": 1}, 422),
])
def test_bodies_the_route_refuses_get_the_routes_problem(lane, body, status):
    sms = lane.token_client(lane.organisation())
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200
    before = _answered("estimate")
    response = sms.post(f"{API}/estimate/chart", json=body)
    assert response.status_code == status and response.headers["content-type"] == "application/problem+json"
    assert response.json()["errors"], response.text
    broken = sms.post(f"{API}/estimate/chart", content=b'{"particulars": ', headers={"Content-Type": "application/json"})
    assert broken.status_code == 422 and broken.headers["content-type"] == "application/problem+json"
    assert _answered("estimate") == before


def test_other_tenants_revoked_tokens_and_inspectors_before_submission_get_the_routes_answer(lane):
    admin = lane.operator("org_admin")
    vessel = lane.vessel(admin)
    url = f"{API}/vessels/{vessel['id']}/chart"
    created = admin.post(f"{API}/tokens", json={"name": "sms"}).json()
    sms = lane.anonymous()
    sms.headers["Authorization"] = f"Bearer {created['token']}"
    assert sms.get(url).status_code == 200 and sms.get(url).status_code == 200  # cached, fast lane
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200
    before = dict(fast_lane.ANSWERED)

    other_tenant = lane.token_client(lane.organisation())
    assert other_tenant.get(url).status_code == 404
    assert other_tenant.get(url).json()["title"] == "Not Found"
    inspector_org = lane.organisation("inspector")
    inspector = lane.token_client(inspector_org)
    assert inspector.get(url).status_code == 404
    forged = lane.anonymous()
    forged.headers["Authorization"] = f"Bearer {created['token']}x"
    assert forged.get(url).status_code == 401 and forged.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 401
    # Two Authorization headers: the first decides, on both paths (here another tenant's token).
    twice = lane.anonymous().get(url, headers=[("Authorization", other_tenant.headers["Authorization"]),
                                               ("Authorization", f"Bearer {created['token']}")])
    assert twice.status_code == 404
    assert dict(fast_lane.ANSWERED) == before

    assert admin.delete(f"{API}/tokens/{created['id']}").status_code == 204
    assert sms.get(url).status_code == 401  # at once: every request asks the database
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 401
    assert sms.get(url).headers["www-authenticate"].startswith("Bearer")

    submitted = admin.post(f"{API}/vessels/{vessel['id']}/submissions", json={})
    assert submitted.status_code == 201
    seen = inspector.get(url)
    assert seen.status_code == 200 and seen.json()["digest"] == submitted.json()["chart_digest"]
    again = inspector.get(url)  # cached (the submitted chart is the chart the operator saw): the fast lane
    assert again.content == seen.content
    assert fast_lane.ANSWERED["chart"] == before.get("chart", 0) + 2


def test_an_edit_is_never_served_stale(lane):
    org = lane.organisation()
    editor, sms = lane.operator("editor", org), lane.token_client(org)
    vessel = lane.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert sms.get(url).status_code == 200
    first = sms.get(url)
    etag = editor.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]
    assert editor.patch(f"{API}/vessels/{vessel['id']}", json={"particulars": {"service_speed_kn": 28.0}},
                        headers={"If-Match": etag}).status_code == 200
    after = sms.get(url)
    assert after.json()["service_speed_kn"] == 28.0 and after.json()["digest"] != first.json()["digest"]
    assert sms.get(url, headers={"If-None-Match": first.headers["etag"]}).status_code == 200
    assert sms.get(url).content == after.content


def test_a_token_whose_last_use_is_due_still_has_it_recorded(lane):
    """The sessions' lane writes it as the route does; the deployed lane leaves that request to the route."""
    from safespeed.accounts.models import ApiToken
    from safespeed.accounts.security import secret_hash

    org = lane.organisation()
    editor, sms = lane.operator("editor", org), lane.token_client(org)
    vessel = lane.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert sms.get(url).status_code == 200
    long_ago = dt.datetime(2020, 1, 1, tzinfo=dt.timezone.utc)
    secret = sms.headers["Authorization"].split()[1]
    lane.db.execute(update(ApiToken).where(ApiToken.token_hash == secret_hash(secret)).values(last_used_at=long_ago))
    lane.db.commit()
    before = _answered("chart")
    assert sms.get(url).status_code == 200
    deployed = isinstance(lane.app.state.fast_lane_reads, PostgresReads)
    assert _answered("chart") == before + (0 if deployed else 1)
    lane.db.expire_all()
    used = lane.db.scalar(text("SELECT last_used_at FROM api_tokens WHERE token_hash = :h"), {"h": secret_hash(secret)})
    assert used is not None and str(used)[:4] != "2020"
    assert sms.get(url).status_code == 200 and _answered("chart") == before + (1 if deployed else 2)


def test_lost_connections_fall_back_to_the_full_path_and_are_made_anew(deployed_factory, deployed_postgres_url):
    org = deployed_factory.organisation()
    editor, sms = deployed_factory.operator("editor", org), deployed_factory.token_client(org)
    vessel = deployed_factory.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    expected = sms.get(url).content
    assert sms.get(url).content == expected and sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200
    reads = deployed_factory.app.state.fast_lane_reads
    assert reads.idle, "the fast lane keeps its connections"

    killer = create_engine(make_url(deployed_postgres_url).set(database="test"), isolation_level="AUTOCOMMIT")
    with killer.connect() as connection:
        killed = connection.execute(text(
            "SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity WHERE datname = :name AND pid <> pg_backend_pid()"
        ), {"name": make_url(deployed_postgres_url).database}).scalar()
    killer.dispose()
    assert killed >= 1
    deployed_factory.db.rollback()

    before = _answered("chart")
    for _ in range(reads.size + 2):  # every dead idle connection fails once, and the route answers
        response = sms.get(url)
        assert response.status_code == 200 and response.content == expected
    assert _answered("chart") > before, "new connections were made and used"
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200


def _token_reads(factory: Factory, size: int, wait_s: float) -> tuple[str, PostgresReads]:
    org = factory.organisation()
    secret = factory.token(org)
    client = factory.anonymous()
    client.headers["Authorization"] = f"Bearer {secret}"
    assert client.get(f"{API}/vessels").status_code == 200  # the route records the first use
    return secret, PostgresReads(factory.app.state.engine.url, size=size, wait_s=wait_s)


async def _holding_a_connection(reads: PostgresReads, until: asyncio.Event, outcome: Callable[[], object]) -> asyncio.Task:
    """A task that holds one of the reads' connections until `until` is set, then ends with outcome()."""
    held = asyncio.Event()

    async def hold(connection):
        held.set()
        await until.wait()
        return outcome()

    task = asyncio.create_task(reads._with_connection(hold))
    await held.wait()
    return task


def test_a_burst_waits_for_the_few_connections_and_never_opens_more(deployed_factory, monkeypatch):
    secret, reads = _token_reads(deployed_factory, size=2, wait_s=5.0)
    made: list[int] = []
    connect = psycopg.AsyncConnection.connect

    async def counted(*args, **kwargs):
        made.append(reads.opened)
        return await connect(*args, **kwargs)

    monkeypatch.setattr(psycopg.AsyncConnection, "connect", counted)

    async def burst() -> tuple[list[bool], int, int]:
        try:
            answers = list(await asyncio.gather(*(reads.authenticated(secret) for _ in range(20))))
            return answers, len(reads.idle), len(reads.waiters)
        finally:
            await reads.close()

    answers, idle, waiting = _run(burst())
    assert answers == [True] * 20 and made == [1, 2] and idle == 2 and waiting == 0
    assert reads.opened == 0 and reads.idle == []


def test_a_request_waits_a_bounded_time_then_takes_the_full_path(deployed_factory):
    secret, reads = _token_reads(deployed_factory, size=1, wait_s=0.05)

    async def scenario() -> list[object]:
        release = asyncio.Event()
        try:
            holder = await _holding_a_connection(reads, release, lambda: "held")
            started = asyncio.get_running_loop().time()
            timed_out = await reads.authenticated(secret)  # the only connection is held past wait_s
            waited_s = asyncio.get_running_loop().time() - started
            release.set()
            return [timed_out, waited_s >= 0.05, await holder, await reads.authenticated(secret),
                    reads.opened, len(reads.waiters)]
        finally:
            await reads.close()

    assert _run(scenario()) == [False, True, "held", True, 1, 0]


def test_a_dropped_connection_makes_way_for_a_waiter_and_cancelled_waiters_leave_no_trace(deployed_factory):
    secret, reads = _token_reads(deployed_factory, size=1, wait_s=5.0)

    async def scenario() -> list[object]:
        fail = asyncio.Event()

        def went_away():
            raise psycopg.OperationalError("the server went away")

        try:
            failing = await _holding_a_connection(reads, fail, went_away)
            cancelled = asyncio.create_task(reads.authenticated(secret))
            waiting = asyncio.create_task(reads.authenticated(secret))
            await asyncio.sleep(0)
            queued = len(reads.waiters)
            cancelled.cancel()
            await asyncio.gather(cancelled, return_exceptions=True)
            fail.set()
            return [queued, await failing, await waiting, reads.opened, len(reads.idle), len(reads.waiters)]
        finally:
            await reads.close()

    # The failed connection is closed; its place goes to the live waiter, which makes a new one.
    assert _run(scenario()) == [2, None, True, 1, 1, 0]
