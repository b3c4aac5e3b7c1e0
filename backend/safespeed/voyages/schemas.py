from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from pydantic import Field, field_validator
from pydantic_core import PydanticCustomError

from ..api_types import FiniteFloat, Flags, RequestModel, ResponseModel, WarningOut
from ..method.chart import YellowRule
from ..vessels.schemas import BoundingChartRefOut, CellStatus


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
    waypoints: Annotated[
        list[Waypoint], Field(max_length=MAX_WAYPOINTS, description="the route's polyline from the departure port")
    ] = []
    timetable: Annotated[
        list[Annotated[str, Field(pattern=TIMETABLE_TIME)]], Field(max_length=48, description="departures, HH:MM local")
    ] = []
    timezone: Annotated[str, Field(min_length=1, max_length=64, description="IANA time zone of the timetable")] = (
        "Asia/Tokyo"
    )

    @field_validator("waypoints")
    @classmethod
    def _a_line(cls, value: list[Waypoint]) -> list[Waypoint]:
        if len(value) == 1:
            raise PydanticCustomError(
                "waypoints",
                "a route needs at least two waypoints",
                {"allowed": f"none, or 2 to {MAX_WAYPOINTS} points"},
            )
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
            raise PydanticCustomError(
                "timezone", "unknown time zone", {"allowed": "an IANA time zone, e.g. Asia/Tokyo"}
            ) from None
        return value

    @field_validator("band_periods")
    @classmethod
    def _one_period_per_band(cls, value: list[BandPeriod]) -> list[BandPeriod]:
        bands = [p.band_m for p in value]
        if len(set(bands)) != len(bands):
            raise ValueError("one period per band")
        return sorted(value, key=lambda p: p.band_m)


class BandPeriodOut(ResponseModel):
    band_m: float
    t1_s: float


class WaypointOut(ResponseModel):
    lat: float
    lon: float


class RouteOut(ResponseModel):
    id: uuid.UUID
    vessel_id: uuid.UUID
    name: str
    length_km: float
    band_periods: list[BandPeriodOut]
    waypoints: list[WaypointOut]
    timetable: list[str]
    timezone: str
    created_at: dt.datetime


# --- the briefing (GET /vessels/{id}/briefing, with or without a route) ----------------------------


class SeaOut(ResponseModel):
    hs_m: float
    t1_s: float
    tied: bool
    """True: no period was given, so the tied sea of this H1/3."""


class BriefingChartOut(BoundingChartRefOut):
    band_m: float | None
    """The band holding today's H1/3; None above the top band."""
    above_top_band: bool


class BriefingChartCellOut(ResponseModel):
    """The bounding chart's cell of today's band for the row."""

    band_m: float
    status: CellStatus
    speed_kn: float | None
    speed_exact_kn: float | None


class BriefingRowOut(ResponseModel):
    label: str
    ss: float
    max_speed_kn: float | None
    """The highest speed under the criterion within the chart (0.1 kn); None when suspended."""
    max_speed_exact_kn: float | None
    computed_speed_kn: float | None
    """Today's sea alone, before the chart's ceiling; None: not reached up to the service speed."""
    chart_cell: BriefingChartCellOut | None
    """None above the chart's top band."""
    status: Literal["service", "limit", "below_min", "suspend"]
    close_at_crossing: bool
    flags: Flags


class SpeedOptionOut(ResponseModel):
    closed_rows: list[str]
    """Front rows left empty (labels), so that the rest stay under the criterion at speed_kn."""
    speed_kn: float
    passage_min: float | None
    delay_min: float | None
    opens_yellow_rows: bool
    """Yellow (below_min) rows stay open, sailed at the minimum speed or less: the min_speed rule's
    option (under the close rule it is the other rule's, shown last)."""


class BriefingVesselOut(ResponseModel):
    id: uuid.UUID
    name: str
    registration_number: str | None
    revision: int


class BriefingMessageOut(ResponseModel):
    verdict: str
    """The headline: which rows, what speed — the recommended option in one sentence (else the
    verdict: every row open at the crossing speed, or suspend)."""
    alternatives: list[str]
    """The other options in words, in the order of `options`, the recommended one left out."""
    bounding_chart: list[str]


class BriefingMessagesOut(ResponseModel):
    """The verdict and the bounding chart in the sheet's own words, per language."""

    ja: BriefingMessageOut
    en: BriefingMessageOut


class BriefingOut(ResponseModel):
    sea: SeaOut
    crossing_speed_kn: float
    route_length_km: float | None
    verdict: Literal["sail", "close_rows", "suspend"]
    suspend_reason: Literal["above_top_band", "no_open_row"] | None
    yellow_rule: YellowRule
    """The organisation's meaning of a yellow row: close (closed) or min_speed (sailed at the minimum
    speed or less). The verdict and the rows follow it; options follow it except the other rule's one."""
    bounding_chart: BriefingChartOut
    """The first of bounding_charts: the chart that names the briefing."""
    bounding_charts: list[BriefingChartOut]
    rows: list[BriefingRowOut]
    options: list[SpeedOptionOut]
    recommended_option: int | None
    """The option the briefing leads with, its index in `options`: of the organisation's rule's own
    options the fastest (the crossing speed, with the rows it closes, when that can be sailed). None
    when the verdict is suspend."""
    flags: Flags
    vessel: BriefingVesselOut
    service_speed_kn: float
    min_speed_kn: float
    route: RouteOut | None
    warnings: list[WarningOut]
    model_note: str
    messages: BriefingMessagesOut
