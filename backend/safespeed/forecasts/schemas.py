from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

from ..api_types import Flags, RequestModel, ResponseModel, WarningOut
from ..method.chart import YellowRule
from ..voyages.schemas import (
    BriefingChartOut,
    BriefingMessagesOut,
    BriefingRowOut,
    BriefingVesselOut,
    RouteOut,
    SpeedOptionOut,
)

ProviderKind = Literal["upload", "gpv_grib2_directory", "open_meteo"]


class ProviderIn(RequestModel):
    kind: ProviderKind


class ProviderOut(BaseModel):
    kind: ProviderKind
    available: list[ProviderKind]
    """The kinds this installation is configured for (upload always)."""


class ForecastOut(BaseModel):
    id: str
    route_id: str
    format: Literal["gpv_grib2", "open_meteo", "csv"]
    source: str
    issued_at: str
    age_h: float
    max_age_h: float
    stale: bool
    valid_from: str
    valid_until: str
    points: int
    flags: list[str]
    """coastal_sample: a route point next to land took the worst sea node near it, not an average."""
    digest: str
    received_at: str


class DepartureSea(BaseModel):
    hs_m: float
    """The H1/3 briefed (the forecast's, at least 0.1 m)."""
    t1_s: float
    tied: bool
    forecast_hs_m: float
    forecast_t1_s: float | None
    direction_deg: float | None
    heading_deg: float | None
    """Waves relative to the bow where the worst sea is met: 0 head, 90 starboard beam, 180 following."""
    heading: Literal["head", "beam", "following"] | None
    at: str
    along_km: float | None
    lat: float | None
    lon: float | None
    flags: list[str]


class DepartureProblem(BaseModel):
    detail: str
    errors: list[dict[str, Any]]


class DepartureOut(ResponseModel):
    """One departure: the briefing for the worst sea met on the passage (GET /vessels/{id}/briefing's
    answer less what is the same for every departure), or no_basis with the problem."""

    departure_at: str
    passage_window_min: float
    sea: DepartureSea
    verdict: Literal["sail", "close_rows", "suspend", "no_basis"]
    rows: list[BriefingRowOut]
    """The briefing's rows for this sea, exactly as GET /vessels/{id}/briefing gives them; none for no_basis."""
    options: list[SpeedOptionOut]
    flags: Flags
    problem: DepartureProblem | None
    """The briefing refused this sea (the method has no basis): no rows, verdict no_basis."""
    # The rest of the briefing: absent for no_basis.
    crossing_speed_kn: float | None = None
    route_length_km: float | None = None
    suspend_reason: Literal["above_top_band", "no_open_row"] | None = None
    yellow_rule: YellowRule | None = None
    bounding_chart: BriefingChartOut | None = None
    bounding_charts: list[BriefingChartOut] | None = None
    warnings: list[WarningOut] | None = None
    messages: BriefingMessagesOut | None = None


class DeparturesOut(BaseModel):
    vessel: BriefingVesselOut
    route: RouteOut
    forecast: ForecastOut
    from_: str = Field(alias="from")
    hours: float
    timetable: bool
    service_speed_kn: float
    min_speed_kn: float
    crossing_speed_kn: float
    departures: list[DepartureOut]
    uncovered_departures: list[str]
    model_note: str

    model_config = {"populate_by_name": True}
