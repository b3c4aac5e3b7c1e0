from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import ForeignKey, Integer, String, Text, UniqueConstraint, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base, UTCDateTime, new_id, utcnow

SUBMISSION_STATUSES = ("submitted", "approved", "rejected", "withdrawn")
APPROVAL_STATUSES = ("valid", "superseded", "revoked")


class Submission(Base):
    __tablename__ = "submissions"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"), index=True)
    vessel_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessels.id"), index=True)
    revision_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessel_revisions.id"), index=True)
    chart_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("charts.id"))
    status: Mapped[str] = mapped_column(String(20), index=True)
    comment: Mapped[str | None] = mapped_column(Text, nullable=True)
    submitted_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    submitted_by: Mapped[str] = mapped_column(String(320))
    reviewed_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    reviewed_by: Mapped[str | None] = mapped_column(String(320), nullable=True)
    review_comment: Mapped[str | None] = mapped_column(Text, nullable=True)


class Approval(Base):
    __tablename__ = "approvals"
    __table_args__ = (UniqueConstraint("year", "sequence"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    number: Mapped[str] = mapped_column(String(32), unique=True)
    year: Mapped[int] = mapped_column(Integer)
    sequence: Mapped[int] = mapped_column(Integer)
    submission_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("submissions.id"), unique=True)
    vessel_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessels.id"), index=True)
    revision_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessel_revisions.id"))
    chart_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("charts.id"))
    approving_organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"))
    approved_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    approved_by: Mapped[str] = mapped_column(String(320))
    status: Mapped[str] = mapped_column(String(20))
    superseded_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    superseded_by_id: Mapped[uuid.UUID | None] = mapped_column(ForeignKey("approvals.id"), nullable=True)
    revoked_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)
    revoked_by: Mapped[str | None] = mapped_column(String(320), nullable=True)
    revoke_reason: Mapped[str | None] = mapped_column(Text, nullable=True)


class ApprovalCounter(Base):
    """Per-year sequence of approval numbers, taken under a row lock so numbers never repeat."""

    __tablename__ = "approval_counters"

    year: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=False)
    last_sequence: Mapped[int] = mapped_column(Integer)
