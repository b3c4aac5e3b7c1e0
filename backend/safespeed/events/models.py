from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import BigInteger, Boolean, ForeignKey, Index, Integer, String, Text, UniqueConstraint, Uuid, false
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base, UTCDateTime, new_id, utcnow

DELIVERY_STATUSES = ("pending", "delivered", "failed", "cancelled")


class EventCounter(Base):
    """One row: the last event position handed out. Taken under its row lock by every transaction that
    emits, and held to that transaction's commit, so positions are gap-free and committed in order: a
    feed reader who has seen position p can never later meet an event below p."""

    __tablename__ = "event_counter"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=False)
    last_position: Mapped[int] = mapped_column(BigInteger)


class Event(Base):
    """The outbox: one row per change, never updated. `payload_json` is the exact body every webhook
    delivery sends and the feed returns."""

    __tablename__ = "events"
    __table_args__ = (
        Index("ix_events_organisation_position", "organisation_id", "position"),
        Index("ix_events_inspectors_position", "inspectors", "position"),
    )

    position: Mapped[int] = mapped_column(BigInteger, primary_key=True, autoincrement=False)
    id: Mapped[uuid.UUID] = mapped_column(Uuid, unique=True, default=new_id)
    type: Mapped[str] = mapped_column(String(40))
    at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"))
    inspectors: Mapped[bool] = mapped_column(Boolean, default=False)
    """Also visible to the inspection body's organisations (events of submissions and approvals)."""
    subject: Mapped[str] = mapped_column(String(64))
    """The entity the order is kept per (the vessel's id)."""
    payload_json: Mapped[str] = mapped_column(Text)


class WebhookEndpoint(Base):
    __tablename__ = "webhook_endpoints"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"), index=True)
    url: Mapped[str] = mapped_column(String(2048))
    event_types_json: Mapped[str] = mapped_column(Text)
    secret: Mapped[str] = mapped_column(Text)
    """The signing secret (whsec_…), sealed (sealing.py): the sender unseals it to sign."""
    enabled: Mapped[bool] = mapped_column(Boolean, default=True)
    disabled_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    disabled_reason: Mapped[str | None] = mapped_column(Text, nullable=True)
    consecutive_failures: Mapped[int] = mapped_column(Integer, default=0)
    failing_since: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    created_by: Mapped[str] = mapped_column(String(320))
    deleted_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)


class WebhookDelivery(Base):
    """One event queued for one endpoint: the delivery log's row, and the unit workers lease (delivery.py)."""

    __tablename__ = "webhook_deliveries"
    __table_args__ = (
        UniqueConstraint("endpoint_id", "event_position"),
        Index("ix_webhook_deliveries_due", "status", "next_attempt_at"),
        Index("ix_webhook_deliveries_order", "endpoint_id", "subject", "event_position"),
    )

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    endpoint_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("webhook_endpoints.id"))
    event_position: Mapped[int] = mapped_column(BigInteger, ForeignKey("events.position"))
    subject: Mapped[str] = mapped_column(String(64))
    status: Mapped[str] = mapped_column(String(20), default="pending")
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    next_attempt_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    last_attempt_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    last_status_code: Mapped[int | None] = mapped_column(Integer, nullable=True)
    last_error: Mapped[str | None] = mapped_column(Text, nullable=True)
    delivered_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    claim_token: Mapped[uuid.UUID | None] = mapped_column(Uuid, nullable=True)
    """The lease of the attempt in flight: its outcome is recorded only while the row carries its token."""
    claimed_until: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    """The lease's end: not claimed again before it (a worker that died leaves it to run out)."""
    send_again: Mapped[bool] = mapped_column(Boolean, default=False, server_default=false())
    """"Send again" was asked for during an attempt: whatever its outcome, the row stays pending, due at once."""
