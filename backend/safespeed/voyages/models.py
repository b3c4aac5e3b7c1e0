from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import Float, ForeignKey, String, Text, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base, UTCDateTime, new_id, utcnow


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
