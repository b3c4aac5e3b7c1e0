"""A forecast sampled along one route: for each route point, the forecast sea in time; and the sea a
passage meets, departing at a given time at a given speed."""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from ..forecast_codes import FORECAST_ERROR_CODES, ForecastErrorCode
from .geo import relative_heading_deg

__all__ = ["FORECAST_ERROR_CODES", "ForecastError", "ForecastErrorCode"]

Format = Literal["gpv_grib2", "open_meteo", "csv"]
FORMATS: tuple[Format, ...] = ("gpv_grib2", "open_meteo", "csv")
HS_MAX_M = 30.0
T1_MAX_S = 40.0
"""Values beyond these are no sea a forecast can mean (the highest buoy-measured H1/3 is ~19 m): a
file carrying them is refused, not used."""


class ForecastError(ValueError):
    """A forecast that cannot be used, naming the public field at fault (`file`, `issued_at`, …). The
    message says what is wrong in English (the API's `message`, the CLI's words); `code` (one of
    FORECAST_ERROR_CODES) and `params` (the line, column, value, response, message or route point) say the
    same for translation."""

    def __init__(
        self, field: str, message: str, allowed: str | None = None, *, code: str, params: dict | None = None
    ) -> None:
        if code not in FORECAST_ERROR_CODES:
            raise ValueError(f"unknown forecast error code {code!r}")
        super().__init__(message)
        self.field = field
        self.message = message
        self.allowed = allowed
        self.code = code
        self.params = dict(params or {})

    def __reduce__(self) -> tuple:
        # Sent back whole from the parse's child process (the default would call it with the message alone).
        return (_forecast_error, (self.field, self.message, self.allowed, self.code, self.params))


def _forecast_error(field: str, message: str, allowed: str | None, code: str, params: dict) -> ForecastError:
    return ForecastError(field, message, allowed, code=code, params=params)


def number_or_text(value: float) -> float | str:
    """A value for `params`: the number, or its text when it is not finite (JSON has no NaN or Infinity)."""
    return value if math.isfinite(value) else repr(value)


@dataclass(frozen=True, slots=True)
class PointSeries:
    """The forecast sea at one place in time. along_km None: the whole route (a forecast for one
    unnamed place, like a CSV); lists are parallel to times, None where the forecast has no value."""

    times: list[dt.datetime]
    hs_m: list[float | None]
    t1_s: list[float | None]
    dir_deg: list[float | None]
    lat: float | None = None
    lon: float | None = None
    along_km: float | None = None
    course_deg: float | None = None
    flags: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return {
            "lat": self.lat,
            "lon": self.lon,
            "along_km": self.along_km,
            "course_deg": self.course_deg,
            "flags": list(self.flags),
            "times": [t.isoformat() for t in self.times],
            "hs_m": list(self.hs_m),
            "t1_s": list(self.t1_s),
            "dir_deg": list(self.dir_deg),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PointSeries:
        return cls(
            [dt.datetime.fromisoformat(t) for t in data["times"]],
            data["hs_m"],
            data["t1_s"],
            data["dir_deg"],
            data["lat"],
            data["lon"],
            data["along_km"],
            data["course_deg"],
            data["flags"],
        )


@dataclass(frozen=True, slots=True)
class RouteForecast:
    format: Format
    source: str
    issued_at: dt.datetime
    """The forecast's own issue (model reference) time: its age is counted from here."""
    points: list[PointSeries]

    @property
    def valid_from(self) -> dt.datetime:
        return max(p.times[0] for p in self.points)

    @property
    def valid_until(self) -> dt.datetime:
        return min(p.times[-1] for p in self.points)

    def as_dict(self) -> dict[str, Any]:
        return {
            "format": self.format,
            "source": self.source,
            "issued_at": self.issued_at.isoformat(),
            "points": [p.as_dict() for p in self.points],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RouteForecast:
        return cls(
            data["format"],
            data["source"],
            dt.datetime.fromisoformat(data["issued_at"]),
            [PointSeries.from_dict(p) for p in data["points"]],
        )


@dataclass(frozen=True, slots=True)
class PassageSea:
    """The worst sea a passage meets: the highest H1/3 on the way, with its period and direction."""

    hs_m: float
    t1_s: float | None
    """None: the forecast gives no period there (the briefing then takes the tied sea)."""
    dir_deg: float | None
    heading_deg: float | None
    """Waves relative to the bow there (0 head, 180 following); None without direction or course."""
    at: dt.datetime
    along_km: float | None
    lat: float | None
    lon: float | None
    flags: list[str]


class NotCovered(Exception):
    """The forecast does not cover this passage (ends before it, or has no value on the way)."""


def _at(series: PointSeries, moment: dt.datetime) -> tuple[float, float | None, float | None]:
    """The sea at one instant, linear in time between the forecast's steps (direction: the nearer step's)."""
    times = series.times
    if moment < times[0] or moment > times[-1]:
        raise NotCovered
    hi = next(i for i, t in enumerate(times) if t >= moment)
    lo = hi if times[hi] == moment else hi - 1
    f = 0.0 if lo == hi else (moment - times[lo]) / (times[hi] - times[lo])
    values = []
    for name in ("hs_m", "t1_s"):
        a, b = getattr(series, name)[lo], getattr(series, name)[hi]
        if name == "hs_m" and (a is None or b is None):
            raise NotCovered  # a gap on the way may hide the worst sea: no answer rather than a guess
        values.append(None if a is None or b is None else a + f * (b - a))
    nearer = lo if f < 0.5 else hi
    return values[0], values[1], series.dir_deg[nearer]  # type: ignore[return-value]  # hs_m: a gap raised NotCovered


def _window(series: PointSeries, start: dt.datetime, end: dt.datetime) -> list[dt.datetime]:
    return [start] + [t for t in series.times if start < t < end] + [end]


def passage_sea(forecast: RouteForecast, departure: dt.datetime, passage_min: float) -> PassageSea:
    """The highest H1/3 met departing at `departure` and taking passage_min minutes at a steady speed:
    each route point at the time the vessel passes it (a point for the whole route: at every forecast
    step of the passage and at its ends). Ties go to the shorter period. NotCovered if any value the
    passage needs is missing."""
    if not math.isfinite(passage_min) or passage_min <= 0:
        raise ValueError("passage_min must be positive")
    end = departure + dt.timedelta(minutes=passage_min)
    length = max((p.along_km for p in forecast.points if p.along_km is not None), default=None)
    worst: tuple[float, float, PassageSea] | None = None
    for point in forecast.points:
        if point.along_km is None or not length:
            moments = _window(point, departure, end)
        else:
            moments = [departure + (end - departure) * (point.along_km / length)]
        for moment in moments:
            hs, t1, direction = _at(point, moment)
            heading = (
                None
                if direction is None or point.course_deg is None
                else relative_heading_deg(point.course_deg, direction)
            )
            key = (hs, -(t1 if t1 is not None else 0.0))
            if worst is None or key > worst[:2]:
                worst = (
                    *key,
                    PassageSea(
                        hs, t1, direction, heading, moment, point.along_km, point.lat, point.lon, list(point.flags)
                    ),
                )
    if worst is None:
        raise NotCovered
    return worst[2]


def check_values(
    hs: Sequence[float | None], t1: Sequence[float | None], where: str, at: dict[str, Any] | None = None
) -> None:
    """`where` names the place in English (`CSV line 3`), `at` the same as params (`{"line": 3}`)."""
    for h in hs:
        if h is not None and not (math.isfinite(h) and 0.0 <= h <= HS_MAX_M):
            raise ForecastError(
                "file",
                f"{where}: wave height {h!r} m is not a sea",
                f"0 to {HS_MAX_M:g} m",
                code="forecast_wave_height_out_of_range",
                params={**(at or {}), "value": number_or_text(h), "min_m": 0.0, "max_m": HS_MAX_M},
            )
    for t in t1:
        if t is not None and not (math.isfinite(t) and 0.0 < t <= T1_MAX_S):
            raise ForecastError(
                "file",
                f"{where}: wave period {t!r} s is not a sea",
                f"above 0 up to {T1_MAX_S:g} s",
                code="forecast_wave_period_out_of_range",
                params={**(at or {}), "value": number_or_text(t), "max_s": T1_MAX_S},
            )
