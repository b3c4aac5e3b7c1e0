"""/verify is rate-limited per client, the limit holds across app processes (two uvicorn workers on one
PostgreSQL database, hammered in parallel, answer at most the limit plus what refilled during the burst),
and the answer does not depend on where in time a burst falls."""

from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from fastapi.testclient import TestClient

from safespeed.accounts import ratelimit
from safespeed.problems import Problem

from .conftest import Server

LIMIT = 60  # Settings.verify_max_requests_per_client
WINDOW_S = 60
SQLITE = pytest.mark.parametrize("database", ["sqlite"], indirect=True)


@SQLITE
def test_verify_is_refused_with_retry_after_past_the_limit_and_other_clients_are_not(factory, settings, app):
    client = factory.anonymous()
    limit = settings.verify_max_requests_per_client
    started_s = time.monotonic()
    statuses = [client.get(f"/api/v1/verify/JCI-2026-{i:06d}").status_code for i in range(limit + 5)]
    refused = client.get("/api/v1/verify/JCI-2026-000001")
    refilled = int((time.monotonic() - started_s) * limit / settings.verify_window_s)
    assert statuses[:limit] == [404] * limit and statuses.count(404) <= limit + refilled, statuses
    assert refused.status_code == 429 or refilled
    assert refused.headers["content-type"] == "application/problem+json" and 1 <= int(refused.headers["Retry-After"]) <= 2
    with TestClient(app, client=("192.0.2.99", 4711)) as other:
        assert other.get("/api/v1/verify/JCI-2026-000001").status_code == 404


class Clock:
    def __init__(self, now_s: float) -> None:
        self.now_s = now_s

    def time(self) -> float:
        return self.now_s


def _burst(db, clock: Clock, at_s: float, count: int) -> int:
    clock.now_s = at_s
    taken = 0
    for _ in range(count):
        try:
            ratelimit.hit(db, "verify", "192.0.2.7", LIMIT, WINDOW_S)
            taken += 1
        except Problem as refused:
            assert refused.status == 429
    return taken


@pytest.mark.parametrize("offset_s", [0.0, 29.5, 59.95])
def test_a_burst_gets_the_same_answer_wherever_it_falls(db, monkeypatch, offset_s):
    """Two bursts a tenth of a second apart get the limit once, whether or not a minute begins between
    them (fixed one-minute windows let the second through whole when it did)."""
    clock = Clock(0.0)
    monkeypatch.setattr(ratelimit.time, "time", clock.time)
    start_s = 1_800_000_000.0 + offset_s
    first = _burst(db, clock, start_s, LIMIT + 5)
    second = _burst(db, clock, start_s + 0.1, LIMIT)
    assert (first, second) == (LIMIT, 0)
    # The bucket refills at LIMIT per WINDOW_S: one more a second, and all of them after a window.
    assert _burst(db, clock, start_s + 3.05, 10) == 3
    assert _burst(db, clock, start_s + 3.05 + WINDOW_S, LIMIT + 1) == LIMIT


def test_a_refused_request_tells_when_the_next_is_let_in(db, monkeypatch):
    clock = Clock(1_800_000_000.0)
    monkeypatch.setattr(ratelimit.time, "time", clock.time)
    _burst(db, clock, clock.now_s, LIMIT)
    with pytest.raises(Problem) as refused:
        ratelimit.hit(db, "verify", "192.0.2.7", LIMIT, WINDOW_S)
    wait_s = int(refused.value.headers["Retry-After"])
    assert wait_s == 1
    assert _burst(db, clock, clock.now_s + wait_s, 2) == 1


def test_the_verify_limit_holds_across_two_worker_processes(fresh_database, servers):
    server = Server(fresh_database, workers=2)
    servers.append(server)
    server.start(timeout_s=120)
    attempts = 3 * LIMIT

    def lookup(i: int) -> int:
        with httpx.Client(timeout=30) as client:  # a new connection each: spread over both workers
            return client.get(f"{server.base_url}/api/v1/verify/JCI-2026-{i:06d}").status_code

    started_s = time.monotonic()
    with ThreadPoolExecutor(max_workers=12) as pool:
        statuses = Counter(pool.map(lookup, range(attempts), timeout=120))
    refilled = int((time.monotonic() - started_s) * LIMIT / WINDOW_S) + 1
    assert set(statuses) == {404, 429}, statuses
    assert LIMIT <= statuses[404] <= LIMIT + refilled, (statuses, refilled)
