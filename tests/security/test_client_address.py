"""The client address the login limit counts: a forwarded address of any length is recorded (on
PostgreSQL, whose column is bounded), and forwarded headers are believed only from the configured
proxies, also under `safespeed serve` (uvicorn must not add loopback on its own)."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import httpx
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import func, select

from safespeed.accounts.models import LoginFailure
from safespeed.accounts.service import create_organisation, create_user
from safespeed.app import create_app
from safespeed.db import migrate
from tests.conftest import TEST_PASSWORD, TEST_SECRET_KEY, private_postgres_database, service_settings
from tests.faults.conftest import REPOSITORY, free_port

API = "/api/v1"


@pytest.mark.parametrize("address", ["203.0.113." + "7" * 200, "2001:db8::" + "f" * 100, "x" * 65])
def test_a_long_forwarded_address_is_counted_and_locks_out_like_any_other(address):
    with private_postgres_database() as url:
        settings = service_settings(url, forwarded_allow_ips="testclient")  # the TestClient is the proxy
        migrate(settings)
        app = create_app(settings)
        try:
            with app.state.session_factory() as db:
                org = create_organisation(db, "Proxied Ferry", "operator")
                create_user(db, org, "victim@example.test", "org_admin", TEST_PASSWORD)
                db.commit()
            headers = {"X-Forwarded-For": address}
            with TestClient(app) as client:
                statuses = [client.post(f"{API}/auth/login", headers=headers,
                                        json={"email": "victim@example.test", "password": f"guess {i}"}).status_code
                            for i in range(12)]
                right = client.post(f"{API}/auth/login", headers=headers,
                                    json={"email": "victim@example.test", "password": TEST_PASSWORD})
            limit = settings.login_max_failures_per_email
            assert statuses == [401] * limit + [429] * (12 - limit)
            assert right.status_code == 429
            with app.state.session_factory() as db:
                stored = db.scalars(select(LoginFailure.client)).all()
                assert len(stored) == limit and len(set(stored)) == 1 and len(stored[0]) <= 64
                # Two different long addresses are two different clients.
                assert db.scalar(select(func.count()).select_from(LoginFailure).where(LoginFailure.client == address[:64])) == 0
        finally:
            app.state.engine.dispose()


def _serve(tmp_path, forwarded_allow_ips: str) -> tuple[subprocess.Popen, str]:
    database_url = f"sqlite:///{tmp_path / 'serve.db'}"
    migrate(service_settings(database_url))
    port = free_port()
    env = {**os.environ, "SAFESPEED_DATABASE_URL": database_url, "SAFESPEED_ENVIRONMENT": "test",
           "SAFESPEED_SECRET_KEY": TEST_SECRET_KEY, "SAFESPEED_FORWARDED_ALLOW_IPS": forwarded_allow_ips}
    env.pop("FORWARDED_ALLOW_IPS", None)
    process = subprocess.Popen(
        [sys.executable, "-m", "safespeed.cli", "serve", "--host", "127.0.0.1", "--port", str(port), "--no-migrate"],
        cwd=REPOSITORY, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"{base}/healthz", timeout=1).status_code == 200:
                return process, base
        except httpx.TransportError:
            time.sleep(0.1)
    process.kill()
    pytest.fail("safespeed serve did not come up in 90 s")


@pytest.mark.parametrize("allow, believed", [("", False), ("192.0.2.1", False), ("127.0.0.1", True)])
def test_serve_believes_forwarded_headers_only_from_the_configured_proxies(tmp_path, allow, believed):
    process, base = _serve(tmp_path, allow)
    try:
        response = httpx.get(f"{base}/healthz", headers={"X-Forwarded-Proto": "https", "X-Forwarded-For": "198.51.100.9"})
        assert response.status_code == 200
        assert ("strict-transport-security" in response.headers) is believed
    finally:
        process.terminate()
        process.wait(timeout=15)
