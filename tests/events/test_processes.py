"""Real processes, in the fault tests' style: two app processes (uvicorn, two workers, each with its
delivery worker from the lifespan) share one outbox and never deliver a row twice; `safespeed
deliver-events` killed with SIGKILL in the middle of deliveries loses nothing (its locked rows are
sent again by the next worker, and the receiver, deduplicating by webhook-id, processes each once)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import uuid
from collections import Counter

import pytest
from sqlalchemy import func, select

from tests.conftest import TEST_SECRET_KEY
from tests.events.conftest import add_endpoint, emit_charts, seed, session_on, wait_until
from tests.events.receiver import Receiver
from tests.faults.conftest import REPOSITORY, Server, servers  # noqa: F401 - the fixture


@pytest.fixture
def fast_env(monkeypatch):
    for name, value in {"SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS": "true", "SAFESPEED_EVENTS_WORKER_POLL_S": "0.05",
                        "SAFESPEED_WEBHOOK_RETRY_BASE_S": "0.05", "SAFESPEED_WEBHOOK_RETRY_MAX_S": "0.2",
                        "SAFESPEED_WEBHOOK_CONCURRENCY": "4"}.items():
        monkeypatch.setenv(name, value)


def _delivered(db) -> int:
    from safespeed.events.models import WebhookDelivery

    db.expire_all()
    return db.scalar(select(func.count()).select_from(WebhookDelivery).where(WebhookDelivery.status == "delivered"))


def test_two_app_processes_share_the_outbox_and_never_deliver_a_row_twice(committed_postgres, fast_env, servers):
    receiver = Receiver(delay_s=0.002)
    engine, db = session_on(committed_postgres)
    try:
        organisation = seed(db)
        _, receiver.secrets["/sms"] = add_endpoint(db, organisation, receiver.url("/sms"))
        emitted = emit_charts(db, organisation, [uuid.uuid4() for _ in range(50)], per_subject=4)
        server = Server(committed_postgres, workers=2)
        servers.append(server)
        server.start()
        receiver.wait_for("/sms", len(emitted), timeout_s=90)
        wait_until(lambda: _delivered(db) == len(emitted), 30, "deliveries not all recorded")
        time.sleep(0.3)
        requests = Counter(msg_id for _path, msg_id, _valid in receiver.requests)
        assert set(requests) == {i for _s, i in emitted}
        assert max(requests.values()) == 1, [i for i, n in requests.items() if n > 1][:5]
        assert all(valid for _p, _i, valid in receiver.requests)
        # Stopped with SIGTERM, the workers end with the app (the lifespan stops them).
        server.stop()
        assert server.process.returncode == 0, server.log()
    finally:
        db.close()
        engine.dispose()
        receiver.close()


def _deliver_events(url: str, *args: str) -> subprocess.Popen:
    env = {**os.environ, "SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": TEST_SECRET_KEY}
    return subprocess.Popen([sys.executable, "-m", "safespeed.cli", "deliver-events", *args], cwd=REPOSITORY, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)


def test_a_delivery_worker_killed_mid_delivery_loses_nothing(committed_postgres, fast_env):
    receiver = Receiver(delay_s=0.25)  # slow, so that deliveries are in flight when the worker dies
    engine, db = session_on(committed_postgres)
    worker = None
    try:
        organisation = seed(db)
        _, receiver.secrets["/sms"] = add_endpoint(db, organisation, receiver.url("/sms"))
        emitted = emit_charts(db, organisation, [uuid.uuid4() for _ in range(12)], per_subject=3)
        worker = _deliver_events(committed_postgres)
        wait_until(lambda: len(receiver.requests) >= 6, 30, "the worker sent nothing")
        os.killpg(worker.pid, signal.SIGKILL)
        worker.wait(timeout=10)
        in_flight = len(receiver.requests)
        assert _delivered(db) < len(emitted)
        # A new worker picks up what the dead one held (its locks went with its connection).
        again = _deliver_events(committed_postgres, "--until-idle")
        output, _ = again.communicate(timeout=120)
        assert again.returncode == 0, output.decode()
        time.sleep(0.4)  # the receiver finishes the requests the dead worker had left hanging
        assert _delivered(db) == len(emitted)
        processed = receiver.processed_ids("/sms")
        assert sorted(processed) == sorted(i for _s, i in emitted)  # every event, each processed once
        sent = Counter(msg_id for _p, msg_id, _v in receiver.requests)
        assert sum(sent.values()) > len(emitted) and in_flight < sum(sent.values())  # some were sent twice: the kill was mid-delivery
        for subject in {s for s, _i in emitted}:
            order = [i for s, i in emitted if s == subject]
            assert [i for i in processed if i in order] == order
    finally:
        if worker is not None and worker.poll() is None:
            os.killpg(worker.pid, signal.SIGKILL)
        db.close()
        engine.dispose()
        receiver.close()
