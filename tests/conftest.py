"""Shared fixtures: the service on SQLite and on PostgreSQL, every test in a transaction that is
rolled back, and factories for organisations, users, tokens and vessels.

PostgreSQL: a private database per test session (CREATE DATABASE safespeed_test_<random> next to
`test` on 127.0.0.1:5432, migrated with Alembic, dropped at the end), so that parallel runs never
meet. It is never skipped: unreachable PostgreSQL fails the tests that need it."""

from __future__ import annotations

import os
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import pytest
from sqlalchemy import Engine, create_engine, text
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, sessionmaker

TEST_SECRET_KEY = "test-secret-key-that-is-long-enough-0123456789"
TEST_PASSWORD = "correct horse battery staple"
POSTGRES_ADMIN_URLS = (
    os.environ.get("SAFESPEED_TEST_POSTGRES_URL", ""),
    "postgresql+psycopg://postgres@127.0.0.1:5432/test",
    "postgresql+psycopg://root@127.0.0.1:5432/test",
)


def service_settings(database_url: str, **overrides: Any):
    from safespeed.settings import Settings

    return Settings(
        environment="test",
        secret_key=TEST_SECRET_KEY,
        database_url=database_url,
        session_cookie_secure=False,
        # Cheap argon2 in tests: the cost is a setting, the algorithm and code path are the real ones.
        password_hash_time_cost=1,
        password_hash_memory_kib=1024,
        **overrides,
    )


def _postgres_admin_url() -> str:
    errors = []
    for url in filter(None, POSTGRES_ADMIN_URLS):
        engine = create_engine(url, connect_args={"connect_timeout": 5})
        try:
            with engine.connect():
                return url
        except Exception as exc:  # noqa: BLE001 - every failure is reported below
            errors.append(f"{make_url(url).render_as_string()}: {str(exc).splitlines()[0]}")
        finally:
            engine.dispose()
    pytest.fail("PostgreSQL is needed for these tests and is unreachable:\n" + "\n".join(errors), pytrace=False)


@pytest.fixture(scope="session")
def sqlite_database(tmp_path_factory) -> Iterator[Engine]:
    from safespeed.db import make_engine, migrate

    url = f"sqlite:///{tmp_path_factory.mktemp('sqlite') / 'safespeed-test.db'}"
    migrate(service_settings(url))
    engine = make_engine(url)
    yield engine
    engine.dispose()


@contextmanager
def private_postgres_database() -> Iterator[str]:
    """A new, empty PostgreSQL database of our own, dropped afterwards; yields its URL."""
    admin_url = _postgres_admin_url()
    name = f"safespeed_test_{uuid.uuid4().hex[:12]}"
    admin = create_engine(admin_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.execute(text(f'CREATE DATABASE "{name}"'))
    try:
        yield make_url(admin_url).set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as connection:
            connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


@pytest.fixture(scope="session")
def postgres_url() -> Iterator[str]:
    from safespeed.db import migrate

    with private_postgres_database() as url:
        migrate(service_settings(url))
        yield url


@pytest.fixture(params=["sqlite", "postgres"])
def empty_database_url(request, tmp_path) -> Iterator[str]:
    """An unmigrated database for tests that commit for real (CLI, concurrency), on both backends."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'safespeed.db'}"
        return
    with private_postgres_database() as url:
        yield url


@pytest.fixture(scope="session")
def postgres_database(postgres_url) -> Iterator[Engine]:
    from safespeed.db import make_engine

    engine = make_engine(postgres_url)
    yield engine
    engine.dispose()


@pytest.fixture(params=["sqlite", "postgres"])
def database(request) -> Engine:
    """The parametrised backend: every test using it runs on SQLite and on PostgreSQL."""
    return request.getfixturevalue(f"{request.param}_database")


@pytest.fixture
def db_connection(database: Engine):
    connection = database.connect()
    transaction = connection.begin()
    yield connection
    transaction.rollback()
    connection.close()


@pytest.fixture
def session_factory(db_connection) -> sessionmaker[Session]:
    # Commits inside the app release a SAVEPOINT; the outer transaction is rolled back after the test.
    return sessionmaker(bind=db_connection, join_transaction_mode="create_savepoint", expire_on_commit=False)


@pytest.fixture
def settings(database: Engine):
    return service_settings(database.url.render_as_string(hide_password=False))


@pytest.fixture(scope="session")
def child_processes_ready() -> None:
    """The chart engine's and the renderer's processes of this test process started and loaded, as a
    server's are before its /readyz says ready (they serve every app of the process)."""
    from safespeed.reports.sheets import RENDER_PROCESS
    from safespeed.vessels.charts import COMPUTE

    COMPUTE.start()
    RENDER_PROCESS.start()
    deadline = time.monotonic() + 120
    while not (COMPUTE.is_ready() and RENDER_PROCESS.is_ready()):
        assert time.monotonic() < deadline, "the chart engine's or the renderer's process did not get ready"
        time.sleep(0.05)


@pytest.fixture
def app(settings, session_factory, child_processes_ready):
    from safespeed.app import create_app

    return create_app(settings, session_factory=session_factory)


@pytest.fixture
def db(session_factory) -> Iterator[Session]:
    session = session_factory()
    yield session
    session.close()


@dataclass
class Account:
    email: str
    role: str
    organisation: Any
    password: str = TEST_PASSWORD


def exship1_vessel_body(**overrides: Any) -> dict[str, Any]:
    """Validation vessel exship1 with its six published seat rows."""
    body = {
        "name": "Exship One",
        "registration_number": "123-4567",
        "gross_tonnage": 19.0,
        "hull_type_note": "planing monohull",
        "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0},
        "seat_rows": [
            {"label": f"row {i + 1}", "seats": 6, "position": {"ref": "ss", "value": ss}}
            for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))
        ],
    }
    body.update(overrides)
    return body


@dataclass
class Factory:
    """Makes data through the services (accounts) and the API (everything a user does)."""

    app: Any
    db: Session
    _clients: list = field(default_factory=list)

    def organisation(self, kind: str = "operator", name: str | None = None):
        from safespeed.accounts.service import create_organisation

        org = create_organisation(self.db, name or f"{kind} {uuid.uuid4().hex[:8]}", kind)
        self.db.commit()
        return org

    def user(self, organisation=None, role: str = "org_admin", email: str | None = None) -> Account:
        from safespeed.accounts.service import create_user

        organisation = organisation or self.organisation()
        email = email or f"{role}-{uuid.uuid4().hex[:8]}@example.test"
        create_user(self.db, organisation, email, role, TEST_PASSWORD)
        self.db.commit()
        return Account(email, role, organisation)

    def anonymous(self):
        from fastapi.testclient import TestClient

        client = TestClient(self.app)
        self._clients.append(client)
        return client

    def login(self, account: Account):
        """A browser-like client: session cookie, and the CSRF header on every request."""
        client = self.anonymous()
        response = client.post("/api/v1/auth/login", json={"email": account.email, "password": account.password})
        assert response.status_code == 200, response.text
        client.headers["X-CSRF-Token"] = response.json()["csrf_token"]
        return client

    def operator(self, role: str = "org_admin", organisation=None):
        return self.login(self.user(organisation or self.organisation("operator"), role))

    def reviewer(self):
        return self.login(self.user(self.organisation("inspector"), "reviewer"))

    def token(self, organisation, role: str = "viewer") -> str:
        from safespeed.accounts.service import create_token

        _token, secret = create_token(self.db, None, organisation, f"token {uuid.uuid4().hex[:6]}", role)
        self.db.commit()
        return secret

    def token_client(self, organisation, role: str = "viewer"):
        client = self.anonymous()
        client.headers["Authorization"] = f"Bearer {self.token(organisation, role)}"
        return client

    def vessel(self, client, **overrides: Any) -> dict[str, Any]:
        response = client.post("/api/v1/vessels", json=exship1_vessel_body(**overrides))
        assert response.status_code == 201, response.text
        return response.json()

    def approved_vessel(self, client, reviewer) -> tuple[dict[str, Any], dict[str, Any]]:
        vessel = self.vessel(client)
        submission = client.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={})
        assert submission.status_code == 201, submission.text
        approved = reviewer.post(f"/api/v1/submissions/{submission.json()['id']}/approve", json={})
        assert approved.status_code == 200, approved.text
        return vessel, approved.json()

    def close(self) -> None:
        for client in self._clients:
            client.close()


def deployed_app(database_url: str, **settings: Any) -> Iterator[Factory]:
    """The application as `safespeed serve` makes it, over a migrated database: its own engines and
    request-path reads, not the tests' rolled-back transaction."""
    from safespeed.app import create_app

    app = create_app(service_settings(database_url, **settings))
    db = app.state.session_factory()
    made = Factory(app, db)
    yield made
    made.close()
    db.close()
    app.state.engine.dispose()


@pytest.fixture
def factory(app, db) -> Iterator[Factory]:
    made = Factory(app, db)
    yield made
    made.close()
