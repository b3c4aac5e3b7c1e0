"""Health, readiness, database outages, size limits, headers, configuration."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from safespeed.app import create_app
from tests.conftest import service_settings

UNREACHABLE_DATABASES = [
    "postgresql+psycopg://postgres@127.0.0.1:1/safespeed",
    "sqlite:////nonexistent-directory/safespeed.db",
]


def test_healthz_and_readyz(factory):
    client = factory.anonymous()
    assert client.get("/healthz").json()["status"] == "ok"
    assert client.get("/readyz").json() == {"status": "ready"}


@pytest.mark.parametrize("starting", ["COMPUTE", "RENDER_PROCESS"])
def test_readyz_is_503_until_the_engine_and_the_renderer_processes_have_loaded(factory, monkeypatch, starting):
    """A proxy sends a new process nothing before its chart engine and renderer are loaded: the first
    chart and the first sheet of a new process waited a second or more for that."""
    import functools
    import time

    from safespeed.processes import ChildProcess
    from safespeed.reports import sheets
    from safespeed.vessels import charts

    loading = ChildProcess(0, ready=functools.partial(time.sleep, 2))
    monkeypatch.setattr(charts if starting == "COMPUTE" else sheets, starting, loading)
    client = factory.anonymous()
    loading.start()
    try:
        ready = client.get("/readyz")
        assert ready.status_code == 503 and ready.headers["content-type"] == "application/problem+json"
        assert ready.headers["Retry-After"] == "1" and "starting" in ready.json()["detail"]
        deadline = time.monotonic() + 60
        while not loading.is_ready():
            assert time.monotonic() < deadline
            time.sleep(0.05)
        assert client.get("/readyz").json() == {"status": "ready"}
    finally:
        loading._executor().shutdown(wait=True)


@pytest.mark.parametrize("database_url", UNREACHABLE_DATABASES, ids=["postgres", "sqlite"])
def test_an_unreachable_database_is_503_not_500(database_url):
    with TestClient(create_app(service_settings(database_url))) as client:
        assert client.get("/healthz").status_code == 200
        ready = client.get("/readyz")
        assert ready.status_code == 503 and ready.headers["content-type"] == "application/problem+json"
        for response in (
            client.get("/api/v1/vessels", headers={"Authorization": "Bearer sst_whatever"}),
            client.post("/api/v1/auth/login", json={"email": "a@example.test", "password": "x"}),
            client.get("/api/v1/verify/JCI-2026-000001"),
        ):
            assert response.status_code == 503, response.text
            assert response.headers["content-type"] == "application/problem+json"
            assert response.headers["Retry-After"]


def test_the_real_engine_path_serves_when_the_database_is_there(settings, database):
    # Without the test's session factory: the app makes its own engine from the URL.
    with TestClient(create_app(settings)) as client:
        assert client.get("/readyz").status_code == 200


# The size limit, the security headers and the depth limit at every depth are tests/security's
# (test_headers_and_limits.py); here only what an operator sees of the bracket bomb.
def test_deeply_nested_json_is_a_400_naming_the_body(factory):
    client = factory.operator()
    response = client.post("/api/v1/vessels", content=b"[" * 100_000 + b"]" * 100_000, headers={"content-type": "application/json"})
    assert response.status_code == 400 and response.headers["content-type"] == "application/problem+json"
    assert response.json()["errors"] == [
        {"field": "body", "message": "JSON nested too deeply", "allowed": "at most 32 levels of nesting",
         "code": "too_long", "params": {"max_depth": 32}}
    ]
    assert client.get("/api/v1/vessels").json()["total"] == 0


def test_openapi_and_docs_are_served(factory):
    client = factory.anonymous()
    spec = client.get("/api/v1/openapi.json").json()
    assert "/api/v1/vessels/{vessel_id}/chart" in spec["paths"] and "/api/v1/verify/{number}" in spec["paths"]
    assert client.get("/api/docs").status_code == 200


def test_the_default_secret_key_is_refused_outside_development():
    from pydantic import ValidationError

    from safespeed.settings import Settings

    with pytest.raises(ValidationError, match="SAFESPEED_SECRET_KEY"):
        Settings(environment="production")
    assert Settings(environment="development").environment == "development"


def test_lost_postgres_connections_are_replaced_by_themselves(postgres_url):
    """The server drops every connection (a restart, a failover): the next requests still succeed."""
    from sqlalchemy import create_engine, text
    from sqlalchemy.engine import make_url

    app = create_app(service_settings(postgres_url))
    with TestClient(app) as client:
        assert client.get("/readyz").status_code == 200
        assert client.get("/api/v1/verify/JCI-1999-000001").status_code == 404
        name = make_url(postgres_url).database
        killer = create_engine(make_url(postgres_url).set(database="test"), isolation_level="AUTOCOMMIT")
        with killer.connect() as connection:
            killed = connection.execute(
                text("SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity WHERE datname = :name AND pid <> pg_backend_pid()"),
                {"name": name},
            ).scalar()
        killer.dispose()
        assert killed >= 1
        assert client.get("/readyz").status_code == 200
        assert client.get("/api/v1/verify/JCI-1999-000001").status_code == 404
    app.state.engine.dispose()


def test_a_serving_process_freezes_what_startup_made_out_of_the_collector(tmp_path):
    """A full collection over the loaded app held the event loop 130-290 ms (the chart route's p99);
    a serving app's startup collects once and freezes the survivors. Run in a process of its own."""
    import subprocess
    import sys

    script = f"""
import gc
from fastapi.testclient import TestClient
from safespeed.app import create_app
from safespeed.processes import GC_THRESHOLDS
from tests.conftest import service_settings
assert gc.get_freeze_count() == 0
with TestClient(create_app(service_settings("sqlite:///{tmp_path}/db.sqlite"))):
    print(gc.get_freeze_count(), gc.get_threshold() == GC_THRESHOLDS)
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=True)
    frozen, thresholds = out.stdout.split()
    assert int(frozen) > 100_000 and thresholds == "True", out.stdout
