"""One organisation's hostile receiver (issue 26, 1): it trickles its answer one byte a second and never
finishes the headers. Each attempt to it ends at the deadline and is recorded as a failed timeout, and
no other organisation's webhook waits for it meanwhile (SQLite and PostgreSQL); on PostgreSQL, behind a
real server, twenty "send again"s of the delivery in flight answer at once while login and the briefing
keep answering."""

from __future__ import annotations

import statistics
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from sqlalchemy import select

from tests.conftest import TEST_PASSWORD, exship1_vessel_body, service_settings
from tests.events.conftest import FAST, add_endpoint, emit_charts, seed, session_on, wait_until
from tests.events.receiver import Receiver
from tests.faults.conftest import Server, servers  # noqa: F401 - the fixture

DEADLINE_S = 3.0


def _failed(db, urls: list[str]) -> list[tuple[int, int | None, str]]:
    """(attempts, last status code, last error) of the endpoints' failed deliveries."""
    from safespeed.events.models import WebhookDelivery, WebhookEndpoint

    rows = db.execute(
        select(WebhookDelivery.attempts, WebhookDelivery.last_status_code, WebhookDelivery.last_error)
        .join(WebhookEndpoint, WebhookEndpoint.id == WebhookDelivery.endpoint_id)
        .where(WebhookEndpoint.url.in_(urls), WebhookDelivery.status == "failed")
    ).all()
    db.rollback()  # SQLite: a transaction holds the write lock, the worker's too
    return [tuple(row) for row in rows]


def _beside_trickles(url: str, slow_paths: tuple[str, ...], *, same_organisation: bool, **settings) -> Receiver:
    """Trickling endpoints with four deliveries each, and a fast endpoint of their organisation or of
    another: four events to the fast one while the trickles are in flight must each arrive within a second,
    and the trickles' attempts must end at the deadline, recorded as failed timeouts. The receiver, closed,
    tells the rest."""
    from safespeed.events.delivery import DeliveryWorker

    receiver = Receiver(trickle=slow_paths)
    engine, db = session_on(url)
    worker = None
    try:
        slow = seed(db)
        fast = slow if same_organisation else seed(db)
        for path in slow_paths:
            add_endpoint(db, slow, receiver.url(path))
        _, receiver.secrets["/fast"] = add_endpoint(db, fast, receiver.url("/fast"))
        emit_charts(db, slow, [uuid.uuid4() for _ in range(4)], per_subject=1)
        worker = DeliveryWorker(service_settings(url, **{**FAST, "webhook_timeout_s": DEADLINE_S, "webhook_max_attempts": 1,
                                                         "webhook_concurrency": 4, **settings}))
        worker.start()
        wait_until(lambda: len(receiver.trickling) >= len(slow_paths), 10, "the slow receivers got nothing")
        late = []
        for _ in range(4):  # across the slow attempts' whole deadline
            sent_s = time.monotonic()
            [(_subject, event_id)] = emit_charts(db, fast, [uuid.uuid4()], per_subject=1)
            key = ("/fast", event_id)
            wait_until(lambda key=key: key in receiver.arrived_s, 10, "the fast endpoint's webhook never came")
            late.append(receiver.arrived_s[key] - sent_s)
            time.sleep(max(0.0, sent_s + 0.7 - time.monotonic()))
        assert max(late) < 1.0, late

        slow_urls = [receiver.url(p) for p in slow_paths]
        wait_until(lambda: len(_failed(db, slow_urls)) >= len(slow_paths), 3 * DEADLINE_S,
                   "the slow attempts did not end at their deadline")
        for attempts, status_code, error in _failed(db, slow_urls):
            assert attempts == 1 and status_code is None, error
            assert error.startswith(f"timeout: no answer within {DEADLINE_S:g} s"), error
        wait_until(lambda: len(receiver.trickled) >= len(slow_paths), 5, "the receiver was not hung up on")
        # Held from the request to the hang-up: never past the deadline, and not cut long before it. The
        # deadline counts from the attempt's start, which a loaded machine's connect can put 0.5 s before
        # the receiver sees the request (a clean-clone CI run held them 2.46-2.97 s).
        assert all(0.6 * DEADLINE_S < held_s < DEADLINE_S + 0.5 for _path, held_s in receiver.trickled), receiver.trickled
        return receiver
    finally:
        receiver.close()  # first: it ends the trickles, which an old worker would wait for
        if worker is not None:
            worker.stop()
        db.close()
        engine.dispose()


def test_trickling_receivers_are_cut_at_the_deadline_and_no_other_organisations_webhook_waits(committed_database):
    # Four slots, three the slow organisation's at most: without that share its three endpoints would fill them all.
    receiver = _beside_trickles(committed_database, ("/slow0", "/slow1", "/slow2"), same_organisation=False,
                                webhook_concurrency_per_organisation=3)
    assert receiver.most_trickling <= 3


def test_a_trickling_endpoint_holds_its_share_and_no_other_endpoint_of_its_organisation_waits(committed_database):
    # Four slots, two the slow endpoint's at most: without that share its backlog would fill them all.
    receiver = _beside_trickles(committed_database, ("/slow",), same_organisation=True,
                                webhook_concurrency_per_endpoint=2)
    assert receiver.most_trickling <= 2


@pytest.fixture
def slow_receiver_env(monkeypatch):
    # Cheap argon2: the test measures waiting for locks and connections, not hashing.
    for name, value in {"SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS": "true", "SAFESPEED_EVENTS_WORKER_POLL_S": "0.05",
                        "SAFESPEED_WEBHOOK_RETRY_BASE_S": "0.05", "SAFESPEED_WEBHOOK_RETRY_MAX_S": "0.2",
                        "SAFESPEED_PASSWORD_HASH_TIME_COST": "1", "SAFESPEED_PASSWORD_HASH_MEMORY_KIB": "1024"}.items():
        monkeypatch.setenv(name, value)


def _p99(seconds: list[float]) -> float:
    return statistics.quantiles(seconds, n=100, method="inclusive")[98]


def test_send_again_of_a_delivery_in_flight_answers_at_once_and_login_and_the_briefing_keep_answering(
    committed_postgres, slow_receiver_env, servers  # noqa: F811 - the fixture
):
    from safespeed.accounts.service import create_user
    from safespeed.events.models import WebhookDelivery

    receiver = Receiver(trickle=("/slow",))
    engine, db = session_on(committed_postgres)
    try:
        organisation = seed(db)
        email = f"admin-{uuid.uuid4().hex[:8]}@example.test"
        create_user(db, organisation, email, "org_admin", TEST_PASSWORD)
        db.commit()
        endpoint, _secret = add_endpoint(db, organisation, receiver.url("/slow"))
        server = Server(committed_postgres)  # one process: the pool and the worker every request here meets
        servers.append(server)
        server.start()

        def logged_in() -> httpx.Client:
            client = httpx.Client(base_url=server.base_url, timeout=5)
            response = client.post("/api/v1/auth/login", json={"email": email, "password": TEST_PASSWORD})
            assert response.status_code == 200, response.text
            client.headers["X-CSRF-Token"] = response.json()["csrf_token"]
            return client

        admin = logged_in()
        vessel = admin.post("/api/v1/vessels", json=exship1_vessel_body())
        assert vessel.status_code == 201, vessel.text
        briefing = f"/api/v1/vessels/{vessel.json()['id']}/briefing?hs=1.0"
        assert admin.get(briefing).status_code == 200  # its chart computed and stored before the measuring
        emit_charts(db, organisation, [uuid.UUID(vessel.json()["id"])], per_subject=1)
        wait_until(lambda: receiver.trickling, 15, "the delivery was not sent")
        in_flight = set(receiver.trickling)
        delivery_id = db.scalar(select(WebhookDelivery.id).where(WebhookDelivery.endpoint_id == endpoint.id))
        send_again = f"/api/v1/webhooks/{endpoint.id}/deliveries/{delivery_id}/retry"

        clients = [logged_in() for _ in range(20)]
        start = threading.Barrier(len(clients) + 2)

        def answer(call) -> tuple[int | None, float]:
            began = time.monotonic()
            try:
                code = call().status_code
            except httpx.TimeoutException:  # no answer in 5 s: as bad as a 503, and the test stays short
                code = None
            return code, time.monotonic() - began

        def again(client: httpx.Client) -> tuple[int | None, float]:
            start.wait()
            return answer(lambda: client.post(send_again))

        def timed(call, count: int) -> list[tuple[int | None, float]]:
            start.wait()
            answers: list[tuple[int | None, float]] = []
            for _ in range(count):
                answers.append(answer(call))
                if answers[-1][0] is None:
                    break
            return answers

        login_client = httpx.Client(base_url=server.base_url, timeout=5)
        try:
            with ThreadPoolExecutor(len(clients) + 2) as pool:
                retried = [pool.submit(again, client) for client in clients]
                logins = pool.submit(timed, lambda: login_client.post(
                    "/api/v1/auth/login", json={"email": email, "password": TEST_PASSWORD}), 40)
                briefings = pool.submit(timed, lambda: admin.get(briefing), 40)
                retried_answers = [f.result() for f in retried]
                login_answers, briefing_answers = logins.result(), briefings.result()
        finally:
            for client in (*clients, admin, login_client):
                client.close()
        assert in_flight <= set(receiver.trickling)  # the burst met the attempt in flight
        assert [code for code, _s in retried_answers] == [200] * len(clients), retried_answers
        assert max(s for _c, s in retried_answers) < 2.0, retried_answers
        for answers in (login_answers, briefing_answers):
            assert {code for code, _s in answers} == {200}, answers
            assert _p99([s for _c, s in answers]) < 0.5, sorted(s for _c, s in answers)[-5:]
    finally:
        receiver.close()
        db.close()
        engine.dispose()
