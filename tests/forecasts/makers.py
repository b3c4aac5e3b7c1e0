"""Forecast files the tests write themselves: CSV, Open-Meteo Marine JSON, GRIB2 (gribgen.py)."""

from __future__ import annotations

import datetime as dt
import json
from typing import Callable
from zoneinfo import ZoneInfo

UTC = dt.timezone.utc
WAYPOINTS = [(31.00, 130.00), (30.90, 130.10), (30.80, 130.20)]
"""A 29 km route south-east off Satsuma (open sea on the tests' grids)."""


def now_hour() -> dt.datetime:
    return dt.datetime.now(UTC).replace(minute=0, second=0, microsecond=0)


def csv_forecast(start: dt.datetime, hours: int, hs: Callable[[int], float], t1: Callable[[int], float] | None = None,
                 direction: Callable[[int], float] | None = None, issued_at: dt.datetime | None = None) -> bytes:
    lines = [] if issued_at is None else [f"# issued_at: {issued_at.isoformat()}"]
    lines.append("time,H1/3,T1" + (",direction" if direction else ""))
    for k in range(hours + 1):
        moment = (start + dt.timedelta(hours=k)).astimezone(dt.timezone(dt.timedelta(hours=9)))
        row = f"{moment.isoformat()},{hs(k):.3f},{(t1 or (lambda _k: 5.0))(k):.3f}"
        lines.append(row + (f",{direction(k):.1f}" if direction else ""))
    return ("\n".join(lines) + "\n").encode()


def help_csv(start: dt.datetime, hours: int, zone: str, step_h: int = 3, issued_at: str | None = None) -> bytes:
    """The CSV the screen's help describes: Japanese header, Excel's times on the route's clock, no offset."""
    lines = ([] if issued_at is None else [f"# issued_at: {issued_at}"]) + ["時刻,有義波高,平均周期,波向"]
    for k in range(0, hours + 1, step_h):
        local = (start + dt.timedelta(hours=k)).astimezone(ZoneInfo(zone))
        lines.append(f"{local.year}/{local.month}/{local.day} {local.hour}:{local.minute:02d},{1.0 + 0.01 * k:.2f},5.5,45")
    return ("\r\n".join(lines) + "\r\n").encode()


def open_meteo_response(lat: float, lon: float, start: dt.datetime, hours: int, hs: Callable[[int], float],
                        t1: Callable[[int], float], direction: Callable[[int], float] | None = None,
                        utc_offset_h: int = 9) -> dict:
    zone = dt.timezone(dt.timedelta(hours=utc_offset_h))
    times = [(start + dt.timedelta(hours=k)).astimezone(zone).strftime("%Y-%m-%dT%H:%M") for k in range(hours + 1)]
    return {
        "latitude": lat, "longitude": lon, "generationtime_ms": 0.5, "utc_offset_seconds": utc_offset_h * 3600,
        "timezone": "Asia/Tokyo", "timezone_abbreviation": "JST",
        "hourly_units": {"time": "iso8601", "wave_height": "m", "wave_period": "s", "wave_direction": "°"},
        "hourly": {
            "time": times,
            "wave_height": [round(hs(k), 2) for k in range(hours + 1)],
            "wave_period": [round(t1(k), 2) for k in range(hours + 1)],
            "wave_direction": [round((direction or (lambda _k: 180.0))(k)) for k in range(hours + 1)],
        },
    }


def open_meteo_file(responses: list[dict]) -> bytes:
    return json.dumps(responses if len(responses) != 1 else responses[0]).encode()
