"""/verify is rate-limited per client, and the limit holds across app processes: two uvicorn workers
on one PostgreSQL database, hammered in parallel, answer at most the limit with a lookup."""

from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest

from .conftest import Server

LIMIT = 60  # Settings.verify_max_requests_per_client
WINDOW_S = 60
SQLITE = pytest.mark.parametrize("database", ["sqlite"], indirect=True)


@SQLITE
def test_verify_is_refused_with_retry_after_past_the_limit_and_other_clients_are_not(factory, settings):
    client = factory.anonymous()
    statuses = [client.get(f"/api/v1/verify/JCI-2026-{i:06d}").status_code for i in range(settings.verify_max_requests_per_client + 5)]
    assert statuses == [404] * settings.verify_max_requests_per_client + [429] * 5
    refused = client.get("/api/v1/verify/JCI-2026-000001")
    assert refused.headers["content-type"] == "application/problem+json" and 1 <= int(refused.headers["Retry-After"]) <= 61


def test_the_verify_limit_holds_across_two_worker_processes(fresh_database, servers):
    server = Server(fresh_database, workers=2)
    servers.append(server)
    server.start(timeout_s=120)
    attempts = 3 * LIMIT

    def lookup(i: int) -> int:
        with httpx.Client(timeout=30) as client:  # a new connection each: spread over both workers
            return client.get(f"{server.base_url}/api/v1/verify/JCI-2026-{i:06d}").status_code

    # The limit counts per fixed minute: start the burst early in one, so that it does not straddle
    # two (each of which would rightly allow LIMIT lookups).
    if WINDOW_S - time.time() % WINDOW_S < 40:
        time.sleep(WINDOW_S - time.time() % WINDOW_S + 0.2)
    window = time.time() // WINDOW_S
    with ThreadPoolExecutor(max_workers=12) as pool:
        statuses = Counter(pool.map(lookup, range(attempts), timeout=120))
    assert time.time() // WINDOW_S == window, "the burst took longer than a minute on this machine"
    assert statuses == {404: LIMIT, 429: attempts - LIMIT}, statuses
