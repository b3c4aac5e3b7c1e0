from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

from ..api_types import RequestModel
from ..voyages.schemas import RouteOut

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


class DepartureOut(BaseModel):
    model_config = {"extra": "allow"}

    departure_at: str
    passage_window_min: float
    sea: DepartureSea
    rows: list[dict[str, Any]]
    """The briefing's rows for this sea, exactly as GET /vessels/{id}/briefing gives them."""
    options: list[dict[str, Any]]
    flags: list[str]
    problem: DepartureProblem | None
    """The briefing refused this sea (the method has no basis): no rows, verdict no_basis."""


class DeparturesOut(BaseModel):
    vessel: dict[str, Any]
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
