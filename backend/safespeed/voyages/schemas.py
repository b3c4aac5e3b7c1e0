from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from pydantic import BaseModel, Field, field_validator
from pydantic_core import PydanticCustomError

from ..api_types import FiniteFloat, RequestModel


class BandPeriod(RequestModel):
    band_m: Annotated[FiniteFloat, Field(gt=0, le=20, description="band upper edge [m]")]
    t1_s: Annotated[FiniteFloat, Field(gt=0, le=30, description="typical mean wave period [s]")]


class Waypoint(RequestModel):
    lat: Annotated[FiniteFloat, Field(ge=-90, le=90, description="latitude [degrees north]")]
    lon: Annotated[FiniteFloat, Field(ge=-180, le=180, description="longitude [degrees east]")]


MAX_WAYPOINTS = 200
TIMETABLE_TIME = r"^([01][0-9]|2[0-3]):[0-5][0-9]$"


class RouteIn(RequestModel):
    name: Annotated[str, Field(min_length=1, max_length=200)]
    length_km: Annotated[FiniteFloat, Field(gt=0, le=2000)]
    band_periods: Annotated[list[BandPeriod], Field(max_length=20)] = []
    waypoints: Annotated[list[Waypoint], Field(max_length=MAX_WAYPOINTS, description="the route's polyline from the departure port")] = []
    timetable: Annotated[list[Annotated[str, Field(pattern=TIMETABLE_TIME)]], Field(max_length=48, description="departures, HH:MM local")] = []
    timezone: Annotated[str, Field(min_length=1, max_length=64, description="IANA time zone of the timetable")] = "Asia/Tokyo"

    @field_validator("waypoints")
    @classmethod
    def _a_line(cls, value: list[Waypoint]) -> list[Waypoint]:
        if len(value) == 1:
            raise PydanticCustomError("waypoints", "a route needs at least two waypoints",
                                      {"allowed": f"none, or 2 to {MAX_WAYPOINTS} points"})
        return value

    @field_validator("timetable")
    @classmethod
    def _distinct_times(cls, value: list[str]) -> list[str]:
        return sorted(set(value))

    @field_validator("timezone")
    @classmethod
    def _known_zone(cls, value: str) -> str:
        try:
            ZoneInfo(value)
        except (ZoneInfoNotFoundError, ValueError):
            raise PydanticCustomError("timezone", "unknown time zone", {"allowed": "an IANA time zone, e.g. Asia/Tokyo"}) from None
        return value

    @field_validator("band_periods")
    @classmethod
    def _one_period_per_band(cls, value: list[BandPeriod]) -> list[BandPeriod]:
        bands = [p.band_m for p in value]
        if len(set(bands)) != len(bands):
            raise ValueError("one period per band")
        return sorted(value, key=lambda p: p.band_m)


class BandPeriodOut(BaseModel):
    band_m: float
    t1_s: float


class WaypointOut(BaseModel):
    lat: float
    lon: float


class RouteOut(BaseModel):
    id: uuid.UUID
    vessel_id: uuid.UUID
    name: str
    length_km: float
    band_periods: list[BandPeriodOut]
    waypoints: list[WaypointOut] = []
    timetable: list[str] = []
    timezone: str = "Asia/Tokyo"
    created_at: dt.datetime
