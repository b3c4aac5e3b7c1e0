"""Delivery on real PostgreSQL with committed rows, by workers on connections of their own: a receiver
that fails and then recovers gets every event exactly once per id and each vessel's events in order;
two workers never deliver the same outbox row twice (FOR UPDATE SKIP LOCKED)."""

from __future__ import annotations

import time
import uuid
from collections import Counter

from sqlalchemy import func, select

from tests.conftest import service_settings
from tests.events.conftest import FAST, add_endpoint, emit_charts, seed, session_on
from tests.events.receiver import Receiver


def _workers(url, count, **overrides):
    from safespeed.events.delivery import DeliveryWorker

    settings = service_settings(url, **{**FAST, **overrides})
    workers = [DeliveryWorker(settings) for _ in range(count)]
    for worker in workers:
        worker.start()
    return workers


def _statuses(db) -> dict[str, int]:
    from safespeed.events.models import WebhookDelivery

    return dict(db.execute(select(WebhookDelivery.status, func.count()).group_by(WebhookDelivery.status)).all())


def test_a_receiver_that_fails_then_recovers_gets_each_event_once_and_each_vessels_in_order(committed_postgres):
    receiver = Receiver(fail_first=40)
    engine, db = session_on(committed_postgres)
    workers = []
    try:
        organisation = seed(db)
        _, secret = add_endpoint(db, organisation, receiver.url("/sms"))
        receiver.secrets["/sms"] = secret
        subjects = [uuid.uuid4() for _ in range(8)]
        emitted = emit_charts(db, organisation, subjects, per_subject=5)
        workers = _workers(committed_postgres, 2, webhook_concurrency=4)
        got = receiver.wait_for("/sms", len(emitted), timeout_s=60)
        time.sleep(0.3)  # anything still to come would be a duplicate
        assert all(valid for _p, _i, valid in receiver.requests)
        assert sum(1 for _p, _i, valid in receiver.requests if valid) > len(emitted)  # the failures were retried
        assert sorted(p["id"] for p in got) == sorted(i for _s, i in emitted)
        assert max(receiver.acknowledged.values()) == 1  # each id acknowledged once: no row sent after success
        for subject in subjects:
            sent = [i for s, i in emitted if s == subject]
            arrived = [p["id"] for p in got if p["data"]["vessel_id"] == str(subject)]
            assert arrived == sent, f"vessel {subject}: events out of order"
        db.expire_all()
        assert _statuses(db) == {"delivered": len(emitted)}
    finally:
        for worker in workers:
            worker.stop()
        db.close()
        engine.dispose()
        receiver.close()


def test_two_workers_on_separate_connections_never_deliver_the_same_row_twice(committed_postgres):
    receiver = Receiver(delay_s=0.002)
    engine, db = session_on(committed_postgres)
    workers = []
    try:
        organisation = seed(db)
        paths = ("/one", "/two")
        for path in paths:
            _, receiver.secrets[path] = add_endpoint(db, organisation, receiver.url(path))
        emitted = emit_charts(db, organisation, [uuid.uuid4() for _ in range(60)], per_subject=3)
        workers = _workers(committed_postgres, 2)
        for path in paths:
            receiver.wait_for(path, len(emitted), timeout_s=90)
        time.sleep(0.3)
        requests = Counter((path, msg_id) for path, msg_id, _valid in receiver.requests)
        assert len(requests) == 2 * len(emitted)
        assert max(requests.values()) == 1, [k for k, n in requests.items() if n > 1][:5]
        db.expire_all()
        assert _statuses(db) == {"delivered": 2 * len(emitted)}
    finally:
        for worker in workers:
            worker.stop()
        db.close()
        engine.dispose()
        receiver.close()
