"""The departure planner: for each departure, the worst sea the passage meets and the briefing for it.

The briefing is not computed here: the caller hands in the very function that answers the vessel's
briefing (the API's, with the approved chart as its ceiling; the CLI's), so a departure's rows are the
briefing's rows for that sea, never a second opinion."""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any
from zoneinfo import ZoneInfo

from .series import NotCovered, PassageSea, RouteForecast, passage_sea

KN_TO_KMH = 1.852
HS_FLOOR_M = 0.1
"""A forecast calmer than this is briefed at this height: the briefing needs H1/3 > 0, and a higher
sea is the safe side."""
MAX_PASSAGE_ROUNDS = 5
"""Slowing down lengthens the passage, which may meet a worse sea: the sea is re-sought over every
passage time the briefing's options give, until no new one appears (or after this many rounds)."""
MAX_HOURS = 72
DEFAULT_HOURS = 48


class NoBasis(Exception):
    """The briefing refuses this sea (the method has no basis for it): detail and the field errors."""

    def __init__(self, detail: str, errors: list[dict[str, Any]]) -> None:
        super().__init__(detail)
        self.detail = detail
        self.errors = errors


Brief = Callable[[float, float | None], dict[str, Any]]
"""(hs_m, t1_s or None for the tied sea) → the briefing as the API answers it; raises NoBasis."""


def heading_name(relative_deg: float | None) -> str | None:
    """Head (within 45° of the bow), beam (45–135°), following (beyond 135°)."""
    if relative_deg is None:
        return None
    off = min(relative_deg, 360.0 - relative_deg)
    return "head" if off <= 45.0 else ("beam" if off <= 135.0 else "following")


def departure_times(start: dt.datetime, hours: float, timetable: Sequence[str], timezone: str) -> list[dt.datetime]:
    """The route's timetable ("HH:MM" in its time zone) in [start, start + hours), or every whole hour."""
    end = start + dt.timedelta(hours=hours)
    if not timetable:
        first = start.replace(minute=0, second=0, microsecond=0)
        if first < start:
            first += dt.timedelta(hours=1)
        return [
            first + dt.timedelta(hours=k)
            for k in range(math.ceil((end - first) / dt.timedelta(hours=1)))
            if first + dt.timedelta(hours=k) < end
        ]
    zone = ZoneInfo(timezone)
    local_day = start.astimezone(zone).date() - dt.timedelta(days=1)
    out = []
    while dt.datetime.combine(local_day, dt.time(0), zone) < end:
        for text in timetable:
            hh, mm = (int(x) for x in text.split(":"))
            moment = dt.datetime.combine(local_day, dt.time(hh, mm), zone).astimezone(dt.timezone.utc)
            if start <= moment < end:
                out.append(moment)
        local_day += dt.timedelta(days=1)
    return sorted(set(out))


@dataclass(slots=True)
class Departure:
    departure_at: dt.datetime
    sea: PassageSea
    passage_min: float
    """The longest passage the briefing's options give (the window in which the sea was sought)."""
    briefing: dict[str, Any] | None
    problem: NoBasis | None = None
    passages_min: list[float] = field(default_factory=list)


def _passage_min(length_km: float, speed_kn: float) -> float:
    return length_km / (speed_kn * KN_TO_KMH) * 60.0


def _worst(forecast: RouteForecast, departure: dt.datetime, passages: Sequence[float]) -> PassageSea:
    seas = [passage_sea(forecast, departure, p) for p in passages]
    return max(seas, key=lambda s: (s.hs_m, -(s.t1_s or 0.0)))


def plan_departure(
    forecast: RouteForecast, departure: dt.datetime, length_km: float, crossing_speed_kn: float, brief: Brief
) -> Departure:
    """One departure: the sea over the passage at the crossing speed and at every slower speed the
    briefing then offers, the worst of them briefed. NotCovered if the forecast does not reach."""
    passages = [_passage_min(length_km, crossing_speed_kn)]
    for _ in range(MAX_PASSAGE_ROUNDS):
        sea = _worst(forecast, departure, passages)
        try:
            result = brief(max(sea.hs_m, HS_FLOOR_M), sea.t1_s)
        except NoBasis as refused:
            return Departure(departure, sea, max(passages), None, refused, sorted(passages))
        slower = [o["passage_min"] for o in result.get("options", []) if o.get("passage_min") is not None]
        new = [p for p in slower if all(abs(p - q) > 0.5 for q in passages)]
        if not new:
            break
        passages += new
    return Departure(departure, sea, max(passages), result, None, sorted(passages))


def plan(
    forecast: RouteForecast, departures: Sequence[dt.datetime], length_km: float, crossing_speed_kn: float, brief: Brief
) -> tuple[list[Departure], list[dt.datetime]]:
    """Every departure the forecast covers, and those it does not (listed, never guessed)."""
    planned, uncovered = [], []
    memo: dict[tuple[float, float | None], dict[str, Any]] = {}

    def cached(hs: float, t1: float | None) -> dict[str, Any]:
        key = (hs, t1)
        if key not in memo:
            memo[key] = brief(hs, t1)
        return memo[key]

    for departure in departures:
        try:
            planned.append(plan_departure(forecast, departure, length_km, crossing_speed_kn, cached))
        except NotCovered:
            uncovered.append(departure)
    return planned, uncovered


def sea_dict(departure: Departure) -> dict[str, Any]:
    sea = departure.sea
    briefed = (departure.briefing or {}).get("sea", {})
    return {
        "hs_m": briefed.get("hs_m", max(sea.hs_m, HS_FLOOR_M)),
        "t1_s": briefed.get("t1_s", sea.t1_s),
        "tied": briefed.get("tied", sea.t1_s is None),
        "forecast_hs_m": sea.hs_m,
        "forecast_t1_s": sea.t1_s,
        "direction_deg": sea.dir_deg,
        "heading_deg": sea.heading_deg,
        "heading": heading_name(sea.heading_deg),
        "at": sea.at.isoformat(),
        "along_km": sea.along_km,
        "lat": sea.lat,
        "lon": sea.lon,
        "flags": sea.flags,
    }


BRIEFING_SHARED_KEYS = ("vessel", "route", "model_note", "service_speed_kn", "min_speed_kn")
"""Briefing keys the same for every departure: printed once on the answer, not per departure."""


def departure_dict(departure: Departure) -> dict[str, Any]:
    out: dict[str, Any] = {
        "departure_at": departure.departure_at.isoformat(),
        "passage_window_min": departure.passage_min,
        "sea": sea_dict(departure),
    }
    if departure.problem is not None:
        return {
            **out,
            "verdict": "no_basis",
            "rows": [],
            "options": [],
            "flags": [],
            "problem": {"detail": departure.problem.detail, "errors": departure.problem.errors},
        }
    body = {k: v for k, v in (departure.briefing or {}).items() if k not in BRIEFING_SHARED_KEYS and k != "sea"}
    return {**out, **body, "problem": None}
