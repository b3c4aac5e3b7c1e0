from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import Boolean, Float, ForeignKey, Integer, String, Text, UniqueConstraint, Uuid
from sqlalchemy.orm import Mapped, mapped_column, relationship

from ..db import Base, UTCDateTime, new_id, utcnow

POSITION_REFS = ("ss", "from_fp_m", "from_ap_m")


class Vessel(Base):
    """The vessel's identity and owner; everything that describes it lives in its revisions."""

    __tablename__ = "vessels"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"), index=True)
    current_revision_number: Mapped[int] = mapped_column(Integer)
    archived: Mapped[bool] = mapped_column(Boolean, default=False)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    updated_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)


class VesselRevision(Base):
    """One state of a vessel. Never updated after insert except `locked` (set when submitted);
    the unique (vessel, number) makes two concurrent edits of one revision unable to both land."""

    __tablename__ = "vessel_revisions"
    __table_args__ = (UniqueConstraint("vessel_id", "number"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    vessel_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessels.id"), index=True)
    number: Mapped[int] = mapped_column(Integer)
    name: Mapped[str] = mapped_column(String(200))
    registration_number: Mapped[str | None] = mapped_column(String(40), nullable=True)
    gross_tonnage: Mapped[float | None] = mapped_column(Float, nullable=True)
    hull_type_note: Mapped[str | None] = mapped_column(String(500), nullable=True)
    lpp_m: Mapped[float] = mapped_column(Float)
    beam_m: Mapped[float] = mapped_column(Float)
    deadrise_deg: Mapped[float] = mapped_column(Float)
    service_speed_kn: Mapped[float] = mapped_column(Float)
    min_speed_kn: Mapped[float] = mapped_column(Float)
    lcg_ss: Mapped[float | None] = mapped_column(Float, nullable=True)
    locked: Mapped[bool] = mapped_column(Boolean, default=False)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    created_by: Mapped[str] = mapped_column(String(320))

    seat_rows: Mapped[list[SeatRowRecord]] = relationship(
        order_by="SeatRowRecord.position_index", lazy="select", cascade="all, delete-orphan"
    )


class SeatRowRecord(Base):
    __tablename__ = "seat_rows"
    __table_args__ = (UniqueConstraint("revision_id", "position_index"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    revision_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessel_revisions.id"), index=True)
    position_index: Mapped[int] = mapped_column(Integer)
    label: Mapped[str] = mapped_column(String(40))
    seats: Mapped[int] = mapped_column(Integer)
    position_ref: Mapped[str] = mapped_column(String(10))
    position_value: Mapped[float] = mapped_column(Float)
    ss: Mapped[float] = mapped_column(Float)


class ChartRecord(Base):
    """A computed chart: the engine's result as canonical JSON text, with the inputs and options
    that made it and their SHA-256 digest. Never updated, so an approved chart stays byte-identical."""

    __tablename__ = "charts"
    __table_args__ = (UniqueConstraint("revision_id", "options_key", "engine_version"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    revision_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessel_revisions.id"), index=True)
    options_key: Mapped[str] = mapped_column(String(64))
    engine_version: Mapped[str] = mapped_column(String(40))
    options_json: Mapped[str] = mapped_column(Text)
    inputs_json: Mapped[str] = mapped_column(Text)
    result_json: Mapped[str] = mapped_column(Text)
    digest: Mapped[str] = mapped_column(String(64), index=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)


# --- what refers to a revision: its review and the vessel's routes ----------------------------------
# Submissions and approvals are written by the approvals workflow, routes by voyages, but both are
# records of the vessel: the tenancy rule (who may read a vessel), the vessel's status and deleting a
# vessel need them, so the tables live here, below the domains that write them.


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


class VoyageRoute(Base):
    """A route of a vessel: its length and, optionally, the typical mean wave period per band
    (JSON list of {band_m, t1_s}; bands without one are taken as the tied sea), its waypoints and its
    timetable (the departure planner, safespeed/forecasts)."""

    __tablename__ = "voyage_routes"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    vessel_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessels.id"), index=True)
    name: Mapped[str] = mapped_column(String(200))
    length_km: Mapped[float] = mapped_column(Float)
    band_periods_json: Mapped[str] = mapped_column(Text, default="[]")
    waypoints_json: Mapped[str] = mapped_column(Text, default="[]")
    """JSON list of [lat, lon] in degrees from the departure port; empty: the route is known by its length."""
    timetable_json: Mapped[str] = mapped_column(Text, default="[]")
    """JSON list of departure times "HH:MM" in `timezone`; empty: the planner takes every hour."""
    timezone: Mapped[str] = mapped_column(String(64), default="Asia/Tokyo")
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    created_by: Mapped[str] = mapped_column(String(320))
