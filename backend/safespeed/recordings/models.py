"""A recording, its raw file, its legs (the per-leg results as rows) and its attachments to submissions.

The raw file is kept in the database, gzip-compressed, in a table of its own: the service runs as
stateless processes on one PostgreSQL, so there is no shared disk to put it on; a recording and its
results are then written and deleted in one transaction (a refused upload leaves nothing anywhere);
backups hold the evidence with the results derived from it; and lists never load the bytes. CSV
exports compress 3–5 times."""

from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import Float, ForeignKey, Integer, LargeBinary, String, Text, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base, UTCDateTime, new_id, utcnow


class Recording(Base):
    __tablename__ = "recordings"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    vessel_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("vessels.id"), index=True)
    revision_number: Mapped[int] = mapped_column(Integer)
    """the vessel revision whose hull the prediction used"""
    filename: Mapped[str] = mapped_column(String(255))
    size_bytes: Mapped[int] = mapped_column(Integer)
    sha256: Mapped[str] = mapped_column(String(64))
    format: Mapped[str] = mapped_column(String(30))
    sample_rate_hz: Mapped[float] = mapped_column(Float)
    duration_s: Mapped[float] = mapped_column(Float)
    seat_row: Mapped[str | None] = mapped_column(String(200), nullable=True)
    ss: Mapped[float] = mapped_column(Float)
    speed_kn: Mapped[float | None] = mapped_column(Float, nullable=True)
    hs_m: Mapped[float | None] = mapped_column(Float, nullable=True)
    t1_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    heading_deg: Mapped[float | None] = mapped_column(Float, nullable=True)
    encounters: Mapped[int] = mapped_column(Integer)
    beyond_1g_count: Mapped[int] = mapped_column(Integer)
    analysis_version: Mapped[int] = mapped_column(Integer)
    results_json: Mapped[str] = mapped_column(Text)
    """the whole analysis (series for drawing, histograms, filters), as the API returns it"""
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    created_by: Mapped[str] = mapped_column(String(320))


class RecordingFile(Base):
    __tablename__ = "recording_files"

    recording_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("recordings.id", ondelete="CASCADE"), primary_key=True)
    compression: Mapped[str] = mapped_column(String(10))
    data: Mapped[bytes] = mapped_column(LargeBinary)


class RecordingLeg(Base):
    """One steady-speed leg's numbers, queryable across recordings (the evidence summary)."""

    __tablename__ = "recording_legs"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    recording_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("recordings.id", ondelete="CASCADE"), index=True)
    leg_index: Mapped[int] = mapped_column(Integer)
    start_s: Mapped[float] = mapped_column(Float)
    end_s: Mapped[float] = mapped_column(Float)
    speed_kn: Mapped[float | None] = mapped_column(Float, nullable=True)
    encounters: Mapped[int] = mapped_column(Integer)
    encounter_period_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_mean_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_significant_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_tenth_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_max_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_max_1000_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_max_1000_low_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    down_max_1000_high_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    up_significant_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    up_max_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    beyond_1g_count: Mapped[int] = mapped_column(Integer)
    beyond_1g_per_minute: Mapped[float] = mapped_column(Float)
    lift_offs: Mapped[int] = mapped_column(Integer)
    max_impact_velocity_mps: Mapped[float | None] = mapped_column(Float, nullable=True)
    predicted_down_significant_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    predicted_down_max_1000_g: Mapped[float | None] = mapped_column(Float, nullable=True)
    ratio_max_1000: Mapped[float | None] = mapped_column(Float, nullable=True)
    ratio_max_1000_low: Mapped[float | None] = mapped_column(Float, nullable=True)
    ratio_max_1000_high: Mapped[float | None] = mapped_column(Float, nullable=True)
    prediction_flags: Mapped[str] = mapped_column(Text, default="[]")


class SubmissionRecording(Base):
    """A recording attached to a submission: the reviewer sees it with the chart."""

    __tablename__ = "submission_recordings"

    submission_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("submissions.id"), primary_key=True)
    recording_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("recordings.id"), primary_key=True, index=True)
    attached_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    attached_by: Mapped[str] = mapped_column(String(320))
