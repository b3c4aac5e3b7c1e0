"""Faults against real processes on a private PostgreSQL: the server killed with SIGKILL in the middle
of a burst of writes loses no acknowledged write and leaves nothing half made; a stopped database
makes /readyz and the API answer 503 problem+json, and both recover by themselves when it returns;
concurrent editors with one If-Match over real HTTP: exactly one wins."""

from __future__ import annotations

import threading
import time

import httpx
from sqlalchemy import create_engine, text

from tests.conftest import exship1_vessel_body
from tests.faults.conftest import Server, seed_token

API = "/api/v1"
WRITERS = 6


def _body(name: str, rows: int) -> dict:
    body = exship1_vessel_body(name=name, registration_number=None)
    body["seat_rows"] = [{"label": f"r{i}", "seats": 1 + i, "position": {"ref": "ss", "value": 2.0 + 0.7 * i}} for i in range(rows)]
    return body


def _writer(base_url: str, headers: dict, number: int, acked: dict, stop: threading.Event) -> None:
    """Create vessels, edit them and submit some, recording each write the server acknowledged."""
    with httpx.Client(base_url=base_url, headers=headers, timeout=10) as client:
        i = 0
        while not stop.is_set():
            i += 1
            try:
                rows = 1 + (number + i) % 8
                created = client.post(f"{API}/vessels", json=_body(f"w{number}-{i}", rows))
                if created.status_code != 201:
                    continue
                vessel_id = created.json()["id"]
                acked["revisions"].append((vessel_id, 1, f"w{number}-{i}", rows))
                etag = created.headers["ETag"]
                for edit in range(2, 4):
                    rows = 1 + (rows + edit) % 8
                    name = f"w{number}-{i} edit {edit}"
                    patched = client.patch(f"{API}/vessels/{vessel_id}", json=_body(name, rows), headers={"If-Match": etag})
                    if patched.status_code != 200:
                        break
                    acked["revisions"].append((vessel_id, edit, name, rows))
                    etag = patched.headers["ETag"]
                if i % 2:
                    submitted = client.post(f"{API}/vessels/{vessel_id}/submissions", json={})
                    if submitted.status_code == 201:
                        acked["submissions"].append((submitted.json()["id"], vessel_id, submitted.json()["revision"]))
            except httpx.TransportError:
                return  # the server is gone


def _assert_nothing_half_made(database_url: str) -> None:
    engine = create_engine(database_url)
    try:
        with engine.connect() as db:
            broken_current = db.execute(text(
                "SELECT v.id FROM vessels v WHERE v.current_revision_number <> "
                "(SELECT max(r.number) FROM vessel_revisions r WHERE r.vessel_id = v.id) "
                "OR NOT EXISTS (SELECT 1 FROM vessel_revisions r WHERE r.vessel_id = v.id)")).all()
            assert broken_current == [], "vessels whose current revision is missing"
            gaps = db.execute(text(
                "SELECT vessel_id FROM vessel_revisions GROUP BY vessel_id HAVING count(*) <> max(number)")).all()
            assert gaps == [], "revision numbers with gaps"
            rowless = db.execute(text(
                "SELECT r.id FROM vessel_revisions r WHERE NOT EXISTS (SELECT 1 FROM seat_rows s WHERE s.revision_id = r.id)")).all()
            assert rowless == [], "revisions without seat rows"
            ragged = db.execute(text(
                "SELECT revision_id FROM seat_rows GROUP BY revision_id HAVING count(*) <> max(position_index) + 1")).all()
            assert ragged == [], "revisions with missing seat rows"
            orphans = db.execute(text(
                "SELECT s.id FROM submissions s LEFT JOIN vessel_revisions r ON r.id = s.revision_id "
                "LEFT JOIN charts c ON c.id = s.chart_id WHERE r.id IS NULL OR c.id IS NULL OR NOT r.locked "
                "OR c.revision_id <> r.id")).all()
            assert orphans == [], "submissions without their locked revision or chart"
            unaudited = db.execute(text(
                "SELECT v.id FROM vessels v WHERE NOT EXISTS (SELECT 1 FROM audit_log a "
                "WHERE a.entity_id = CAST(v.id AS TEXT) AND a.action = 'vessel.create')")).all()
            assert unaudited == [], "vessels whose creation is not in the audit log"
    finally:
        engine.dispose()


def test_kill_9_during_a_write_burst_loses_no_acknowledged_write(fresh_database, servers):
    secret = seed_token(fresh_database)
    headers = {"Authorization": f"Bearer {secret}"}
    server = Server(fresh_database, workers=2)
    servers.append(server)
    server.start()
    acked: dict[str, list] = {"revisions": [], "submissions": []}
    stop = threading.Event()
    threads = [threading.Thread(target=_writer, args=(server.base_url, headers, n, acked, stop)) for n in range(WRITERS)]
    for thread in threads:
        thread.start()
    deadline = time.monotonic() + 30
    while len(acked["revisions"]) < 40 and time.monotonic() < deadline:
        time.sleep(0.05)
    server.kill9()  # mid-burst: the writers still have requests in flight
    stop.set()
    for thread in threads:
        thread.join(timeout=20)
    assert len(acked["revisions"]) >= 40 and acked["submissions"], "the burst did not get going"

    _assert_nothing_half_made(fresh_database)
    restarted = Server(fresh_database, workers=1)
    servers.append(restarted)
    restarted.start()
    with httpx.Client(base_url=restarted.base_url, headers=headers, timeout=10) as client:
        for vessel_id, number, name, rows in acked["revisions"]:
            revision = client.get(f"{API}/vessels/{vessel_id}/revisions/{number}")
            assert revision.status_code == 200, (vessel_id, number, revision.text)
            assert revision.json()["name"] == name and len(revision.json()["seat_rows"]) == rows
        for submission_id, vessel_id, number in acked["submissions"]:
            submission = client.get(f"{API}/submissions/{submission_id}").json()
            assert (submission["vessel_id"], submission["revision"], submission["status"]) == (vessel_id, number, "submitted")
            chart = client.get(f"{API}/vessels/{vessel_id}/chart", params={"revision": number})
            assert chart.status_code == 200 and chart.json()["digest"] == submission["chart_digest"]
    # The servers' own logs (access log included) never carry the bearer token.
    assert "POST /api/v1/vessels" in server.log() and secret not in server.log() + restarted.log()


def test_a_stopped_database_is_503_and_service_recovers_by_itself(private_postgres, fresh_database, servers):
    headers = {"Authorization": f"Bearer {seed_token(fresh_database)}"}
    server = Server(fresh_database, workers=1)
    servers.append(server)
    server.start()
    with httpx.Client(base_url=server.base_url, headers=headers, timeout=20) as client:
        assert client.get("/readyz").status_code == 200
        created = client.post(f"{API}/vessels", json=_body("before the outage", 3))
        assert created.status_code == 201
        vessel_id = created.json()["id"]
        chart_url = f"{API}/vessels/{vessel_id}/chart"
        estimate = {k: v for k, v in _body("estimate", 3).items() if k in ("particulars", "seat_rows")}
        # Twice each: the second is answered from the warm cache (a token lookup and one chart query).
        charts = [client.get(chart_url) for _ in range(2)]
        estimates = [client.post(f"{API}/estimate/chart", json=estimate) for _ in range(2)]
        assert {r.status_code for r in charts + estimates} == {200}
        assert charts[0].content == charts[1].content and estimates[0].content == estimates[1].content

        private_postgres.stop()
        try:
            for method, path, body in (("GET", "/readyz", None), ("GET", f"{API}/vessels", None),
                                       ("GET", chart_url, None), ("POST", f"{API}/estimate/chart", estimate),
                                       ("POST", f"{API}/vessels", _body("during the outage", 2))):
                started = time.monotonic()
                response = client.request(method, path, json=body)
                assert response.status_code == 503, (path, response.status_code, response.text[:300])
                assert response.headers["content-type"] == "application/problem+json"
                assert response.json()["status"] == 503 and response.headers.get("Retry-After")
                assert time.monotonic() - started < 15, f"{path} took too long to give up"
            assert client.get("/healthz").status_code == 200  # the process itself is fine
        finally:
            private_postgres.start()

        deadline = time.monotonic() + 30
        while client.get("/readyz").status_code != 200:
            assert time.monotonic() < deadline, "the service did not recover after the database came back"
            time.sleep(0.5)
        vessels = client.get(f"{API}/vessels").json()
        assert [v["name"] for v in vessels["items"]] == ["before the outage"]
        for _ in range(2):  # the pool's dead connections are dropped and made anew
            assert client.get(chart_url).content == charts[0].content
            assert client.post(f"{API}/estimate/chart", json=estimate).content == estimates[0].content
        assert client.post(f"{API}/vessels", json=_body("after the outage", 2)).status_code == 201
    assert "Traceback" not in server.log()


def test_concurrent_editors_over_http_exactly_one_wins(fresh_database, servers):
    headers = {"Authorization": f"Bearer {seed_token(fresh_database)}"}
    server = Server(fresh_database, workers=2)
    servers.append(server)
    server.start()
    editors, rounds = 4, 8
    with httpx.Client(base_url=server.base_url, headers=headers, timeout=20) as setup:
        vessel = setup.post(f"{API}/vessels", json=_body("contested", 3))
        url = f"{API}/vessels/{vessel.json()['id']}"
        for attempt in range(rounds):
            etag = setup.get(url).headers["ETag"]
            barrier = threading.Barrier(editors)
            results: list[tuple[int, str]] = []

            def edit(n: int) -> None:
                with httpx.Client(base_url=server.base_url, headers=headers, timeout=20) as client:
                    client.get("/healthz")  # connect before the barrier, so the PATCHes leave together
                    barrier.wait()
                    response = client.patch(url, json={"name": f"editor {n} round {attempt}"}, headers={"If-Match": etag})
                    results.append((response.status_code, f"editor {n} round {attempt}"))

            threads = [threading.Thread(target=edit, args=(n,)) for n in range(editors)]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join(timeout=30)
            statuses = sorted(status for status, _ in results)
            assert statuses == [200] + [412] * (editors - 1), statuses
            winner = next(name for status, name in results if status == 200)
            assert setup.get(url).json()["name"] == winner
        revisions = setup.get(f"{url}/revisions").json()
        assert [r["number"] for r in revisions["items"]] == list(range(1, rounds + 2))
