"""The login limit holds against parallel guesses on PostgreSQL (real concurrent clients, one app, many
threads), and a client address of any length is counted like any other."""

from __future__ import annotations

import threading
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import pytest
from fastapi.testclient import TestClient

from safespeed.accounts import service as accounts_service
from safespeed.accounts.service import create_organisation, create_user
from safespeed.app import create_app
from safespeed.db import migrate
from tests.conftest import TEST_PASSWORD, private_postgres_database, service_settings

API = "/api/v1"
PARALLEL = 40


@pytest.fixture
def postgres_app():
    with private_postgres_database() as url:
        settings = service_settings(url)
        migrate(settings)
        app = create_app(settings)
        with app.state.session_factory() as db:
            org = create_organisation(db, "Raced Ferry", "operator")
            create_user(db, org, "target@example.test", "org_admin", TEST_PASSWORD)
            db.commit()
        yield app, settings
        app.state.engine.dispose()


@pytest.fixture
def password_checks(monkeypatch) -> Counter:
    """Counts the real password verifications (the thing the limit exists to bound)."""
    checks: Counter = Counter()
    lock = threading.Lock()
    real = accounts_service.verify_password

    def counted(password_hash, password):
        with lock:
            checks["n"] += 1
        return real(password_hash, password)

    monkeypatch.setattr(accounts_service, "verify_password", counted)
    return checks


def _parallel_logins(app, bodies: list[dict]) -> list[int]:
    barrier = threading.Barrier(len(bodies), timeout=30)

    def attempt(body: dict) -> int:
        with TestClient(app) as client:
            barrier.wait()
            return client.post(f"{API}/auth/login", json=body).status_code

    with ThreadPoolExecutor(max_workers=len(bodies)) as pool:
        return list(pool.map(attempt, bodies, timeout=120))


def test_forty_parallel_guesses_for_one_email_check_at_most_the_limit(postgres_app, password_checks):
    app, settings = postgres_app
    statuses = _parallel_logins(app, [{"email": "Target@Example.test", "password": f"guess {i}"} for i in range(PARALLEL)])
    assert password_checks["n"] <= settings.login_max_failures_per_email, (password_checks, Counter(statuses))
    assert Counter(statuses) == Counter({401: password_checks["n"], 429: PARALLEL - password_checks["n"]})  # 0 checks is allowed
    # Parallel refusals may have cost the attacker guesses, never given extra ones: guessing on one
    # at a time reaches exactly the limit, and then the right password is refused like a wrong one.
    with TestClient(app) as client:
        for i in range(settings.login_max_failures_per_email + 1):
            if client.post(f"{API}/auth/login", json={"email": "target@example.test", "password": f"more {i}"}).status_code == 429:
                break
        assert password_checks["n"] == settings.login_max_failures_per_email
        right = client.post(f"{API}/auth/login", json={"email": "target@example.test", "password": TEST_PASSWORD})
        wrong = client.post(f"{API}/auth/login", json={"email": "target@example.test", "password": "still guessing"})
    assert right.status_code == wrong.status_code == 429
    assert right.headers["content-type"] == wrong.headers["content-type"] and len(right.content) == len(wrong.content)


def test_forty_parallel_guesses_from_one_client_check_at_most_its_limit(postgres_app, password_checks):
    app, settings = postgres_app
    limit = settings.login_max_failures_per_client
    statuses = _parallel_logins(app, [{"email": f"victim{i}@example.test", "password": "Winter2026!"} for i in range(PARALLEL)])
    assert password_checks["n"] <= limit, (password_checks, Counter(statuses))
    assert Counter(statuses)[429] == PARALLEL - password_checks["n"]
