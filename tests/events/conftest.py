"""Events tests: the app with webhooks to loopback allowed and fast retries; a loopback receiver; and
committed PostgreSQL databases of their own for the tests where workers on other connections (or
other processes) must see what was written."""

from __future__ import annotations

import time
import uuid
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import pytest

from tests.conftest import TEST_PASSWORD, private_postgres_database, service_settings
from tests.events.receiver import Receiver

FAST = {
    "webhook_allow_private_networks": True,
    "webhook_retry_base_s": 0.05,
    "webhook_retry_max_s": 0.2,
    "webhook_timeout_s": 5.0,
    "events_worker_poll_s": 0.05,
}


@pytest.fixture
def settings(database):
    return service_settings(database.url.render_as_string(hide_password=False), **FAST)


@pytest.fixture
def receiver() -> Iterator[Receiver]:
    made = Receiver()
    yield made
    made.close()


@pytest.fixture
def committed_postgres() -> Iterator[str]:
    """A new migrated PostgreSQL database whose rows are really committed; dropped afterwards."""
    from safespeed.db import migrate

    with private_postgres_database() as url:
        migrate(service_settings(url))
        yield url


@pytest.fixture(params=["sqlite", "postgres"])
def committed_database(request, tmp_path) -> Iterator[str]:
    """A new migrated database on each backend whose rows are really committed (workers read them on
    connections of their own)."""
    from safespeed.db import migrate

    if request.param == "postgres":
        yield request.getfixturevalue("committed_postgres")
        return
    url = f"sqlite:///{tmp_path / 'safespeed.db'}"
    migrate(service_settings(url))
    yield url


def session_on(url: str):
    """An engine of its own on the database and a session on it: (engine, session)."""
    from safespeed.db import make_engine, make_session_factory

    engine = make_engine(url)
    return engine, make_session_factory(engine)()


def in_own_thread(function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """function(*args) in a thread of its own. One that starts an event loop (asyncio.run) cannot run in a
    thread that has one running already, and Playwright's sync API keeps one running in the main thread
    for the rest of the session once a browser test has run."""
    with ThreadPoolExecutor(1) as pool:
        return pool.submit(function, *args, **kwargs).result()


def wait_until(condition: Callable[[], object], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.02)


def seed(db, kind: str = "operator"):
    from safespeed.accounts.service import create_organisation

    org = create_organisation(db, f"{kind} {uuid.uuid4().hex[:8]}", kind)
    db.commit()
    return org


def add_endpoint(db, organisation, url: str, event_types=("chart.reissued",)):
    """A webhook endpoint through the service, as an administrator of the organisation would make it."""
    from safespeed.accounts.service import create_user, principal_for_user
    from safespeed.events.service import create_webhook

    user = create_user(db, organisation, f"admin-{uuid.uuid4().hex[:8]}@example.test", "org_admin", TEST_PASSWORD)
    settings = service_settings(db.get_bind().url.render_as_string(hide_password=False), **FAST)
    return create_webhook(db, principal_for_user(user), url, list(event_types), settings)


def emit_charts(db, organisation, subjects: list[uuid.UUID], per_subject: int) -> list[tuple[uuid.UUID, str]]:
    """chart.reissued events, interleaved across subjects, one transaction each; returns (subject, event id) in order."""
    from safespeed.events.service import emit

    made = []
    for i in range(per_subject):
        for subject in subjects:
            event_id = emit(db, "chart.reissued", organisation_id=organisation.id, subject=subject,
                            data={"vessel_id": subject, "revision": i + 1, "chart_digest": f"{i:064x}", "engine_version": "test"})
            db.commit()
            made.append((subject, str(event_id)))
    return made
