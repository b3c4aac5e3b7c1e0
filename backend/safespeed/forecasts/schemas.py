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


class ForecastPeriodOut(BaseModel):
    key: str
    field: str
    """The period as the source names it: "GRIB2 10/0/11 perpw", "Open-Meteo wave_period", a CSV column."""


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
    """coastal_sample: a route point next to land took the worst sea node near it, not an average;
    route_start_uncovered / route_end_uncovered: the forecast's points stop short of the route's ends
    (the planner takes every known point's sea for that stretch)."""
    periods: list[ForecastPeriodOut]
    """The period field(s) the forecast gave, which the planner turns into T1."""
    local_time_zone: str | None
    """The route's time zone (IANA) in which the file's times or the issue time, written without a UTC
    offset, were read; null when every time carried its offset."""
    digest: str
    received_at: str


class PeriodTextOut(BaseModel):
    ja: str
    en: str


class T1FromOut(BaseModel):
    """Which period the forecast gave and how the briefed T1 came from it (docs/method.md, "Forecasts")."""

    field: str
    quantity: Literal["tm01", "tm02", "tm10", "tp", "t13", "tied"]
    """Read as: tm01 the mean period m0/m1 (the method's T1), tm02 zero-crossing, tm10 energy period
    m−1/m0, tp peak, t13 significant wave period; tied: no period, the tied sea's T1."""
    forecast_period_s: float | None
    factor: float | None
    """T1 = factor × forecast_period_s (JONSWAP ratio at gamma)."""
    gamma: float | None
    text: PeriodTextOut
    """"T1 from Tp × 0.77 (peak period)", as the sheet and the screen print it."""


class BindingSeaOut(BaseModel):
    """The sea state that binds a row or an option: where and when it is met, and its T1."""

    at: str
    along_km: float | None
    lat: float | None
    lon: float | None
    hs_m: float
    """The H1/3 briefed (the forecast's, at least 0.1 m)."""
    t1_s: float
    forecast_hs_m: float
    t1_from: T1FromOut
    heading: Literal["head", "beam", "following"] | None
    flags: list[str]
    """route_end_uncovered / route_start_uncovered: a known point's sea standing in for a stretch the
    forecast does not reach; coastal_sample as on the forecast."""


class DepartureRowOut(BriefingRowOut):
    """The row of the briefing, among those of every sea met, that allows the least: the most severe
    status, the lowest speeds, close_at_crossing if any closes it, every flag."""

    binding: BindingSeaOut


class DepartureOptionOut(SpeedOptionOut):
    """An option every sea met allows, at the lowest of their speeds."""

    binding: BindingSeaOut


class DepartureSea(BaseModel):
    """The departure's headline sea: the one whose own briefing is the most severe (for no_basis, the
    sea the briefing refused)."""

    hs_m: float
    """The H1/3 briefed (the forecast's, at least 0.1 m)."""
    t1_s: float
    tied: bool
    forecast_hs_m: float
    forecast_period_s: float | None
    """The forecast's own period (t1_from says which and how T1 came from it)."""
    t1_from: T1FromOut
    direction_deg: float | None
    heading_deg: float | None
    """Waves relative to the bow where this sea is met: 0 head, 90 starboard beam, 180 following."""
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
    """One departure: every sea state met on the passage briefed (GET /vessels/{id}/briefing's answer for
    each), per row the most restrictive, less what is the same for every departure; or no_basis with the
    problem."""

    departure_at: str
    passage_window_min: float
    seas_briefed: int
    """Sea states briefed: each place and time met, at each end of its T1 range."""
    sea: DepartureSea
    verdict: Literal["sail", "close_rows", "suspend", "no_basis"]
    rows: list[DepartureRowOut]
    """Per seat row the briefing row that allows the least, with the sea that binds it; none for no_basis."""
    options: list[DepartureOptionOut]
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
    recommended_option: int | None = None
    """The option the departure's headline leads with, its index in `options` (as the briefing's)."""
    options_beyond_forecast: bool | None = None
    """Slower options were not offered: their longer passage goes beyond the forecast's last time."""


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
