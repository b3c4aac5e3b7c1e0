"""Emitting events (the outbox), the feed, and managing webhooks. Delivery lives in delivery.py.

Tenancy: an event belongs to the operator's organisation; events of submissions and approvals are
also visible to the inspection body's organisations (their reviewers see every submission, so they
see its events). Nothing else is visible across organisations."""

from __future__ import annotations

import base64
import ipaddress
import json
import secrets
import socket
import uuid
from collections.abc import Sequence
from typing import Any, get_args
from urllib.parse import urlsplit

import idna
from sqlalchemy import ColumnElement, func, insert, or_, select, update
from sqlalchemy.orm import Session

from ..accounts.models import Organisation
from ..accounts.principal import Principal
from ..audit.service import record
from ..db import utcnow
from ..problems import conflict, forbidden, invalid, not_found
from ..settings import Settings
from .models import Event, EventCounter, WebhookDelivery, WebhookEndpoint
from .schemas import DATA_MODELS, EVENT_MODELS, EVENT_TYPES
from .sealing import seal

_EVENT_MODEL = {get_args(m.model_fields["type"].annotation)[0]: m for m in EVENT_MODELS}
COUNTER_ID = 1


# --- emitting ------------------------------------------------------------------------------------


def emit(
    db: Session, type_: str, *, organisation_id: uuid.UUID, subject: Any, data: dict[str, Any], inspectors: bool = False
) -> uuid.UUID:
    """Write an event (and its deliveries to every subscribed endpoint that may see it) into the
    caller's transaction: it exists if and only if the change commits. Call it last before the
    commit: it takes the event counter's row lock, which every emitting transaction waits for.

    subject: the entity whose events are kept in order (the vessel's id). inspectors: the inspection
    body's organisations may see it too. data: validated against the type's model (schemas.py)."""
    if type_ not in _EVENT_MODEL:
        raise ValueError(f"unknown event type {type_!r}")
    payload_data = DATA_MODELS[type_].model_validate(data)
    position = db.execute(
        update(EventCounter)
        .where(EventCounter.id == COUNTER_ID)
        .values(last_position=EventCounter.last_position + 1)
        .returning(EventCounter.last_position)
    ).scalar_one()
    event_id, at = uuid.uuid4(), utcnow()
    payload = _EVENT_MODEL[type_](type=type_, id=event_id, at=at, data=payload_data).model_dump_json()
    db.add(
        Event(
            position=position,
            id=event_id,
            type=type_,
            at=at,
            organisation_id=organisation_id,
            inspectors=inspectors,
            subject=str(subject),
            payload_json=payload,
        )
    )
    db.flush()
    audience = WebhookEndpoint.organisation_id == organisation_id
    if inspectors:
        audience = or_(
            audience,
            WebhookEndpoint.organisation_id.in_(select(Organisation.id).where(Organisation.kind == "inspector")),
        )
    endpoints = db.execute(
        select(WebhookEndpoint.id, WebhookEndpoint.event_types_json).where(
            WebhookEndpoint.deleted_at.is_(None), audience
        )
    ).all()
    rows = [
        {"endpoint_id": endpoint_id, "event_position": position, "subject": str(subject), "next_attempt_at": at}
        for endpoint_id, types in endpoints
        if type_ in json.loads(types)
    ]
    if rows:
        db.execute(insert(WebhookDelivery), rows)
    return event_id


def recording_added(
    db: Session, *, organisation_id: uuid.UUID, vessel_id: uuid.UUID, recording_id: uuid.UUID, sha256: str
) -> uuid.UUID:
    """For the recordings feature: call in the transaction that stores a recording, before its commit.
    Visible to the operator's organisation only."""
    return emit(
        db,
        "recording.added",
        organisation_id=organisation_id,
        subject=vessel_id,
        data={"recording_id": recording_id, "vessel_id": vessel_id, "sha256": sha256},
    )


# --- the feed ------------------------------------------------------------------------------------


def readable_events(principal: Principal) -> ColumnElement[bool]:
    own = Event.organisation_id == principal.organisation_id
    # `= true`, not `IS true`: the former can use the (inspectors, position) index.
    return or_(own, Event.inspectors == True) if principal.is_inspector else own  # noqa: E712


def feed(
    db: Session, principal: Principal, after: uuid.UUID | None, limit: int
) -> tuple[list[dict[str, Any]], uuid.UUID | None]:
    """Events after the cursor (an event id from an earlier page), oldest first."""
    where = [readable_events(principal)]
    if after is not None:
        position = db.scalar(select(Event.position).where(Event.id == after, readable_events(principal)))
        if position is None:  # unknown, or another organisation's: the same answer
            raise invalid("after", "not an event id from this feed", "the next_cursor of an earlier page, or nothing")
        where.append(Event.position > position)
    payloads = db.scalars(select(Event.payload_json).where(*where).order_by(Event.position).limit(limit)).all()
    items = [json.loads(p) for p in payloads]
    return items, uuid.UUID(items[-1]["id"]) if items else after


# --- webhook endpoints ---------------------------------------------------------------------------


def require_webhook_admin(principal: Principal) -> None:
    if not principal.can_manage_tokens:
        raise forbidden("Only an organisation administrator (logged in) manages webhooks.")


IPAddress = ipaddress.IPv4Address | ipaddress.IPv6Address
# Names that never lead to a public receiver: localhost, mDNS, and the suffixes kept for private use.
LOCAL_NAME_SUFFIXES = ("localhost", "local", "localdomain", "internal", "home.arpa", "invalid")


def webhook_host(hostname: str) -> tuple[str, IPAddress | None]:
    """The host as a resolver reads it, and the address it is if it is one: IDNA (UTS 46 maps full-width
    forms and case), no trailing dot, and an IPv4 address in any form inet_aton reads (2130706433,
    0x7f000001, 017700000001, 127.1, 0) taken as the address it means. ValueError: not a host."""
    host = hostname.lower() if hostname.isascii() else idna.encode(hostname, uts46=True).decode()
    if ":" in host:  # an IPv6 literal (urlsplit took off the brackets)
        if "%" in host:
            raise ValueError("a zone index is not a host")
        return host, ipaddress.IPv6Address(host)
    host = host.removesuffix(".")
    if host and all(c in "0123456789abcdefx." for c in host):
        try:
            return host, ipaddress.IPv4Address(socket.inet_aton(host))
        except OSError:
            pass
    return host, None


def public_address(ip: IPAddress) -> bool:
    """Globally routable unicast, and so is every IPv4 address it carries (IPv4-mapped, 6to4, Teredo;
    IPv4-compatible and NAT64 addresses are in ::/8, reserved)."""
    if isinstance(ip, ipaddress.IPv6Address):
        if ip.ipv4_mapped is not None:
            return public_address(ip.ipv4_mapped)
        carried = [a for a in (ip.sixtofour, *(ip.teredo or ())) if a is not None]
        if not all(public_address(a) for a in carried):
            return False
    return ip.is_global and not ip.is_multicast and not ip.is_reserved


def check_url(url: str, allow_private: bool) -> str:
    """http(s) URLs of a host, without credentials or fragment; unless private networks are allowed
    (SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS), the host read as a resolver reads it (webhook_host) must
    be a public address written as such, or a name with a domain that is not local nor this machine's.
    Delivery resolves the name, checks every address and connects to a checked one (delivery.py)."""
    allowed = "an http:// or https:// URL of a public host, without user:password@ or #fragment"
    url = url.strip()
    if any(ord(c) < 33 or ord(c) == 127 for c in url):
        raise invalid("url", "the URL contains spaces or control characters", allowed)
    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError:
        raise invalid("url", "not a valid URL", allowed) from None
    if parts.scheme not in ("http", "https"):
        raise invalid("url", f"scheme {parts.scheme or '(none)'!r} is not allowed", allowed)
    if not parts.hostname:
        raise invalid("url", "the URL has no host", allowed)
    if parts.username is not None or parts.password is not None:
        raise invalid("url", "credentials in the URL are not allowed (authenticate with the signature)", allowed)
    if parts.fragment or url.endswith("#"):
        raise invalid("url", "a fragment (#…) is not allowed", allowed)
    if port == 0:
        raise invalid("url", "port 0 is not allowed", allowed)
    try:
        host, literal = webhook_host(parts.hostname)
    except ValueError:
        raise invalid("url", "not a valid host name", allowed) from None
    if allow_private:
        return url
    if literal is not None:
        if not public_address(literal):
            said = (
                f"address {literal}" if host == str(literal) else f"{parts.hostname} means the address {literal}, which"
            )
            raise invalid("url", f"{said} is not public", allowed)
        if isinstance(literal, ipaddress.IPv4Address) and host != str(literal):
            raise invalid("url", f"write the address {parts.hostname} as {literal}", allowed)
        return url
    if any(host == suffix or host.endswith("." + suffix) for suffix in LOCAL_NAME_SUFFIXES):
        raise invalid("url", f"{host} is a local name", allowed)
    if "." not in host or host == socket.gethostname().lower():
        raise invalid("url", f"{host} is not a public host name (a name with its domain: sms.example.org)", allowed)
    return url


def new_webhook_secret() -> str:
    return "whsec_" + base64.b64encode(secrets.token_bytes(32)).decode()


def webhook_view(endpoint: WebhookEndpoint) -> dict[str, Any]:
    return {
        "id": endpoint.id,
        "url": endpoint.url,
        "event_types": json.loads(endpoint.event_types_json),
        "enabled": endpoint.enabled,
        "disabled_at": endpoint.disabled_at,
        "disabled_reason": endpoint.disabled_reason,
        "consecutive_failures": endpoint.consecutive_failures,
        "created_at": endpoint.created_at,
        "created_by": endpoint.created_by,
    }


def create_webhook(
    db: Session, principal: Principal, url: str, event_types: Sequence[str], settings: Settings
) -> tuple[WebhookEndpoint, str]:
    """A new endpoint and its signing secret (returned once, stored sealed: sealing.py); at most
    webhook_max_endpoints_per_organisation live ones per organisation, counted under the organisation's
    row lock, so that two creations at once cannot both take the last place."""
    require_webhook_admin(principal)
    url = check_url(url, settings.webhook_allow_private_networks)
    max_endpoints = settings.webhook_max_endpoints_per_organisation
    unknown = set(event_types) - set(EVENT_TYPES)
    if unknown or not event_types:
        raise invalid("event_types", "unknown or no event types", ", ".join(EVENT_TYPES))
    db.execute(select(Organisation.id).where(Organisation.id == principal.organisation_id).with_for_update())
    live = db.execute(
        select(func.count()).select_from(WebhookEndpoint).where(*readable_webhooks(principal))
    ).scalar_one()
    if live >= max_endpoints:
        raise conflict(f"The organisation has {live} webhooks, the most allowed ({max_endpoints}); delete one first.")
    secret = new_webhook_secret()
    endpoint = WebhookEndpoint(
        organisation_id=principal.organisation_id,
        url=url,
        event_types_json=json.dumps(sorted(set(event_types))),
        secret=seal(settings, secret),
        enabled=True,
        consecutive_failures=0,
        created_by=principal.actor,
    )
    db.add(endpoint)
    db.flush()
    record(
        db,
        principal,
        "webhook.create",
        "webhook",
        endpoint.id,
        organisation_id=principal.organisation_id,
        after={"url": url, "event_types": sorted(set(event_types))},
    )
    db.commit()
    return endpoint, secret


def readable_webhooks(principal: Principal) -> tuple[ColumnElement[bool], ...]:
    """The organisation's own endpoints that are not deleted."""
    return (WebhookEndpoint.organisation_id == principal.organisation_id, WebhookEndpoint.deleted_at.is_(None))


def list_webhooks(db: Session, principal: Principal, limit: int, offset: int) -> tuple[list[WebhookEndpoint], int]:
    require_webhook_admin(principal)
    where = readable_webhooks(principal)
    total = db.execute(select(func.count()).select_from(WebhookEndpoint).where(*where)).scalar_one()
    items = db.scalars(
        select(WebhookEndpoint)
        .where(*where)
        .order_by(WebhookEndpoint.created_at, WebhookEndpoint.id)
        .limit(limit)
        .offset(offset)
    ).all()
    return list(items), total


def webhook_for_principal(
    db: Session, principal: Principal, webhook_id: uuid.UUID, *, for_update: bool = False
) -> WebhookEndpoint:
    require_webhook_admin(principal)
    query = select(WebhookEndpoint).where(WebhookEndpoint.id == webhook_id, *readable_webhooks(principal))
    if for_update:
        query = query.with_for_update().execution_options(populate_existing=True)
    endpoint = db.scalar(query)
    if endpoint is None:
        raise not_found("webhook")
    return endpoint


def delete_webhook(db: Session, principal: Principal, webhook_id: uuid.UUID) -> None:
    """The endpoint stops receiving at once; its log is kept (deleted endpoints are not listed)."""
    endpoint = webhook_for_principal(db, principal, webhook_id, for_update=True)
    endpoint.deleted_at = utcnow()
    db.execute(
        update(WebhookDelivery)
        .where(WebhookDelivery.endpoint_id == endpoint.id, WebhookDelivery.status == "pending")
        .values(status="cancelled", claim_token=None)  # an attempt in flight records nothing on a cancelled row
    )
    record(
        db,
        principal,
        "webhook.delete",
        "webhook",
        endpoint.id,
        organisation_id=endpoint.organisation_id,
        before={"url": endpoint.url},
    )
    db.commit()


def enable_webhook(db: Session, principal: Principal, webhook_id: uuid.UUID) -> WebhookEndpoint:
    """Re-enable a disabled endpoint: its queued deliveries go out again, oldest first."""
    endpoint = webhook_for_principal(db, principal, webhook_id, for_update=True)
    if not endpoint.enabled:
        before = {"enabled": False, "disabled_reason": endpoint.disabled_reason}
        endpoint.enabled = True
        endpoint.disabled_at = endpoint.disabled_reason = endpoint.failing_since = None
        endpoint.consecutive_failures = 0
        now = utcnow()
        db.execute(
            update(WebhookDelivery)
            .where(WebhookDelivery.endpoint_id == endpoint.id, WebhookDelivery.status == "pending")
            .values(next_attempt_at=now)
        )
        record(
            db,
            principal,
            "webhook.enable",
            "webhook",
            endpoint.id,
            organisation_id=endpoint.organisation_id,
            before=before,
            after={"enabled": True},
        )
    db.commit()
    return endpoint


def _delivery_view(delivery: WebhookDelivery, event: Event) -> dict[str, Any]:
    return {
        "id": delivery.id,
        "event_id": event.id,
        "event_type": event.type,
        "event_at": event.at,
        "status": delivery.status,
        "attempts": delivery.attempts,
        "next_attempt_at": delivery.next_attempt_at if delivery.status == "pending" else None,
        "last_attempt_at": delivery.last_attempt_at,
        "last_status_code": delivery.last_status_code,
        "last_error": delivery.last_error,
        "delivered_at": delivery.delivered_at,
    }


def list_deliveries(
    db: Session, principal: Principal, webhook_id: uuid.UUID, limit: int, offset: int, status: str | None
) -> tuple[list[dict[str, Any]], int]:
    """The endpoint's delivery log, newest event first."""
    endpoint = webhook_for_principal(db, principal, webhook_id)
    where = [WebhookDelivery.endpoint_id == endpoint.id]
    if status is not None:
        where.append(WebhookDelivery.status == status)
    total = db.execute(select(func.count()).select_from(WebhookDelivery).where(*where)).scalar_one()
    rows = db.execute(
        select(WebhookDelivery, Event)
        .join(Event, Event.position == WebhookDelivery.event_position)
        .where(*where)
        .order_by(WebhookDelivery.event_position.desc())
        .limit(limit)
        .offset(offset)
    ).all()
    return [_delivery_view(d, e) for d, e in rows], total


def retry_delivery(db: Session, principal: Principal, webhook_id: uuid.UUID, delivery_id: uuid.UUID) -> dict[str, Any]:
    """ "Send again": queue the delivery for now, whatever its state (a receiver that lost an event it
    had acknowledged asks for it again; the webhook-id is the same, so an idempotent receiver is safe).
    An attempt in flight is not waited for: the row is marked, and stays pending when that attempt's
    outcome is recorded (delivery.py). The row is locked only by a worker's claim or record, never
    across an HTTP call."""
    endpoint = webhook_for_principal(db, principal, webhook_id)
    if not endpoint.enabled:
        raise conflict("The webhook is disabled; enable it first.")
    this = (WebhookDelivery.id == delivery_id, WebhookDelivery.endpoint_id == endpoint.id)
    before = db.execute(select(WebhookDelivery.status, WebhookDelivery.attempts).where(*this)).first()
    if before is None:
        raise not_found("delivery")
    delivery = db.scalars(
        update(WebhookDelivery)
        .where(*this)
        .values(status="pending", next_attempt_at=utcnow(), send_again=True)
        .returning(WebhookDelivery)
        .execution_options(populate_existing=True)
    ).one()
    event = db.execute(select(Event).where(Event.position == delivery.event_position)).scalar_one()
    record(
        db,
        principal,
        "webhook.redeliver",
        "webhook",
        endpoint.id,
        organisation_id=endpoint.organisation_id,
        before={"status": before.status, "attempts": before.attempts},
        after={"status": "pending", "event_id": str(event.id)},
    )
    db.commit()
    return _delivery_view(delivery, event)
