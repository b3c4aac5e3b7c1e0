"""Webhook delivery from the outbox, at least once, with exponential backoff.

A pass claims due deliveries, sends them (signed per the Standard Webhooks specification) and records
the outcome. On PostgreSQL the claim is `SELECT … FOR UPDATE SKIP LOCKED` and the transaction stays
open across the HTTP calls: a row is locked by exactly one worker until its outcome is committed, so
any number of worker processes share the work and none sends a row another is sending; a worker that
dies loses its connection, the lock goes with it, and the row is sent again by the next (at least once:
the receiver deduplicates by webhook-id). On SQLite (one process, no row locks) the claim is a short
transaction and a process-wide lock keeps to one pass at a time; run one delivering process only.

Order: a delivery is claimed only when no earlier delivery of the same endpoint and subject (vessel)
is still pending, so each receiver gets a vessel's events in order even across retries."""

from __future__ import annotations

import datetime as dt
import logging
import random
import socket
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from urllib.parse import urlsplit

import httpx
from sqlalchemy import and_, exists, select, true, update
from sqlalchemy.exc import DBAPIError
from sqlalchemy.exc import TimeoutError as PoolTimeoutError
from sqlalchemy.orm import Session, aliased, sessionmaker
from standardwebhooks import Webhook

from .. import __version__
from ..audit.service import record
from ..db import make_engine, make_session_factory, utcnow
from ..settings import Settings
from .models import Event, WebhookDelivery, WebhookEndpoint
from .service import address_allowed

log = logging.getLogger("safespeed.events")
RESPONSE_BYTES_READ = 4096
ERROR_CHARS = 300
_SQLITE_PASS = threading.Lock()


@dataclass(frozen=True)
class Job:
    delivery_id: uuid.UUID
    endpoint_id: uuid.UUID
    attempts: int
    url: str
    secret: str
    event_id: uuid.UUID
    payload: str


@dataclass(frozen=True)
class Outcome:
    job: Job
    at: dt.datetime
    ok: bool
    status_code: int | None
    error: str | None


def backoff_s(settings: Settings, attempts: int) -> float:
    """Delay before the next attempt after `attempts` failed ones: base × 2^(n−1), capped, ±20 %
    jitter so that the retries of many deliveries do not arrive together."""
    delay = min(settings.webhook_retry_max_s, settings.webhook_retry_base_s * 2 ** min(attempts - 1, 40))
    return delay * random.uniform(0.8, 1.2)


class Sender:
    """Signs and posts. One HTTP client (connection pool, keep-alive) and a few threads per worker."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        timeout = settings.webhook_timeout_s
        self.client = httpx.Client(
            timeout=httpx.Timeout(timeout, connect=min(timeout, 5.0)),
            follow_redirects=False,
            trust_env=False,
            headers={"User-Agent": f"safespeed-webhooks/{__version__}"},
            limits=httpx.Limits(
                max_connections=2 * settings.webhook_concurrency, max_keepalive_connections=settings.webhook_concurrency
            ),
        )
        self.pool = ThreadPoolExecutor(settings.webhook_concurrency, thread_name_prefix="safespeed-webhook")

    def close(self) -> None:
        self.pool.shutdown(wait=True)
        self.client.close()

    def send_all(self, jobs: list[Job]) -> list[Outcome]:
        return list(self.pool.map(self.send, jobs)) if len(jobs) > 1 else [self.send(j) for j in jobs]

    def _refused(self, url: str) -> str | None:
        if self.settings.webhook_allow_private_networks:
            return None
        parts = urlsplit(url)
        try:
            infos = socket.getaddrinfo(
                parts.hostname, parts.port or (443 if parts.scheme == "https" else 80), type=socket.SOCK_STREAM
            )
        except OSError as exc:
            return f"cannot resolve {parts.hostname}: {exc}"
        bad = sorted({str(info[4][0]) for info in infos if not address_allowed(str(info[4][0]), False)})
        return f"refused: {parts.hostname} resolves to a non-public address ({', '.join(bad)})" if bad else None

    def send(self, job: Job) -> Outcome:
        refused = self._refused(job.url)
        if refused:
            return Outcome(job, utcnow(), False, None, refused)
        body = job.payload.encode()
        now = utcnow()
        msg_id = str(job.event_id)
        headers = {
            "content-type": "application/json",
            "webhook-id": msg_id,
            "webhook-timestamp": str(int(now.timestamp())),
            "webhook-signature": Webhook(job.secret).sign(msg_id, now, body),
        }
        deadline = time.monotonic() + self.settings.webhook_timeout_s
        try:
            with self.client.stream("POST", job.url, content=body, headers=headers) as response:
                # Read a little of the body (keeps the connection reusable), never more, never past the deadline.
                read = 0
                for chunk in response.iter_raw():
                    read += len(chunk)
                    if read > RESPONSE_BYTES_READ or time.monotonic() > deadline:
                        break
                code = response.status_code
        except httpx.HTTPError as exc:
            return Outcome(job, utcnow(), False, None, f"{type(exc).__name__}: {exc}"[:ERROR_CHARS])
        if 200 <= code < 300:
            return Outcome(job, utcnow(), True, code, None)
        reason = "redirects are not followed" if 300 <= code < 400 else "not a 2xx answer"
        return Outcome(job, utcnow(), False, code, f"HTTP {code}: {reason}")


def claim(db: Session, limit: int) -> list[Job]:
    earlier = aliased(WebhookDelivery)
    query = (
        select(
            WebhookDelivery.id,
            WebhookDelivery.endpoint_id,
            WebhookDelivery.attempts,
            WebhookEndpoint.url,
            WebhookEndpoint.secret,
            Event.id,
            Event.payload_json,
        )
        .join(WebhookEndpoint, WebhookEndpoint.id == WebhookDelivery.endpoint_id)
        .join(Event, Event.position == WebhookDelivery.event_position)
        .where(
            WebhookDelivery.status == "pending",
            WebhookDelivery.next_attempt_at <= utcnow(),
            WebhookEndpoint.enabled.is_(True),
            WebhookEndpoint.deleted_at.is_(None),
            ~exists().where(
                and_(
                    earlier.endpoint_id == WebhookDelivery.endpoint_id,
                    earlier.subject == WebhookDelivery.subject,
                    earlier.status == "pending",
                    earlier.event_position < WebhookDelivery.event_position,
                )
            ),
        )
        .order_by(WebhookDelivery.next_attempt_at, WebhookDelivery.event_position)
        .limit(limit)
        .with_for_update(of=WebhookDelivery, skip_locked=True)  # SQLite: no such clause, and none needed (see above)
    )
    return [Job(*row) for row in db.execute(query).all()]


def record_outcomes(db: Session, settings: Settings, outcomes: list[Outcome]) -> None:
    delivered, retried, failed = [], [], []
    for o in outcomes:
        attempts = o.job.attempts + 1
        row = {
            "id": o.job.delivery_id,
            "attempts": attempts,
            "last_attempt_at": o.at,
            "last_status_code": o.status_code,
            "last_error": o.error,
        }
        if o.ok:
            delivered.append({**row, "status": "delivered", "delivered_at": o.at})
        elif attempts >= settings.webhook_max_attempts:
            failed.append({**row, "status": "failed"})
        else:
            retried.append({**row, "next_attempt_at": o.at + dt.timedelta(seconds=backoff_s(settings, attempts))})
    for rows in (delivered, retried, failed):
        if rows:
            db.execute(update(WebhookDelivery), rows)
    _count_failures(db, settings, outcomes)


def _count_failures(db: Session, settings: Settings, outcomes: list[Outcome]) -> None:
    """An endpoint's run of consecutive failed attempts; long enough (in count and in time), the
    endpoint is disabled and its organisation's audit log says so. Endpoints in a fixed order, so two
    workers updating the same two endpoints cannot deadlock."""
    by_endpoint: dict[uuid.UUID, list[Outcome]] = {}
    for o in sorted(outcomes, key=lambda o: o.at):
        by_endpoint.setdefault(o.job.endpoint_id, []).append(o)
    now = utcnow()
    for endpoint_id in sorted(by_endpoint):
        results = by_endpoint[endpoint_id]
        last_ok = max((i for i, o in enumerate(results) if o.ok), default=None)
        if last_ok is None:
            db.execute(
                update(WebhookEndpoint)
                .where(WebhookEndpoint.id == endpoint_id)
                .values(consecutive_failures=WebhookEndpoint.consecutive_failures + len(results))
            )
            db.execute(
                update(WebhookEndpoint)
                .where(WebhookEndpoint.id == endpoint_id, WebhookEndpoint.failing_since.is_(None))
                .values(failing_since=results[0].at)
            )
        else:
            after = results[last_ok + 1 :]
            healthy = WebhookEndpoint.consecutive_failures != 0 if not after else true()
            # A healthy endpoint's row is not written at all: two workers would queue on its lock for nothing.
            db.execute(
                update(WebhookEndpoint)
                .where(WebhookEndpoint.id == endpoint_id, healthy)
                .values(consecutive_failures=len(after), failing_since=after[0].at if after else None)
            )
            continue
        disabled = db.execute(
            update(WebhookEndpoint)
            .where(
                WebhookEndpoint.id == endpoint_id,
                WebhookEndpoint.enabled.is_(True),
                WebhookEndpoint.consecutive_failures >= settings.webhook_disable_after_failures,
                WebhookEndpoint.failing_since <= now - dt.timedelta(seconds=settings.webhook_disable_after_s),
            )
            .values(
                enabled=False,
                disabled_at=now,
                disabled_reason=f"{settings.webhook_disable_after_failures} or more failed deliveries in a row; last: {results[-1].error}"[
                    :1000
                ],
            )
            .returning(WebhookEndpoint.organisation_id, WebhookEndpoint.consecutive_failures, WebhookEndpoint.url)
            .execution_options(synchronize_session=False)
        ).first()
        if disabled is not None:
            organisation_id, failures, url = disabled
            log.warning("webhook %s (%s) disabled after %d failed deliveries in a row", endpoint_id, url, failures)
            record(
                db,
                None,
                "webhook.disable",
                "webhook",
                endpoint_id,
                organisation_id=organisation_id,
                actor="system",
                before={"enabled": True},
                after={"enabled": False, "consecutive_failures": failures, "last_error": results[-1].error},
            )


def run_pass(session_factory: sessionmaker[Session], settings: Settings, sender: Sender) -> int:
    """Claim, send and record one batch; returns how many deliveries were attempted."""
    with session_factory() as db:
        if db.get_bind().dialect.name == "postgresql":
            jobs = claim(db, settings.webhook_batch_size)
            if not jobs:
                db.rollback()
                return 0
            outcomes = sender.send_all(jobs)  # the rows stay locked by this transaction meanwhile
            record_outcomes(db, settings, outcomes)
            db.commit()
            return len(jobs)
        with _SQLITE_PASS:
            jobs = claim(db, settings.webhook_batch_size)
            db.commit()  # SQLite's write lock is the whole database's: never hold it across HTTP calls
            if not jobs:
                return 0
            outcomes = sender.send_all(jobs)
            record_outcomes(db, settings, outcomes)
            db.commit()
            return len(jobs)


class DeliveryWorker:
    """A thread that runs passes until stopped: in each app process (started with its lifespan) and
    in `safespeed deliver-events`. Its own engine and pool (one connection, two at most), so that it
    never takes a connection a request is waiting for."""

    def __init__(self, settings: Settings, session_factory: sessionmaker[Session] | None = None) -> None:
        self.settings = settings
        self.engine = None
        if session_factory is None:
            self.engine = make_engine(settings.database_url, 1, 1)
            session_factory = make_session_factory(self.engine)
        self.session_factory = session_factory
        self.sender = Sender(settings)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self.run, name="safespeed-events", daemon=True)
        self._thread.start()

    def request_stop(self) -> None:
        """Ask the loop to end after the batch in hand (safe from a signal handler)."""
        self._stop.set()

    def stop(self, timeout_s: float | None = None) -> None:
        """End the loop after the batch in hand (bounded by the HTTP timeout), then clean up."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout_s if timeout_s is not None else self.settings.webhook_timeout_s + 5)
        self.sender.close()
        if self.engine is not None:
            self.engine.dispose()

    def run(self, *, until_idle: bool = False) -> None:
        failing = False
        while not self._stop.is_set():
            try:
                attempted = run_pass(self.session_factory, self.settings, self.sender)
                failing = False
            except (DBAPIError, PoolTimeoutError) as exc:  # the database away: keep trying, say so once per outage
                if not failing:
                    log.warning(
                        "event delivery paused, the database is unavailable (%s); retrying every %.1f s",
                        str(exc).splitlines()[0][:200],
                        self.settings.events_worker_poll_s,
                    )
                failing, attempted = True, 0
            except Exception:  # a defect: said in full, and the worker lives on
                log.exception("event delivery pass failed")
                attempted = 0
            if attempted == 0:
                if until_idle:
                    return
                self._stop.wait(self.settings.events_worker_poll_s)
