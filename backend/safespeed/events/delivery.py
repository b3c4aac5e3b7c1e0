"""Webhook delivery from the outbox, at least once, with exponential backoff.

A worker leases what is due: one short transaction marks each row with a claim token and a lease end
(the attempt's deadline and LEASE_MARGIN_S to record its outcome) and commits. The attempts then run
with no transaction open and no row locked, and their outcomes are recorded by another short
transaction, on rows that still carry their token. So no request ("send again", deleting an endpoint)
ever waits for an HTTP call, and no database connection is held across one. A worker that dies leaves
its rows leased; they are due again when the lease ends (at least once: the receiver deduplicates by
webhook-id). Any number of workers in any number of processes share the outbox: a leased row is
claimed by no one else (PostgreSQL: the claim locks with SKIP LOCKED, so claims never wait for each
other; SQLite: the claim's few statements hold the database's write lock).

Every attempt has one hard deadline over all of it (webhook_timeout_s): resolving the host,
connecting, TLS, sending, the answer's headers and the bit of its body read. Attempts run side by side
as tasks of the worker's own event loop, and a slot is refilled as soon as an attempt ends, so a slow
receiver holds its own slots only; and it holds few: at most webhook_concurrency_per_endpoint attempts
to one endpoint and webhook_concurrency_per_organisation to one organisation's endpoints are in flight,
counted over every worker (the leases), whatever their backlog.

Order: a delivery is claimed only when no earlier delivery of the same endpoint and subject (vessel)
is still pending, so each receiver gets a vessel's events in order even across retries."""

from __future__ import annotations

import asyncio
import datetime as dt
import ipaddress
import logging
import random
import socket
import threading
import uuid
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TypeVar, cast
from urllib.parse import urlsplit

import httpx
from sqlalchemy import Table, and_, bindparam, case, exists, func, or_, select, true, update
from sqlalchemy.exc import DBAPIError
from sqlalchemy.exc import TimeoutError as PoolTimeoutError
from sqlalchemy.orm import Session, aliased, sessionmaker
from standardwebhooks import Webhook

from .. import __version__
from ..audit.service import record
from ..db import UTCDateTime, make_engine, make_session_factory, utcnow
from ..settings import Settings
from .models import Event, WebhookDelivery, WebhookEndpoint
from .sealing import InvalidToken, unseal
from .service import public_address, webhook_host

log = logging.getLogger("safespeed.events")
RESPONSE_BYTES_READ = 4096
ERROR_CHARS = 300
LEASE_MARGIN_S = 15.0
T = TypeVar("T")


@dataclass(frozen=True)
class Job:
    delivery_id: uuid.UUID
    endpoint_id: uuid.UUID
    attempts: int
    url: str
    secret: str | None
    """None: it cannot be unsealed with the keys the settings list."""
    event_id: uuid.UUID
    payload: str
    token: uuid.UUID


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
    """Signs and posts, each attempt within its deadline. Made in the worker's event loop, whose HTTP
    client it holds."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        timeout = settings.webhook_timeout_s
        self.client = httpx.AsyncClient(
            timeout=httpx.Timeout(timeout, connect=min(timeout, 5.0)),
            follow_redirects=False,
            trust_env=False,
            headers={"User-Agent": f"safespeed-webhooks/{__version__}"},
            # No keep-alive: connections are to addresses (pinned), and one made under one host's TLS name
            # must not carry another host's request to the same address.
            limits=httpx.Limits(max_connections=settings.webhook_concurrency, max_keepalive_connections=0),
        )

    async def aclose(self) -> None:
        await self.client.aclose()

    async def attempt(self, job: Job) -> Outcome:
        deadline_s = self.settings.webhook_timeout_s
        try:
            async with asyncio.timeout(deadline_s):
                ok, code, error = await self._post(job)
        except TimeoutError:
            ok, code, error = False, None, f"timeout: no answer within {deadline_s:g} s (connect, headers and body)"
        except Exception as exc:  # a defect: said in full, and the attempt a failure (retried as any other)
            log.exception("webhook attempt %s failed", job.delivery_id)
            ok, code, error = False, None, f"internal error: {type(exc).__name__}"
        return Outcome(job, utcnow(), ok, code, error)

    async def _addresses(self, url: str) -> list[ipaddress.IPv4Address | ipaddress.IPv6Address] | str:
        """The addresses to connect to, resolved once here and each checked; a string: why none. The
        refusal names no address (the delivery log is the organisation's, the addresses are ours)."""
        parts = urlsplit(url)
        try:
            host, literal = webhook_host(parts.hostname or "")
        except ValueError:
            return "refused: not a valid host name"
        if literal is not None:
            addresses = [literal]
        else:
            try:
                infos = await asyncio.get_running_loop().getaddrinfo(
                    host, parts.port or (443 if parts.scheme == "https" else 80), type=socket.SOCK_STREAM
                )
            except OSError as exc:
                return f"cannot resolve {host}: {exc.strerror or type(exc).__name__}"
            addresses = list(dict.fromkeys(ipaddress.ip_address(str(i[4][0]).split("%", 1)[0]) for i in infos))
        if not self.settings.webhook_allow_private_networks and not all(public_address(a) for a in addresses):
            return (
                f"refused: {host} is not a public address"
                if literal
                else f"refused: {host} resolves to a non-public address"
            )
        return addresses

    async def _post(self, job: Job) -> tuple[bool, int | None, str | None]:
        if job.secret is None:
            return False, None, "the signing secret cannot be unsealed with the keys in SAFESPEED_WEBHOOK_SECRET_KEYS"
        addresses = await self._addresses(job.url)
        if isinstance(addresses, str):
            return False, None, addresses
        body = job.payload.encode()
        now = utcnow()
        msg_id = str(job.event_id)
        parts = urlsplit(job.url)
        host, literal = webhook_host(parts.hostname or "")
        named = f"[{host}]" if ":" in host else host
        headers = {
            "host": named if parts.port is None else f"{named}:{parts.port}",
            "content-type": "application/json",
            "webhook-id": msg_id,
            "webhook-timestamp": str(int(now.timestamp())),
            "webhook-signature": Webhook(job.secret).sign(msg_id, now, body),
        }
        # TLS names (SNI) and verifies the host; the connection goes to a checked address, never to what a
        # second lookup (DNS rebinding) would say.
        extensions = {"sni_hostname": host} if parts.scheme == "https" and literal is None else {}
        failure = "no address"
        for address in addresses:
            try:
                async with self.client.stream(
                    "POST",
                    httpx.URL(job.url).copy_with(host=str(address)),
                    content=body,
                    headers=headers,
                    extensions=extensions,
                ) as response:
                    # A little of the body, never more.
                    read = 0
                    async for chunk in response.aiter_raw():
                        read += len(chunk)
                        if read > RESPONSE_BYTES_READ:
                            break
                    code = response.status_code
                break
            except httpx.ConnectError as exc:  # the next checked address, if there is one
                failure = f"{type(exc).__name__}: {exc}"
            except httpx.HTTPError as exc:
                return False, None, f"{type(exc).__name__}: {exc}"[:ERROR_CHARS]
        else:
            return False, None, failure[:ERROR_CHARS]
        if 200 <= code < 300:
            return True, code, None
        reason = "redirects are not followed" if 300 <= code < 400 else "not a 2xx answer"
        return False, code, f"HTTP {code}: {reason}"


def _leased(now: dt.datetime):
    return and_(WebhookDelivery.claimed_until.is_not(None), WebhookDelivery.claimed_until > now)


def _live_endpoint():
    return and_(WebhookEndpoint.enabled.is_(True), WebhookEndpoint.deleted_at.is_(None))


def claim(db: Session, settings: Settings, limit: int) -> list[Job]:
    """Lease up to `limit` due deliveries, within each endpoint's and organisation's share of the
    attempts in flight (the caller commits). In each endpoint's and organisation's ranking the leased
    rows come first, so those in flight use up the share before anything due is counted."""
    now = utcnow()
    leased = _leased(now)
    earlier = aliased(WebhookDelivery)
    blocked = exists().where(
        and_(
            earlier.endpoint_id == WebhookDelivery.endpoint_id,
            earlier.subject == WebhookDelivery.subject,
            earlier.status == "pending",
            earlier.event_position < WebhookDelivery.event_position,
        )
    )
    live = (
        select(
            WebhookDelivery.id,
            WebhookDelivery.next_attempt_at,
            WebhookDelivery.event_position,
            WebhookEndpoint.organisation_id,
            leased.label("leased"),
            func.row_number()
            .over(
                partition_by=WebhookDelivery.endpoint_id,
                order_by=(case((leased, 0), else_=1), WebhookDelivery.next_attempt_at, WebhookDelivery.event_position),
            )
            .label("endpoint_rank"),
        )
        .join(WebhookEndpoint, WebhookEndpoint.id == WebhookDelivery.endpoint_id)
        .where(
            WebhookDelivery.status == "pending",
            _live_endpoint(),
            or_(leased, and_(WebhookDelivery.next_attempt_at <= now, ~blocked)),
        )
        .subquery()
    )
    shared = (
        select(
            live.c.id,
            live.c.leased,
            live.c.next_attempt_at,
            live.c.event_position,
            func.row_number()
            .over(
                partition_by=live.c.organisation_id,
                order_by=(case((live.c.leased, 0), else_=1), live.c.next_attempt_at, live.c.event_position),
            )
            .label("organisation_rank"),
        )
        .where(live.c.endpoint_rank <= settings.webhook_concurrency_per_endpoint)
        .subquery()
    )
    due = db.scalars(
        select(shared.c.id)
        .where(shared.c.organisation_rank <= settings.webhook_concurrency_per_organisation, ~shared.c.leased)
        .order_by(shared.c.next_attempt_at, shared.c.event_position)
        .limit(limit)
    ).all()
    if not due:
        return []
    # Rows another worker leased meanwhile are no longer pending-and-unleased; rows it is leasing now are skipped.
    ids = db.scalars(
        select(WebhookDelivery.id)
        .where(WebhookDelivery.id.in_(due), WebhookDelivery.status == "pending", ~leased)
        .with_for_update(skip_locked=True)  # SQLite: no such clause, and none needed (see above)
    ).all()
    if not ids:
        return []
    token = uuid.uuid4()
    db.execute(
        update(WebhookDelivery)
        .where(WebhookDelivery.id.in_(ids))
        .values(
            claim_token=token,
            claimed_until=now + dt.timedelta(seconds=settings.webhook_timeout_s + LEASE_MARGIN_S),
            send_again=False,
        )
        .execution_options(synchronize_session=False)
    )
    rows = db.execute(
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
        .where(WebhookDelivery.id.in_(ids))
        .order_by(WebhookDelivery.next_attempt_at, WebhookDelivery.event_position)
    ).all()
    return [Job(*row[:4], _unsealed(settings, row[4]), *row[5:], token=token) for row in rows]


def _unsealed(settings: Settings, sealed: str) -> str | None:
    try:
        return unseal(settings, sealed)
    except InvalidToken:  # sealed under a key no longer listed: this endpoint's attempts fail, no one else's
        return None


def in_flight(db: Session) -> bool:
    """Whether any delivery of a live endpoint is leased (by a worker, or by one that died)."""
    return bool(
        db.scalar(
            select(
                exists().where(
                    WebhookDelivery.status == "pending",
                    _leased(utcnow()),
                    WebhookEndpoint.id == WebhookDelivery.endpoint_id,
                    _live_endpoint(),
                )
            )
        )
    )


def record_outcomes(db: Session, settings: Settings, outcomes: list[Outcome]) -> None:
    """The attempts' outcomes, each on its row if the row still carries the attempt's lease (a row whose
    endpoint was deleted meanwhile does not). A row asked to be sent again during the attempt stays
    pending, due now."""
    rows = []
    for o in outcomes:
        attempts = o.job.attempts + 1
        if o.ok:
            status, next_at = "delivered", o.at
        elif attempts >= settings.webhook_max_attempts:
            status, next_at = "failed", o.at
        else:
            status, next_at = "pending", o.at + dt.timedelta(seconds=backoff_s(settings, attempts))
        rows.append(
            {
                "b_id": o.job.delivery_id,
                "b_token": o.job.token,
                "b_attempts": attempts,
                "b_at": o.at,
                "b_code": o.status_code,
                "b_error": o.error,
                "b_status": status,
                "b_next": next_at,
                "b_delivered": o.at if o.ok else None,
            }
        )
    table = cast(Table, WebhookDelivery.__table__)  # Core: one UPDATE per row, each with its own WHERE
    again = table.c.send_again.is_(True)
    at = bindparam("b_at", type_=UTCDateTime())
    db.execute(
        update(table)
        .where(table.c.id == bindparam("b_id"), table.c.claim_token == bindparam("b_token"))
        .values(
            attempts=bindparam("b_attempts"),
            last_attempt_at=at,
            last_status_code=bindparam("b_code"),
            last_error=bindparam("b_error"),
            status=case((again, "pending"), else_=bindparam("b_status")),
            next_attempt_at=case((again, at), else_=bindparam("b_next", type_=UTCDateTime())),
            delivered_at=func.coalesce(bindparam("b_delivered", type_=UTCDateTime()), table.c.delivered_at),
            claim_token=None,
            claimed_until=None,
            send_again=False,
        ),
        rows,
    )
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


class DeliveryWorker:
    """Delivers until stopped, in a thread (each app process starts one with its lifespan) or in the
    caller's (`safespeed deliver-events`). Its own engine and pool (one connection, two at most), used
    by one thread of its own, so that it never takes a connection a request is waiting for and its
    event loop keeps timing the attempts while the database answers."""

    def __init__(self, settings: Settings, session_factory: sessionmaker[Session] | None = None) -> None:
        self.settings = settings
        self.engine = None
        if session_factory is None:
            self.engine = make_engine(settings.database_url, 1, 1)
            session_factory = make_session_factory(self.engine)
        self.session_factory = session_factory
        self._stop = threading.Event()
        self._wake: tuple[asyncio.AbstractEventLoop, asyncio.Event] | None = None
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self.run, name="safespeed-events", daemon=True)
        self._thread.start()

    def request_stop(self) -> None:
        """Stop taking new deliveries, end when those in flight have (safe from a signal handler)."""
        self._stop.set()
        wake = self._wake
        if wake is not None:
            try:
                wake[0].call_soon_threadsafe(wake[1].set)
            except RuntimeError:  # the loop has just ended
                pass

    def stop(self, timeout_s: float | None = None) -> None:
        """Stop, wait for the attempts in flight (each ends by its deadline), then clean up."""
        self.request_stop()
        if self._thread is not None:
            self._thread.join(timeout_s if timeout_s is not None else self.settings.webhook_timeout_s + 5)
        if self.engine is not None:
            self.engine.dispose()

    def run(self, *, until_idle: bool = False) -> None:
        """Deliver until stopped; until_idle: until nothing is due and nothing is in flight anywhere
        (a dead worker's leases are waited out)."""
        asyncio.run(self._deliver(until_idle))

    def _step(self, outcomes: list[Outcome], limit: int) -> list[Job]:
        """Record what ended and lease up to `limit` more: one transaction."""
        with self.session_factory() as db:
            if outcomes:
                record_outcomes(db, self.settings, outcomes)
            jobs = claim(db, self.settings, limit) if limit > 0 else []
            db.commit()
            return jobs

    def _in_flight(self) -> bool:
        with self.session_factory() as db:
            return in_flight(db)

    async def _deliver(self, until_idle: bool) -> None:
        loop = asyncio.get_running_loop()
        woken = asyncio.Event()
        self._wake = (loop, woken)
        if self._stop.is_set():
            woken.set()
        database = ThreadPoolExecutor(1, thread_name_prefix="safespeed-events-db")

        async def in_database(work: Callable[..., T], *args: object) -> T:
            return await loop.run_in_executor(database, work, *args)

        sender = Sender(self.settings)
        attempts: set[asyncio.Task[Outcome]] = set()
        finished: list[Outcome] = []
        failing = False
        try:
            while True:
                stopping = self._stop.is_set()
                claimed = 0
                idle = False
                try:
                    free = 0 if stopping else self.settings.webhook_concurrency - len(attempts)
                    if finished or free > 0:
                        for job in await in_database(self._step, finished, free):
                            attempts.add(asyncio.create_task(sender.attempt(job)))
                            claimed += 1
                        finished = []
                    idle = until_idle and not attempts and not claimed and not await in_database(self._in_flight)
                    failing = False
                except (DBAPIError, PoolTimeoutError) as exc:  # the database away: keep trying, say so once per outage
                    if not failing:
                        log.warning(
                            "event delivery paused, the database is unavailable (%s); retrying every %.1f s",
                            str(exc).splitlines()[0][:200],
                            self.settings.events_worker_poll_s,
                        )
                    failing = True
                except Exception:  # a defect: said in full, and the worker lives on
                    log.exception("event delivery failed")
                # Stopping with outcomes unrecorded (the database away): their leases run out, they go again.
                if (stopping or idle) and not attempts:
                    return
                if attempts:
                    done, _ = await asyncio.wait(
                        attempts, timeout=self.settings.events_worker_poll_s, return_when=asyncio.FIRST_COMPLETED
                    )
                    attempts -= done
                    finished += [task.result() for task in done]
                else:
                    try:
                        await asyncio.wait_for(woken.wait(), self.settings.events_worker_poll_s)
                    except TimeoutError:
                        pass
        finally:
            for task in attempts:
                task.cancel()
            await sender.aclose()
            database.shutdown(wait=True)
            self._wake = None
