"""A forecast sampled along one route: for each route point, the forecast sea in time; and the sea a
passage meets, departing at a given time at a given speed."""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from ..forecast_codes import FORECAST_ERROR_CODES, ForecastErrorCode
from .geo import SAMPLE_SPACING_KM, relative_heading_deg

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
    unnamed place, like a CSV); lists are parallel to times, None where the forecast has no value.
    period_s is the forecast's own period, of the kind `period` names (periods.PERIOD_KINDS), not T1."""

    times: list[dt.datetime]
    hs_m: list[float | None]
    period_s: list[float | None]
    dir_deg: list[float | None]
    lat: float | None = None
    lon: float | None = None
    along_km: float | None = None
    course_deg: float | None = None
    flags: list[str] = field(default_factory=list)
    period: str = "csv_t1"

    def as_dict(self) -> dict[str, Any]:
        return {
            "lat": self.lat,
            "lon": self.lon,
            "along_km": self.along_km,
            "course_deg": self.course_deg,
            "flags": list(self.flags),
            "times": [t.isoformat() for t in self.times],
            "hs_m": list(self.hs_m),
            "period": self.period,
            "period_s": list(self.period_s),
            "dir_deg": list(self.dir_deg),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PointSeries:
        return cls(
            [dt.datetime.fromisoformat(t) for t in data["times"]],
            data["hs_m"],
            data["period_s"] if "period_s" in data else data["t1_s"],
            data["dir_deg"],
            data["lat"],
            data["lon"],
            data["along_km"],
            data["course_deg"],
            data["flags"],
            data.get("period", "stored_mean"),
        )


@dataclass(frozen=True, slots=True)
class RouteForecast:
    format: Format
    source: str
    issued_at: dt.datetime
    """The forecast's own issue (model reference) time: its age is counted from here."""
    points: list[PointSeries]
    route_km: float | None = None
    """The sampled route's length (its last point's along_km); None: a route known only by its length."""
    local_time_zone: str | None = None
    """The time zone (the route's, IANA) the file's times or issue time without a UTC offset were read in;
    None when every time carried its offset."""

    @property
    def valid_from(self) -> dt.datetime:
        return max(p.times[0] for p in self.points)

    @property
    def valid_until(self) -> dt.datetime:
        return min(p.times[-1] for p in self.points)

    def uncovered_km(self) -> list[tuple[float, float, str]]:
        """The stretches of the route before the first or after the last point the forecast gives
        ((from_km, to_km, flag)); a point nearer than SAMPLE_SPACING_KM to the end covers it."""
        placed = sorted(p.along_km for p in self.points if p.along_km is not None)
        if not placed or not self.route_km:
            return []
        out = []
        if placed[0] > SAMPLE_SPACING_KM:
            out.append((0.0, placed[0], "route_start_uncovered"))
        if self.route_km - placed[-1] > SAMPLE_SPACING_KM:
            out.append((placed[-1], self.route_km, "route_end_uncovered"))
        return out

    def flags(self) -> list[str]:
        """The points' flags and the uncovered stretches' (route_start_uncovered, route_end_uncovered)."""
        return sorted({f for p in self.points for f in p.flags} | {f for *_, f in self.uncovered_km()})

    def periods(self) -> list[str]:
        """The kinds of period the points give (periods.PERIOD_KINDS keys)."""
        return sorted({p.period for p in self.points})

    def as_dict(self) -> dict[str, Any]:
        return {
            "format": self.format,
            "source": self.source,
            "issued_at": self.issued_at.isoformat(),
            "route_km": self.route_km,
            "local_time_zone": self.local_time_zone,
            "points": [p.as_dict() for p in self.points],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RouteForecast:
        return cls(
            data["format"],
            data["source"],
            dt.datetime.fromisoformat(data["issued_at"]),
            [PointSeries.from_dict(p) for p in data["points"]],
            data.get("route_km"),
            data.get("local_time_zone"),
        )


@dataclass(frozen=True, slots=True)
class SeaState:
    """One forecast sea a passage meets: at one place at one time, with the forecast's own period."""

    hs_m: float
    period_s: float | None
    """The forecast's period (of the kind `period` names); None: none there (the tied sea is briefed)."""
    period: str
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
    for name in ("hs_m", "period_s"):
        a, b = getattr(series, name)[lo], getattr(series, name)[hi]
        if name == "hs_m" and (a is None or b is None):
            raise NotCovered  # a gap on the way may hide the worst sea: no answer rather than a guess
        values.append(None if a is None or b is None else a + f * (b - a))
    nearer = lo if f < 0.5 else hi
    return values[0], values[1], series.dir_deg[nearer]  # type: ignore[return-value]  # hs_m: a gap raised NotCovered


def _window(series: PointSeries, start: dt.datetime, end: dt.datetime) -> list[dt.datetime]:
    """The ends and every forecast step between: where the sea, linear between steps, turns."""
    return [start] + [t for t in series.times if start < t < end] + [end]


def passage_seas(forecast: RouteForecast, departure: dt.datetime, passages_min: Sequence[float]) -> list[SeaState]:
    """Every sea met departing at `departure` at a steady speed taking any of passages_min minutes: each
    route point at the times the vessel passes it on those passages, and at every forecast step between
    them (a point for the whole route: over the longest passage). A stretch of the route the forecast's
    points do not reach (uncovered_km) takes every known point's sea while the vessel is on it, flagged.
    NotCovered if any value these need is missing."""
    if not passages_min or not all(math.isfinite(p) and p > 0 for p in passages_min):
        raise ValueError("passages_min must be positive")
    shortest, longest = min(passages_min), max(passages_min)

    def at(fraction: float, passage: float) -> dt.datetime:
        return departure + dt.timedelta(minutes=passage * min(max(fraction, 0.0), 1.0))

    length = forecast.route_km or max((p.along_km for p in forecast.points if p.along_km is not None), default=None)
    seas: list[SeaState] = []

    def add(point: PointSeries, moments: list[dt.datetime], flags: list[str]) -> None:
        for moment in moments:
            hs, period, direction = _at(point, moment)
            heading = (
                None
                if direction is None or point.course_deg is None
                else relative_heading_deg(point.course_deg, direction)
            )
            seas.append(
                SeaState(
                    hs,
                    period,
                    point.period,
                    direction,
                    heading,
                    moment,
                    point.along_km,
                    point.lat,
                    point.lon,
                    sorted({*point.flags, *flags}),
                )
            )

    for point in forecast.points:
        if point.along_km is None or not length:
            add(point, _window(point, departure, at(1.0, longest)), [])
            continue
        f = point.along_km / length
        passing = sorted({at(f, p) for p in passages_min})
        add(point, sorted(set(passing) | set(_window(point, passing[0], passing[-1]))), [])
    for lo_km, hi_km, flag in forecast.uncovered_km():
        start, end = at(lo_km / length, shortest), at(hi_km / length, longest)  # type: ignore[operator]  # a length: uncovered_km has one
        for point in forecast.points:
            add(point, _window(point, start, end), [flag])
    if not seas:
        raise NotCovered
    return seas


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


FUTURE_ISSUE_TOLERANCE = dt.timedelta(hours=1)
"""A forecast "issued" later than now by more than this is a wrong clock or a wrong file."""


def check_fresh(issued_at: dt.datetime, now: dt.datetime, max_age_h: float) -> None:
    """The one rule for the API and the CLI: refuse a forecast older than max_age_h, or issued in the future."""
    age = (now - issued_at).total_seconds() / 3600.0
    if age > max_age_h:
        raise ForecastError(
            "issued_at",
            f"the forecast was issued {age:.1f} h ago ({issued_at.isoformat()}); a stale forecast is not used",
            f"issued within the last {max_age_h:g} h",
            code="forecast_stale",
            params={"issued_at": issued_at.isoformat(), "age_h": round(age, 1), "max_age_h": max_age_h},
        )
    if issued_at - now > FUTURE_ISSUE_TOLERANCE:
        raise ForecastError(
            "issued_at",
            f"the forecast's issue time {issued_at.isoformat()} is in the future",
            "an issue time no later than now",
            code="forecast_issued_in_future",
            params={"issued_at": issued_at.isoformat()},
        )
