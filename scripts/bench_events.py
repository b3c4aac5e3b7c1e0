"""Webhook delivery benchmark for `make bench` (scripts/bench.py imports `run`); run alone it prints a table.

10,000 events queued in the outbox of a private PostgreSQL database (on the server the tests use,
127.0.0.1:5432, dropped afterwards; SQLite if it is unreachable), spread over 1,000 vessels, for one
endpoint: a receiver on loopback that verifies every signature with the standardwebhooks library.
BENCH_EVENTS_WORKERS `safespeed deliver-events` processes (default 2, like two app processes) drain
the backlog: the rate is deliveries per second from their start to the last arrival. Then, with the
backlog gone, events are emitted live (one transaction each, 100/s for 5 s) and the delay from an
event's commit to its arrival is measured: its p99 is bounded below by the workers' poll interval
(SAFESPEED_EVENTS_WORKER_POLL_S, 1 s by default, 0.2 s here)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
import uuid
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Iterator

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_http import REPOSITORY, SECRET_KEY, _database  # noqa: E402

EVENTS = 10_000
VESSELS = 1_000
WORKERS = int(os.environ.get("BENCH_EVENTS_WORKERS", "2"))
POLL_S = 0.2
LIVE_RATE, LIVE_SECONDS = 100, 5
TARGET_RATE, TARGET_P99_S = 500.0, 1.0


class Receiver:
    def __init__(self, secret: str) -> None:
        from standardwebhooks import Webhook

        webhook = Webhook(secret)
        self.arrivals: dict[str, float] = {}
        self.bad = 0
        lock = threading.Lock()
        receiver = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args) -> None:
                pass

            def do_POST(self) -> None:
                body = self.rfile.read(int(self.headers["Content-Length"]))
                arrived = time.time()
                try:
                    payload = webhook.verify(body, dict(self.headers.items()))
                    with lock:
                        receiver.arrivals.setdefault(payload["id"], arrived)
                    code = 204
                except Exception:  # noqa: BLE001 - counted, and the sender is told
                    with lock:
                        receiver.bad += 1
                    code = 400
                self.send_response(code)
                self.send_header("Content-Length", "0")
                self.end_headers()

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/hook"

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


def _emit(db, organisation_id, vessels, count: int, per_transaction: int) -> dict[str, float]:
    """Emit `count` chart.reissued events round-robin over the vessels; returns id → commit time."""
    from safespeed.events.service import emit

    committed: dict[str, float] = {}
    pending: list[str] = []
    for i in range(count):
        vessel = vessels[i % len(vessels)]
        pending.append(str(emit(db, "chart.reissued", organisation_id=organisation_id, subject=vessel,
                                data={"vessel_id": vessel, "revision": 1 + i // len(vessels), "chart_digest": f"{i:064x}",
                                      "engine_version": "bench"})))
        if len(pending) == per_transaction or i == count - 1:
            db.commit()
            now = time.time()
            committed.update((event_id, now) for event_id in pending)
            pending = []
    return committed


@contextmanager
def _workers(url: str) -> Iterator[None]:
    env = {**os.environ, "SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": SECRET_KEY,
           "SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS": "true", "SAFESPEED_EVENTS_WORKER_POLL_S": str(POLL_S)}
    processes = [subprocess.Popen([sys.executable, "-m", "safespeed.cli", "deliver-events"], cwd=REPOSITORY, env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(WORKERS)]
    try:
        yield
    finally:
        for process in processes:
            process.terminate()
        for process in processes:
            process.wait(timeout=30)


def _wait(receiver: Receiver, ids, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not all(i in receiver.arrivals for i in ids):
        if time.monotonic() > deadline:
            raise RuntimeError(f"{sum(i in receiver.arrivals for i in ids)} of {len(ids)} events arrived in {timeout_s} s")
        time.sleep(0.05)


def measure() -> tuple[str, dict[str, float]]:
    from safespeed.accounts.service import create_organisation
    from safespeed.db import make_engine, make_session_factory
    from safespeed.events.models import WebhookEndpoint
    from safespeed.events.service import new_webhook_secret

    with _database() as (url, backend):
        engine = make_engine(url)
        with make_session_factory(engine)() as db:
            org = create_organisation(db, "Bench Ferry", "operator")
            secret = new_webhook_secret()
            receiver = Receiver(secret)
            # Straight to the table: the API's URL check refuses loopback unless configured to allow it.
            db.add(WebhookEndpoint(organisation_id=org.id, url=receiver.url, event_types_json=json.dumps(["chart.reissued"]),
                                   secret=secret, enabled=True, consecutive_failures=0, created_by="bench"))
            db.commit()
            vessels = [uuid.uuid4() for _ in range(VESSELS)]
            started = time.perf_counter()
            backlog = _emit(db, org.id, vessels, EVENTS, per_transaction=500)
            emit_s = time.perf_counter() - started
            try:
                with _workers(url):
                    t0 = time.time()
                    _wait(receiver, backlog, timeout_s=600)
                    drain_s = max(receiver.arrivals[i] for i in backlog) - t0
                    live: dict[str, float] = {}
                    for _ in range(LIVE_RATE * LIVE_SECONDS):
                        live.update(_emit(db, org.id, vessels, 1, 1))
                        time.sleep(1 / LIVE_RATE)
                    _wait(receiver, live, timeout_s=60)
            finally:
                receiver.close()
            delays = np.array([receiver.arrivals[i] - at for i, at in live.items()])
        engine.dispose()
    setup = (f"{backend}, {WORKERS} deliver-events processes, poll {POLL_S} s, {os.cpu_count()} cores shared with the receiver, "
             f"load average {os.getloadavg()[0]:.1f}")
    return setup, {
        "emit_rate": EVENTS / emit_s, "rate": EVENTS / drain_s, "p50": float(np.percentile(delays, 50)),
        "p99": float(np.percentile(delays, 99)), "bad": float(receiver.bad),
    }


def run() -> list[tuple[str, float, str]]:
    """Rows for bench.py: seconds, or rates ending in '(req/s)', counts in '(count)'."""
    _, r = measure()
    return [
        (f"events written to the outbox, {EVENTS:,} (req/s)", r["emit_rate"], "reported"),
        (f"webhooks: {EVENTS:,} queued events delivered (req/s)", r["rate"], f"≥ {TARGET_RATE:.0f}"),
        ("webhooks: live event commit → arrival p50", r["p50"], "—"),
        ("webhooks: live event commit → arrival p99", r["p99"], f"< {TARGET_P99_S * 1000:.0f} ms"),
        ("webhooks: bad signatures (count)", r["bad"], "0"),
    ]


def main() -> None:
    setup, r = measure()
    print(f"webhook delivery on loopback: {setup}")
    print(f"outbox writes: {r['emit_rate']:.0f} events/s (500 per transaction)")
    print(f"{EVENTS:,} queued events delivered: {r['rate']:.0f} /s (target ≥ {TARGET_RATE:.0f})")
    print(f"live events, commit → arrival: p50 {r['p50'] * 1000:.0f} ms, p99 {r['p99'] * 1000:.0f} ms (target < {TARGET_P99_S * 1000:.0f} ms)")
    print(f"bad signatures: {r['bad']:.0f}")


if __name__ == "__main__":
    main()
