"""Attacks on the request path that once got through (issue 14, findings 1, 4a, 4c and 5), each as it
was tried: the races against the application as deployed (its own engine, committed for real) on
PostgreSQL with real concurrent clients, bounded in count and time."""

from __future__ import annotations

import threading
import uuid
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import event, func, select

from tests.conftest import exship1_vessel_body, private_postgres_database, service_settings

API = "/api/v1"
DEADLINE_S = 120


@pytest.fixture(scope="module")
def deployed():
    """The application as `safespeed serve` makes it on PostgreSQL, and an editor's bearer token."""
    from safespeed.accounts.service import create_organisation, create_token
    from safespeed.app import create_app
    from safespeed.db import migrate

    with private_postgres_database() as url:
        settings = service_settings(url)
        migrate(settings)
        app = create_app(settings)
        with app.state.session_factory() as db:
            org = create_organisation(db, "Racing Ferry", "operator")
            _, secret = create_token(db, None, org, "editor", "editor")
            db.commit()
        yield app, {"Authorization": f"Bearer {secret}"}
        app.state.engine.dispose()


def _slow_reads(engine, seconds: float) -> list:
    """Reads a few milliseconds slower (a database across a network) while the writer stays fast:
    every gap between a reader's statements widens, as under load."""

    def before(conn, cursor, statement, parameters, context, executemany) -> None:
        head = statement.lstrip().upper()
        if "FOR UPDATE" in head:
            conn.info["writer"] = True
        elif head.startswith("SELECT") and not conn.info.get("writer"):
            time.sleep(seconds)

    def end(conn) -> None:
        conn.info.pop("writer", None)

    listeners = [("before_cursor_execute", before), ("commit", end), ("rollback", end)]
    for name, listener in listeners:
        event.listen(engine, name, listener)
    return listeners


def _clients(app, n: int) -> Iterator[TestClient]:
    return [TestClient(app) for _ in range(n)]


def test_a_chart_read_during_edits_is_kept_as_the_revision_it_was_read_from(deployed):
    """Finding 1: a GET of the current chart while PATCHes commit must never file revision n+1's chart
    as revision n's; afterwards every ?revision=n is revision n's own chart."""
    app, headers = deployed
    patches = 60
    # A database a few milliseconds away (as over a network) widens every gap between two statements.
    slow = _slow_reads(app.state.engine, 0.01)
    with TestClient(app) as setup:
        vessel = setup.post(f"{API}/vessels", json=exship1_vessel_body(), headers=headers).json()
    url = f"{API}/vessels/{vessel['id']}"
    done = threading.Event()
    failures: list[str] = []
    known = [1]

    def read(client: TestClient, pinned: bool) -> None:
        while not done.is_set():
            params = {"revision": known[-1]} if pinned else {}
            response = client.get(f"{url}/chart", params=params, headers=headers)
            if response.status_code != 200:
                failures.append(f"{response.status_code} {response.text[:200]}")

    def edit(client: TestClient) -> None:
        try:
            etag = client.get(url, headers=headers).headers["ETag"]
            for i in range(patches):  # back to back: each ETag from the PATCH before
                response = client.patch(url, json={"particulars": {"service_speed_kn": 30.0 + i / 10}},
                                        headers={**headers, "If-Match": etag})
                if response.status_code != 200:
                    failures.append(f"PATCH {response.status_code} {response.text[:200]}")
                    return
                etag = response.headers["ETag"]
                known.append(i + 2)
        finally:
            done.set()

    clients = _clients(app, 4)
    with ThreadPoolExecutor(4) as pool:
        futures = [pool.submit(read, clients[0], False), pool.submit(read, clients[1], False),
                   pool.submit(read, clients[2], True), pool.submit(edit, clients[3])]
        for future in futures:
            future.result(timeout=DEADLINE_S)
    for name, listener in slow:
        event.remove(app.state.engine, name, listener)
    assert not failures, failures[:5]

    with TestClient(app) as check:
        for number in range(1, patches + 2):
            chart = check.get(f"{url}/chart", params={"revision": number}, headers=headers)
            assert chart.status_code == 200
            document = chart.json()
            assert document["inputs"]["vessel"]["revision"] == number, f"?revision={number} served another revision"
            expected_kn = 34.5 if number == 1 else 30.0 + (number - 2) / 10
            assert document["service_speed_kn"] == pytest.approx(expected_kn)
            assert chart.headers["ETag"] == f'"{document["digest"]}"'
    for client in clients:
        client.close()


def test_deleting_a_vessel_while_its_chart_is_computed_is_never_a_500(deployed):
    """Finding 4(c): a never-submitted vessel deleted while GETs compute its chart: each GET is a 200
    (it read the vessel first) or a 404 (it was gone), the DELETE a 204, never a 500."""
    from safespeed.vessels.models import ChartRecord, VesselRevision

    app, headers = deployed
    rounds, readers = 25, 4
    statuses: list[int] = []
    failures: list[str] = []
    clients = _clients(app, readers + 1)
    started = time.monotonic()
    with ThreadPoolExecutor(readers + 1) as pool:
        for i in range(rounds):
            body = exship1_vessel_body(name=f"Doomed {i}")
            body["particulars"]["deadrise_deg"] = 10.0 + i / 10  # a chart nobody has computed
            vessel = clients[0].post(f"{API}/vessels", json=body, headers=headers).json()
            url = f"{API}/vessels/{vessel['id']}"
            barrier = threading.Barrier(readers + 1, timeout=30)

            def get(client: TestClient) -> int:
                barrier.wait()
                response = client.get(f"{url}/chart", headers=headers)
                if response.status_code not in (200, 404):
                    failures.append(response.text[:300])
                return response.status_code

            def delete(client: TestClient) -> int:
                barrier.wait()
                time.sleep(0.002)  # into the reads' computation
                return client.delete(url, headers=headers).status_code

            futures = [pool.submit(get, clients[1 + k]) for k in range(readers)] + [pool.submit(delete, clients[0])]
            got = [f.result(timeout=DEADLINE_S) for f in futures]
            assert got[-1] == 204, got
            statuses += got[:-1]
            assert clients[0].get(url, headers=headers).status_code == 404
            assert time.monotonic() - started < DEADLINE_S
    assert set(statuses) <= {200, 404}, (sorted(statuses), failures[:3])
    with app.state.session_factory() as db:  # nothing of the deleted vessels stayed behind
        left = select(func.count()).select_from(ChartRecord).join(VesselRevision).where(VesselRevision.name.like("Doomed %"))
        assert db.scalar(left) == 0
        assert db.scalar(select(func.count()).select_from(VesselRevision).where(VesselRevision.name.like("Doomed %"))) == 0
    for client in clients:
        client.close()


BOMB = b"[" * 100_000 + b"]" * 100_000


@pytest.mark.parametrize("types", [("application/json", "text/plain"), ("text/plain", "application/json"),
                                   ("application/json", "application/json")])
def test_two_content_types_are_one_clean_400_whatever_the_body(factory, types):
    """Finding 4(a): the layers once read different ones of two Content-Type headers, and a bracket
    bomb reached the JSON parser (RecursionError, a 500 with a traceback), before any login."""
    client = factory.anonymous()
    for path in (f"{API}/auth/login", f"{API}/estimate/chart", f"{API}/vessels"):
        for body in (BOMB, b'{"email": "a@example.test", "password": "0123456789"}'):
            response = client.post(path, content=body, headers=[("Content-Type", types[0]), ("Content-Type", types[1])])
            assert response.status_code == 400, (path, response.status_code, response.text[:300])
            assert response.headers["content-type"] == "application/problem+json"
            assert response.json()["errors"][0]["field"] == "Content-Type"
            assert response.headers["x-content-type-options"] == "nosniff"


@pytest.mark.parametrize("content_type", ["application/json", "text/plain", "application/x-www-form-urlencoded",
                                          "application/json; charset=utf-8", "APPLICATION/JSON", None])
def test_a_bracket_bomb_is_a_400_under_any_content_type(factory, content_type):
    client = factory.token_client(factory.organisation(), "editor")
    headers = {} if content_type is None else {"Content-Type": content_type}
    for path in (f"{API}/auth/login", f"{API}/estimate/chart", f"{API}/vessels"):
        response = client.post(path, content=BOMB, headers=headers)
        assert response.status_code == 400, (path, content_type, response.status_code, response.text[:300])
        assert response.json()["errors"][0]["field"] == "body"


def test_chart_reads_with_options_store_nothing(factory, db):
    """Finding 5: a read-only token once stored a chart row per option value it asked for."""
    from safespeed.vessels.models import ChartRecord, VesselRevision

    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    viewer = factory.token_client(org, "viewer")
    url = f"{API}/vessels/{vessel['id']}/chart"

    def rows() -> int:
        db.expire_all()
        return db.scalar(select(func.count()).select_from(ChartRecord).join(VesselRevision)
                         .where(VesselRevision.vessel_id == uuid.UUID(vessel["id"])))

    default = viewer.get(url)
    assert default.status_code == 200
    stored = rows()
    assert stored <= 1
    charts = set()
    for i in range(40):
        response = viewer.get(url, params={"threshold_g": 0.5 + i / 100})
        assert response.status_code == 200
        assert response.json()["options"]["criterion"]["threshold_g"] == pytest.approx(0.5 + i / 100)
        charts.add(response.json()["digest"])
    for params in ({"mode": "jci2014"}, {"bands": "0.5,1,2"}, {"seat_impact": "false"}, {"min_speed": 7}):
        assert viewer.get(url, params=params).status_code == 200
    assert len(charts) == 40 and rows() == stored
    # The same options twice give the same bytes and ETag (computed again or kept in memory).
    again = viewer.get(url, params={"threshold_g": 0.5})
    first = viewer.get(url, params={"threshold_g": 0.5})
    assert again.content == first.content and again.headers["ETag"] == first.headers["ETag"]
    assert viewer.get(url, params={"threshold_g": 0.5}, headers={"If-None-Match": first.headers["ETag"]}).status_code == 304


def test_the_bands_query_is_capped_like_the_body(factory):
    from safespeed.vessels.schemas import MAX_BANDS

    client = factory.operator("editor")
    vessel = factory.vessel(client)
    url = f"{API}/vessels/{vessel['id']}/chart"
    bands = [round(0.25 * (i + 1), 2) for i in range(MAX_BANDS + 1)]
    within = client.get(url, params={"bands": ",".join(map(str, bands[:MAX_BANDS]))})
    assert within.status_code == 200 and len(within.json()["bands_m"]) == MAX_BANDS
    over = client.get(url, params={"bands": ",".join(map(str, bands))})
    assert over.status_code == 422 and over.headers["content-type"] == "application/problem+json"
    assert over.json()["errors"][0]["field"] == "bands" and str(MAX_BANDS) in over.json()["errors"][0]["allowed"]
    fifty_one = client.get(url, params={"bands": ",".join(["1"] * 51)})
    assert fifty_one.status_code == 422
