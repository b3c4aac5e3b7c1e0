"""Forecasts stored per route, and each organisation's choice of forecast provider."""

from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import ForeignKey, Index, String, Text, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base, UTCDateTime, new_id, utcnow

PROVIDER_KINDS = ("upload", "gpv_grib2_directory", "open_meteo")


class ForecastProvider(Base):
    """Where an organisation's forecasts come from besides uploads: the GRIB2 drop directory or the
    Open-Meteo Marine service, both configured by the installation (settings), never by a URL or
    path a user types. No row: uploads only."""

    __tablename__ = "forecast_providers"

    organisation_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("organisations.id"), primary_key=True)
    kind: Mapped[str] = mapped_column(String(40))
    updated_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    updated_by: Mapped[str] = mapped_column(String(320))


class RouteForecastRecord(Base):
    """A forecast as sampled along one route (series.RouteForecast as JSON). Never updated: a newer
    forecast is a new row, and the planner takes the newest issue."""

    __tablename__ = "route_forecasts"
    __table_args__ = (Index("ix_route_forecasts_route_issued", "route_id", "issued_at"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    route_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("voyage_routes.id", ondelete="CASCADE"))
    format: Mapped[str] = mapped_column(String(20))
    source: Mapped[str] = mapped_column(String(500))
    issued_at: Mapped[dt.datetime] = mapped_column(UTCDateTime)
    valid_from: Mapped[dt.datetime] = mapped_column(UTCDateTime)
    valid_until: Mapped[dt.datetime] = mapped_column(UTCDateTime)
    sampled_json: Mapped[str] = mapped_column(Text)
    digest: Mapped[str] = mapped_column(String(64))
    """SHA-256 of the file as received (or of the fetched responses)."""
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    created_by: Mapped[str] = mapped_column(String(320))
