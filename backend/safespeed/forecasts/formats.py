"""Reading forecasts: JMA-style GPV GRIB2 (decoded with ecCodes), Open-Meteo Marine JSON and plain CSV,
each sampled along a route's points into a RouteForecast. Nothing here touches the web or a database.

Which period each source gives (docs/method.md, "Forecasts"): each series keeps the forecast's own
period with its kind (periods.PERIOD_KINDS); the planner turns it into the method's T1. GRIB2 may give
several; the first present of PERIOD_PARAMETERS is taken, the m0/m1 mean period first because that is
the definition of the tank tests' T1, then the one nearest it."""

from __future__ import annotations

import csv
import dataclasses
import datetime as dt
import io
import json
import math
import re
import tarfile
import threading
import zipfile
import zlib
from collections.abc import Sequence
from typing import Any
from zoneinfo import ZoneInfo

import numpy as np

from .geo import RoutePoint, bearing_deg, distance_km
from .series import FORMATS, ForecastError, Format, PointSeries, RouteForecast, check_values

# GRIB2 code table 4.2, discipline 10 (oceanographic), category 0 (waves).
HS_PARAMETER = 3
"""Significant height of combined wind waves and swell (swh)."""
PERIOD_PARAMETERS: tuple[tuple[int, str], ...] = (
    (25, "grib2_mp1"),  # mean period from the first moment, m0/m1: the method's T1 by definition
    (28, "grib2_mp2"),  # mean zero-crossing period, √(m0/m2)
    (15, "grib2_mwp"),  # mean wave period (ECMWF: m−1/m0)
    (34, "grib2_pp1d"),  # peak wave period
    (11, "grib2_perpw"),  # primary wave mean period (NCEP's peak period, JMA's dominant wave period)
)
"""Periods of the total sea only: the wind-sea and swell partitions' (10/0/6 mpww, 10/0/9 mpts, …) are
not the period of the sea the method takes and are not read."""
PERIOD_RANGE_TEMPLATES = (103, 104)
"""Product templates 4.103/4.104: the height of the waves within a period range only (ECMWF's h1012,
h1214 … beside swh, with the same parameter 10/0/3): no total sea, not read."""
DIRECTION_PARAMETERS: tuple[int, ...] = (14, 10)
"""Direction of combined wind waves and swell, else the primary wave direction (both: coming from)."""
READ_PARAMETERS = frozenset((HS_PARAMETER, *DIRECTION_PARAMETERS, *(p for p, _ in PERIOD_PARAMETERS)))
"""The wave parameters (10/0/…) read; the rest of a file's fields are skipped without decoding."""
COAST_SEARCH_CELLS = 1
"""A route point whose grid cell is all land takes the worst sea node within this many cells more."""
OPEN_METEO_MAX_OFFSET_KM = 30.0
"""An Open-Meteo point answers for the model cell nearest the asked place (~0.25° at worst), so its
position may lie this far from the route, no farther."""
MAX_FILE_BYTES = 50_000_000
# What a GRIB2 file may declare, checked on its raw sections before ecCodes decodes anything: a message
# claiming 10000×10000 points at 0 bits per value is 179 bytes that decode to 800 MB, and 5,200 tiny
# messages cost 6.5 s. Real wave GPV grids are 151² to 281² points, one to a few hundred messages; the
# values cap (96 MB as float64) is 281² points × 3 fields × 50 steps.
MAX_GRIB_MESSAGES = 500
MAX_GRID_POINTS = 1_000_000
"""Points of one field (numberOfDataPoints, Ni × Nj, the values declared in section 5)."""
MAX_GRID_VALUES = 12_000_000
"""Points of every wave field read (discipline 10, the parameters below) of the file together: a published
GFS-Wave file carries 15 wave fields a step (partitions of swell and wind sea besides), of which 3 are read,
and 25 steps of its West Coast grid would be 13.6 million points were they all counted."""
MAX_STEPS = 121
"""Forecast times of H1/3: hourly for 5 days (the planner looks 72 h ahead, a forecast may be 12 h old)."""
_ECCODES_LOCK = threading.Lock()
"""Uploads are parsed in the server's thread pool; ecCodes' handles and its definitions cache are not
promised to be safe across threads, so decoding is serialised (a coastal GPV file decodes in milliseconds)."""


# --- several files, archives ----------------------------------------------------------------------

MAX_FORECAST_FILES = 200
"""Files of one forecast (an upload's, an archive's, a run in the drop directory): wave services publish
one step to a file, and MAX_STEPS steps are the most a forecast may have."""
SKIPPED_MEMBERS = (".idx", ".md5", ".txt")
"""Archive members beside the GRIB2 files that are no forecast: NOMADS' inventories, checksums, notes."""


def _archive_kind(data: bytes) -> str | None:
    if data[:4] in (b"PK\x03\x04", b"PK\x05\x06"):
        return "zip"
    if data[:2] == b"\x1f\x8b" or data[257:262] == b"ustar":
        return "tar"
    return None


def _unreadable(name: str, reason: str) -> ForecastError:
    return ForecastError(
        "file",
        f"{name}: the archive cannot be read ({reason})",
        "a zip or tar (optionally gzip) of GRIB2 files",
        code="forecast_archive_unreadable",
        params={"file": name[:100], "reason": reason[:200]},
    )


def _too_many_files(count: int) -> ForecastError:
    return ForecastError(
        "file",
        f"{count} forecast files (at most {MAX_FORECAST_FILES})",
        f"at most {MAX_FORECAST_FILES} files",
        code="forecast_too_many_files",
        params={"files": count, "max_files": MAX_FORECAST_FILES},
    )


def _too_large(size: int) -> ForecastError:
    return ForecastError(
        "file",
        "the forecast file is too large",
        f"at most {MAX_FILE_BYTES} bytes",
        code="forecast_file_too_large",
        params={"size_bytes": size, "max_bytes": MAX_FILE_BYTES},
    )


def _wanted(member: str) -> bool:
    base = member.rsplit("/", 1)[-1]
    return (
        bool(base)
        and not base.startswith(".")
        and not member.startswith("__MACOSX/")
        and not (base.lower().endswith(SKIPPED_MEMBERS))
    )


def _members(name: str, data: bytes, budget: int) -> list[tuple[str, bytes]]:
    """An archive's files (directories, hidden files and SKIPPED_MEMBERS left out), within `budget`
    bytes in all: the sizes the archive declares are checked first, and no member is read past them."""
    out: list[tuple[str, bytes]] = []
    total = 0
    try:
        if _archive_kind(data) == "zip":
            with zipfile.ZipFile(io.BytesIO(data)) as archive:
                infos = [i for i in archive.infolist() if not i.is_dir() and _wanted(i.filename)]
                if len(infos) > MAX_FORECAST_FILES:
                    raise _too_many_files(len(infos))
                for info in infos:
                    total += info.file_size
                    if total > budget:
                        raise _too_large(total)
                    with archive.open(info) as member:
                        body = member.read(info.file_size + 1)
                    if len(body) != info.file_size:
                        raise _unreadable(name, f"{info.filename}: not the size the archive declares")
                    out.append((info.filename, body))
        else:
            with tarfile.open(fileobj=io.BytesIO(data), mode="r:*") as archive:
                for entry in archive:
                    if not entry.isfile() or not _wanted(entry.name):
                        continue
                    if len(out) == MAX_FORECAST_FILES:
                        raise _too_many_files(len(out) + 1)
                    total += entry.size
                    if total > budget:
                        raise _too_large(total)
                    extracted = archive.extractfile(entry)
                    out.append((entry.name, b"" if extracted is None else extracted.read(entry.size)))
    except ForecastError:
        raise
    except (
        zipfile.BadZipFile,
        zipfile.LargeZipFile,
        tarfile.TarError,
        zlib.error,
        OSError,
        EOFError,
        ValueError,
    ) as exc:
        raise _unreadable(name, str(exc) or type(exc).__name__) from None
    if not out:
        raise _unreadable(name, "no file in it")
    return out


def joined_files(files: Sequence[tuple[str, bytes]]) -> bytes:
    """One forecast from several files, each zip or tar opened to its files: one file as it is, or
    several GRIB2 files (a run's steps, one to a file, as the services publish them) joined as
    concatenated GRIB2, read as one file (so every cap of one file holds for them together)."""
    if not files:
        raise ForecastError(
            "file", "no forecast file", "a GRIB2, Open-Meteo JSON or CSV forecast", code="forecast_file_empty"
        )
    opened: list[tuple[str, bytes]] = []
    total = 0
    for name, data in files:
        if _archive_kind(data) is None:
            opened.append((name, data))
            total += len(data)
        else:
            members = _members(name, data, MAX_FILE_BYTES - total)
            if any(_archive_kind(body) for _, body in members):
                raise _unreadable(name, "an archive inside the archive")
            opened += members
            total += sum(len(body) for _, body in members)
        if total > MAX_FILE_BYTES:
            raise _too_large(total)
        if len(opened) > MAX_FORECAST_FILES:
            raise _too_many_files(len(opened))
    if len(opened) == 1:
        return opened[0][1]
    others = [name for name, data in opened if data[:4] != b"GRIB"]
    if others:
        raise ForecastError(
            "file",
            f"{len(opened)} files, {others[0]!r} not GRIB2: only GRIB2 files (a run's steps) are read together",
            "one forecast file, or several GRIB2 files of one run",
            code="forecast_files_not_grib2",
            params={"files": len(opened), "file": others[0][:100]},
        )
    return b"".join(data for _, data in opened)


def detect_format(data: bytes) -> Format:
    if data[:4] == b"GRIB":
        return "gpv_grib2"
    head = data.lstrip()[:1]
    if head in (b"{", b"["):
        return "open_meteo"
    if not data.strip():
        raise ForecastError(
            "file", "the file is empty", "a GRIB2, Open-Meteo JSON or CSV forecast", code="forecast_file_empty"
        )
    return "csv"


def parse_forecast(
    data: bytes,
    source: str,
    points: Sequence[RoutePoint],
    *,
    issued_at: dt.datetime | None = None,
    fmt: Format | None = None,
    time_zone: str | None = None,
) -> RouteForecast:
    """The forecast in `data` (format detected unless given) along the route's sampled points (none: a
    route known only by its length, for which only a forecast for one place will do). `time_zone` (the
    route's, IANA) is where a CSV's times and an issued_at without a UTC offset are read; None refuses them."""
    if len(data) > MAX_FILE_BYTES:
        raise ForecastError(
            "file",
            "the forecast file is too large",
            f"at most {MAX_FILE_BYTES} bytes",
            code="forecast_file_too_large",
            params={"size_bytes": len(data), "max_bytes": MAX_FILE_BYTES},
        )
    fmt = fmt or detect_format(data)
    local_zone = None
    if issued_at is not None and issued_at.tzinfo is None:
        issued_at, local_zone = in_zone(issued_at, time_zone, "issued_at", "issued_at", {}), time_zone
    if fmt not in FORMATS:
        raise ForecastError(
            "format",
            f"unknown forecast format {fmt!r}",
            ", ".join(FORMATS),
            code="forecast_format_unknown",
            params={"format": str(fmt)[:40], "formats": list(FORMATS)},
        )
    if fmt == "gpv_grib2":
        forecast = parse_grib2(data, source, points)
        if issued_at is not None and issued_at != forecast.issued_at:
            raise ForecastError(
                "issued_at",
                "a GRIB2 forecast carries its own reference time; issued_at differs",
                forecast.issued_at.isoformat(),
                code="forecast_issued_at_differs",
                params={"issued_at": issued_at.isoformat(), "reference_time": forecast.issued_at.isoformat()},
            )
        return forecast
    if issued_at is None:
        raise ForecastError(
            "issued_at",
            f"a {fmt} forecast needs its issue time",
            "issued_at (ISO 8601 with offset), or '# issued_at: …' in a CSV",
            code="forecast_issued_at_missing",
            params={"format": fmt},
        )
    if fmt == "open_meteo":
        forecast = parse_open_meteo(data, source, points, issued_at)
    else:
        forecast = parse_csv(data, source, issued_at, time_zone)
        if points:
            # One place for the whole route: the heading to its waves is taken on the route's overall course.
            course = bearing_deg(points[0].lat, points[0].lon, points[-1].lat, points[-1].lon)
            forecast.points[0] = dataclasses.replace(forecast.points[0], course_deg=course)
    if local_zone is not None and forecast.local_time_zone is None:
        forecast = dataclasses.replace(forecast, local_time_zone=local_zone)
    return forecast


def aware(moment: dt.datetime, field: str) -> dt.datetime:
    if moment.tzinfo is None:
        raise ForecastError(
            field,
            f"{field} {moment.isoformat()} has no UTC offset",
            "ISO 8601 with Z or ±hh:mm",
            code="forecast_time_no_offset",
            params={"value": moment.isoformat()},
        )
    return moment.astimezone(dt.timezone.utc)


CSV_TIME_FORMATS: tuple[str, ...] = (
    "ISO 8601 (2026-12-22T14:00+09:00, 2026-12-22 14:00)",
    "yyyy/mm/dd hh:mm[:ss] as Excel writes it (2026/12/22 14:00, 2026/1/5 6:00)",
)
"""The times a CSV may carry; one without a UTC offset is in the route's time zone."""
CSV_YEARS = (2000, 2100)
"""The years a CSV's time may be in (as the API's issued_at)."""
_SLASHED_TIME = re.compile(r"(\d{4})[/-](\d{1,2})[/-](\d{1,2})[ T]+(\d{1,2}):(\d{2})(?::(\d{2})(?:\.(\d{1,6}))?)?")


def csv_time(text: str, field: str, where: str, at: dict[str, Any]) -> dt.datetime:
    """A CSV's time, naive when written without an offset (in_zone places it). `where` names the place in
    English (`CSV line 3 time`), `at` the same as params (`{"line": 3}`)."""
    value = text.strip()
    moment = _read_time(value)
    if moment is None:
        raise ForecastError(
            field,
            f"{where}: {text!r} is not a date and time",
            " or ".join(CSV_TIME_FORMATS),
            code="forecast_not_a_time",
            params={**at, "value": value[:40], "formats": list(CSV_TIME_FORMATS)},
        )
    if not CSV_YEARS[0] <= moment.year <= CSV_YEARS[1]:
        # Year 1 or 9999 would overflow on the way to UTC; no forecast is for such a year.
        raise ForecastError(
            field,
            f"{where}: {text!r} is out of range",
            f"a date and time in the years {CSV_YEARS[0]} to {CSV_YEARS[1]}",
            code="forecast_time_out_of_range",
            params={**at, "value": value[:40], "min_year": CSV_YEARS[0], "max_year": CSV_YEARS[1]},
        )
    return moment


def _read_time(value: str) -> dt.datetime | None:
    try:
        return dt.datetime.fromisoformat(value)
    except ValueError:
        pass
    match = _SLASHED_TIME.fullmatch(value)
    if match is None:
        return None
    year, month, day, hour, minute, second, fraction = match.groups()
    try:
        clock = dt.time(int(hour), int(minute), int(second or 0), int((fraction or "").ljust(6, "0")))
        return dt.datetime.combine(dt.date(int(year), int(month), int(day)), clock)
    except ValueError:
        return None  # 2026/13/40: no such day


def in_zone(moment: dt.datetime, time_zone: str | None, field: str, where: str, at: dict[str, Any]) -> dt.datetime:
    """In UTC; a time without an offset is read in `time_zone` (the route's), refused without one."""
    if moment.tzinfo is not None:
        return moment.astimezone(dt.timezone.utc)
    if time_zone is None:
        raise ForecastError(
            field,
            f"{where}: {moment.isoformat()} has no UTC offset",
            "ISO 8601 with Z or ±hh:mm",
            code="forecast_time_no_offset",
            params={**at, "value": moment.isoformat()},
        )
    return moment.replace(tzinfo=ZoneInfo(time_zone)).astimezone(dt.timezone.utc)


def _increasing(times: list[dt.datetime], where: str, at: dict[str, Any]) -> None:
    """`at`: where, as params (`{"format": "csv"}`, `{"response": 2}`)."""
    if not times:
        raise ForecastError(
            "file", f"{where}: no forecast times", "at least two forecast times", code="forecast_no_times", params=at
        )
    if len(times) < 2:
        raise ForecastError(
            "file",
            f"{where}: one forecast time only",
            "at least two forecast times",
            code="forecast_one_time",
            params=at,
        )
    for a, b in zip(times, times[1:]):
        if b <= a:
            raise ForecastError(
                "file",
                f"{where}: times not increasing at {b.isoformat()}",
                "strictly increasing times",
                code="forecast_time_not_increasing",
                params={**at, "time": b.isoformat(), "previous": a.isoformat()},
            )


# --- CSV ---------------------------------------------------------------------------------------------

CSV_COLUMNS = {
    "time": ("time", "datetime", "valid_time", "時刻", "日時"),
    "hs_m": ("hs_m", "h1/3", "h13", "hs", "h1/3_m", "wave_height", "有義波高"),
    "dir_deg": ("dir_deg", "direction", "wave_direction", "direction_deg", "波向"),
}
CSV_PERIOD_COLUMNS: dict[str, tuple[str, ...]] = {
    # 平均周期 is the product's own Japanese name of T1 (periods.NAMES: 平均周期 T1（m0/m1）), as the
    # other Japanese names below are of their periods.
    "csv_t1": ("t1_s", "t1", "tm01", "tm01_s", "平均周期"),
    "csv_tz": ("tz_s", "tz", "tm02", "tm02_s", "ゼロクロス周期"),
    "csv_te": ("te_s", "te", "tm-10", "tm-10_s", "tm10_s", "エネルギー周期"),
    "csv_tp": ("tp_s", "tp", "peak_period", "peak_period_s", "ピーク周期"),
    "csv_t13": ("t1/3", "t13", "t1/3_s", "t13_s", "significant_period_s", "有義波周期"),
    "csv_mean": ("wave_period", "mean_period_s"),
}
"""The period column's name says which period it is (the first present in this order is read); a
"wave_period" or "mean_period_s" does not, and is briefed at both ends of what it may be."""
_HEADER_UNIT = re.compile(r"\s*[(\[（［][^)\]）］]*[)\]）］]$")
"""A unit after a column's name, as spreadsheets carry it: 有義波高(m), 平均周期（秒）, T1 [s]."""


def _column(name: str) -> str:
    return _HEADER_UNIT.sub("", name.strip()).strip().lower()


def issued_from_csv(data: bytes) -> dt.datetime | None:
    """`# issued_at: 2026-12-16T06:00+09:00` on a comment line before the header, if there is one (naive
    when written without an offset: parse_forecast reads it in the route's time zone)."""
    for line in _text(data).splitlines():
        stripped = line.strip()
        if not stripped.startswith("#"):
            break
        key, _, value = stripped.lstrip("#").partition(":")
        if key.strip().lower() == "issued_at" and value.strip():
            return csv_time(value, "issued_at", "issued_at", {})
    return None


_NOT_TEXT = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f\ue000-\uf8ff]")
"""Controls and cp932's private-use area: what binary decoded as Shift_JIS shows."""


def _text(data: bytes) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        pass
    try:
        # Excel on a Japanese Windows saves "CSV (comma delimited)" in Shift_JIS.
        text = data.decode("cp932")
    except UnicodeDecodeError:
        text = ""
    if not text or _NOT_TEXT.search(text):
        raise ForecastError(
            "file",
            "the CSV is neither UTF-8 nor Shift_JIS text",
            "UTF-8 or Shift_JIS (cp932) CSV with a header row",
            code="forecast_csv_not_utf8",
        )
    return text


def parse_csv(data: bytes, source: str, issued_at: dt.datetime, time_zone: str | None = None) -> RouteForecast:
    """time, H1/3 [m], T1 [s][, direction from, degrees]: one place's forecast, taken for the whole route.
    The header in English or Japanese (時刻,有義波高,平均周期,波向); times without an offset in `time_zone`."""
    lines = [line for line in _text(data).splitlines() if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.reader(lines)
    names = [h.strip() for h in next(reader, [])]
    header = [_column(h) for h in names]
    index: dict[str, int] = {}
    for name, spellings in CSV_COLUMNS.items():
        found = [i for i, h in enumerate(header) if h in spellings]
        if found:
            index[name] = found[0]
        elif name != "dir_deg":
            raise ForecastError(
                "file",
                f"the CSV has no {name} column",
                f"a header naming {', '.join(spellings)}",
                code="forecast_csv_missing_column",
                params={"column": name, "spellings": list(spellings)},
            )
    period = next((k for k, spellings in CSV_PERIOD_COLUMNS.items() if any(h in spellings for h in header)), None)
    if period is None:
        every = [s for names in CSV_PERIOD_COLUMNS.values() for s in names]
        raise ForecastError(
            "file",
            "the CSV has no period column",
            f"a header naming {', '.join(every)}",
            code="forecast_csv_missing_column",
            params={"column": "period_s", "spellings": every},
        )
    index["period_s"] = next(i for i, h in enumerate(header) if h in CSV_PERIOD_COLUMNS[period])
    times: list[dt.datetime] = []
    naive = issued_at.tzinfo is None
    hs: list[float | None] = []
    t1: list[float | None] = []
    dirs: list[float | None] = []
    for number, row in enumerate(reader, start=2):
        if len(row) < len(header):
            raise ForecastError(
                "file",
                f"CSV line {number}: {len(row)} of {len(header)} columns",
                "every column on every line",
                code="forecast_csv_short_line",
                params={"line": number, "columns": len(row), "expected": len(header)},
            )
        where, at = f"CSV line {number} time", {"line": number, "column": names[index["time"]]}
        moment = csv_time(row[index["time"]], "file", where, at)
        naive = naive or moment.tzinfo is None
        times.append(in_zone(moment, time_zone, "file", where, at))
        values: dict[str, float | None] = {}
        for name in ("hs_m", "period_s", "dir_deg"):
            raw = row[index[name]].strip() if name in index else ""
            try:
                values[name] = float(raw) if raw or name != "dir_deg" else None
            except ValueError:
                raise ForecastError(
                    "file",
                    f"CSV line {number}: a value is not a number",
                    "numbers for H1/3, the period, direction",
                    code="forecast_not_a_number",
                    params={"line": number, "column": names[index[name]], "value": raw[:40]},
                ) from None
        hs.append(values["hs_m"])
        t1.append(values["period_s"])
        dirs.append(None if values["dir_deg"] is None else values["dir_deg"] % 360.0)
        check_values(hs[-1:], t1[-1:], f"CSV line {number}", {"line": number})
    _increasing(times, "CSV", {"format": "csv"})
    return RouteForecast(
        "csv",
        source,
        in_zone(issued_at, time_zone, "issued_at", "issued_at", {}),
        [PointSeries(times, hs, t1, dirs, period=period)],
        local_time_zone=time_zone if naive else None,
    )


# --- Open-Meteo Marine JSON --------------------------------------------------------------------------


def _number_list(
    values: Any, where: str, at: dict[str, Any], name: str, length: int, required: bool
) -> list[float | None]:
    if values is None and not required:
        return [None] * length
    if not isinstance(values, list) or len(values) != length:
        raise ForecastError(
            "file",
            f"{where}: hourly.{name} is not a list as long as hourly.time",
            "parallel arrays",
            code="forecast_json_not_parallel",
            params={**at, "variable": f"hourly.{name}"},
        )
    out: list[float | None] = []
    for v in values:
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
            raise ForecastError(
                "file",
                f"{where}: hourly.{name} holds {v!r}",
                "numbers or null",
                code="forecast_json_not_a_number",
                params={**at, "variable": f"hourly.{name}", "value": repr(v)[:40]},
            )
        out.append(None if v is None else float(v))
    return out


def _time(text: str, zone: dt.timezone) -> dt.datetime:
    moment = dt.datetime.fromisoformat(text)
    return (moment.replace(tzinfo=zone) if moment.tzinfo is None else moment).astimezone(dt.timezone.utc)


UNIX_TIME_RANGE = (dt.datetime(1970, 1, 1, tzinfo=dt.timezone.utc), dt.datetime(2200, 1, 1, tzinfo=dt.timezone.utc))


def _open_meteo_times(raw: Any, zone: dt.timezone, where: str, at: dict[str, Any]) -> list[dt.datetime]:
    """hourly.time: ISO 8601 local times in the response's utc_offset_seconds (the default), or, with
    `timeformat=unixtime`, whole seconds since 1970 that are UTC whatever the offset (Open-Meteo's
    documentation: "all time values are in GMT+0")."""
    if isinstance(raw, list) and raw and all(isinstance(t, int) and not isinstance(t, bool) for t in raw):
        low, high = (int(m.timestamp()) for m in UNIX_TIME_RANGE)
        for t in raw:
            if not low <= t < high:
                raise ForecastError(
                    "file",
                    f"{where}: hourly.time holds {t}, no time in seconds since 1970",
                    "Unix times of 1970 to 2199",
                    code="forecast_not_a_time",
                    params={**at, "value": str(t)[:40]},
                )
        return [dt.datetime.fromtimestamp(t, dt.timezone.utc) for t in raw]
    if not isinstance(raw, list) or not all(isinstance(t, str) for t in raw):
        raise ForecastError(
            "file",
            f"{where}: hourly.time is not a list of times",
            "ISO 8601 times, or Unix times (timeformat=unixtime)",
            code="forecast_json_no_time_list",
            params=at,
        )
    times = []
    for text in raw:
        try:
            times.append(_time(text, zone))
        except ValueError:
            raise ForecastError(
                "file",
                f"{where}: hourly.time holds a value that is no time",
                "ISO 8601 times",
                code="forecast_not_a_time",
                params={**at, "value": text[:40]},
            ) from None
    return times


def open_meteo_series(response: Any, where: str, at: dict[str, Any] | None = None) -> PointSeries:
    """One Open-Meteo Marine response (one point): hourly.time in the response's utc_offset_seconds.
    `where` names it in English (`response 2`), `at` the same as params (`{"response": 2}`)."""
    at = at or {}
    if not isinstance(response, dict) or not isinstance(response.get("hourly"), dict):
        raise ForecastError(
            "file",
            f"{where}: no hourly block",
            "an Open-Meteo Marine response with hourly arrays",
            code="forecast_json_no_hourly",
            params=at,
        )
    if response.get("error"):
        reason = str(response.get("reason"))[:200]
        raise ForecastError(
            "file",
            f"{where}: the provider answered an error: {reason}",
            code="forecast_json_provider_error",
            params={**at, "reason": reason},
        )
    hourly, units = response["hourly"], response.get("hourly_units") or {}
    for name, unit in (("wave_height", "m"), ("wave_period", "s")):
        if name in units and units[name] != unit:
            raise ForecastError(
                "file",
                f"{where}: hourly.{name} is in {units[name]!r}",
                unit,
                code="forecast_json_wrong_unit",
                params={**at, "variable": f"hourly.{name}", "unit": str(units[name])[:40], "expected": unit},
            )
    lat: Any = response.get("latitude")
    lon: Any = response.get("longitude")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (lat, lon)):
        raise ForecastError(
            "file",
            f"{where}: no latitude/longitude",
            "the response's latitude and longitude",
            code="forecast_json_no_position",
            params=at,
        )
    offset = response.get("utc_offset_seconds", 0)
    if not isinstance(offset, int) or abs(offset) > 14 * 3600:
        raise ForecastError(
            "file",
            f"{where}: utc_offset_seconds {offset!r}",
            "whole seconds within ±14 h",
            code="forecast_json_bad_utc_offset",
            params={**at, "value": repr(offset)[:40]},
        )
    zone = dt.timezone(dt.timedelta(seconds=offset))
    times = _open_meteo_times(hourly.get("time"), zone, where, at)
    _increasing(times, where, at)
    n = len(times)
    for name in ("wave_height", "wave_period"):
        if name not in hourly:
            # A request for swell (or wind-sea) only: its partitions are not the whole sea.
            raise ForecastError(
                "file",
                f"{where}: no hourly.{name} (the total sea's; swell or wind-wave values alone are not read)",
                "hourly=wave_height,wave_period in the request",
                code="forecast_json_missing_variable",
                params={**at, "variable": f"hourly.{name}"},
            )
    hs = _number_list(hourly.get("wave_height"), where, at, "wave_height", n, True)
    t1 = _number_list(hourly.get("wave_period"), where, at, "wave_period", n, True)
    dirs = [
        None if d is None else d % 360.0
        for d in _number_list(hourly.get("wave_direction"), where, at, "wave_direction", n, False)
    ]
    check_values(hs, t1, where, at)
    return PointSeries(times, hs, t1, dirs, float(lat), float(lon), period="open_meteo_wave_period")


def parse_open_meteo(data: bytes, source: str, points: Sequence[RoutePoint], issued_at: dt.datetime) -> RouteForecast:
    """A response, or a list of responses (one per point). A route with waypoints: each response is
    placed at the nearest route point (at most OPEN_METEO_MAX_OFFSET_KM away); a route known only by
    its length takes a single response for the whole route."""
    try:
        document = json.loads(data)
    except (ValueError, UnicodeDecodeError, RecursionError):  # RecursionError: brackets nested too deep
        raise ForecastError(
            "file", "the file is not valid JSON", "Open-Meteo Marine JSON", code="forecast_json_invalid"
        ) from None
    responses = document if isinstance(document, list) else [document]
    if not responses:
        raise ForecastError(
            "file",
            "an empty list of responses",
            "at least one Open-Meteo response",
            code="forecast_json_empty_list",
        )
    series = [open_meteo_series(r, f"response {i + 1}", {"response": i + 1}) for i, r in enumerate(responses)]
    if not points:
        if len(series) != 1:
            raise ForecastError(
                "file",
                f"{len(series)} points for a route without waypoints",
                "one point, or waypoints on the route",
                code="forecast_json_points_without_waypoints",
                params={"points": len(series)},
            )
        s = series[0]
        return RouteForecast(
            "open_meteo",
            source,
            aware(issued_at, "issued_at"),
            [PointSeries(s.times, s.hs_m, s.period_s, s.dir_deg, s.lat, s.lon, period=s.period)],
        )
    placed = []
    for i, s in enumerate(series):
        # An Open-Meteo series always has its place (open_meteo_series).
        nearest = min(points, key=lambda p: distance_km(p.lat, p.lon, s.lat, s.lon))  # type: ignore[arg-type]
        off = distance_km(nearest.lat, nearest.lon, s.lat, s.lon)  # type: ignore[arg-type]
        if off > OPEN_METEO_MAX_OFFSET_KM:
            raise ForecastError(
                "file",
                f"response {i + 1} at {s.lat:.4f}, {s.lon:.4f} is {off:.0f} km from the route",
                f"points within {OPEN_METEO_MAX_OFFSET_KM:g} km of the route",
                code="forecast_json_off_route",
                params={
                    "response": i + 1,
                    "lat": round(s.lat, 4),  # type: ignore[arg-type]
                    "lon": round(s.lon, 4),  # type: ignore[arg-type]
                    "distance_km": round(off),
                    "max_km": OPEN_METEO_MAX_OFFSET_KM,
                },
            )
        placed.append(
            PointSeries(
                s.times,
                s.hs_m,
                s.period_s,
                s.dir_deg,
                s.lat,
                s.lon,
                nearest.along_km,
                nearest.course_deg,
                period=s.period,
            )
        )
    return RouteForecast("open_meteo", source, aware(issued_at, "issued_at"), placed, points[-1].along_km)


# --- GRIB2 -------------------------------------------------------------------------------------------


def _grib_messages(data: bytes) -> list[bytes]:
    """The file's GRIB messages (section 0 carries each one's length); edition 2 only, within the caps
    on messages and declared grid points."""
    messages: list[bytes] = []
    at = values = 0
    while True:
        start = data.find(b"GRIB", at)
        if start < 0:
            break
        if len(messages) == MAX_GRIB_MESSAGES:
            raise ForecastError(
                "file",
                f"more than {MAX_GRIB_MESSAGES} GRIB2 messages",
                f"at most {MAX_GRIB_MESSAGES} messages",
                code="forecast_grib_too_many_messages",
                params={"max_messages": MAX_GRIB_MESSAGES},
            )
        if len(data) < start + 16:
            raise ForecastError(
                "file",
                "the GRIB file is cut short",
                "whole GRIB2 messages",
                code="forecast_grib_cut_short",
                params={"byte": start},
            )
        edition = data[start + 7]
        if edition != 2:
            raise ForecastError(
                "file",
                f"GRIB edition {edition} at byte {start}",
                "GRIB edition 2",
                code="forecast_grib_edition",
                params={"edition": edition, "byte": start},
            )
        length = int.from_bytes(data[start + 8 : start + 16], "big")
        if length < 16 or start + length > len(data) or data[start + length - 4 : start + length] != b"7777":
            raise ForecastError(
                "file",
                f"the GRIB2 message at byte {start} is cut short or damaged",
                "whole GRIB2 messages",
                code="forecast_grib_damaged",
                params={"byte": start},
            )
        message = data[start : start + length]
        messages.append(message)
        points = _declared_points(message, start, len(messages))
        if message[6] == 10:  # discipline 10 (oceanographic): the fields that may be decoded
            values += sum(points)
        if values > MAX_GRID_VALUES:
            raise ForecastError(
                "file",
                f"the wave fields declare more than {MAX_GRID_VALUES} grid points",
                f"at most {MAX_GRID_VALUES} grid points over all fields",
                code="forecast_grib_too_many_values",
                params={"max_values": MAX_GRID_VALUES},
            )
        at = start + length
    if not messages:
        raise ForecastError("file", "no GRIB2 message in the file", "GRIB2", code="forecast_grib_no_message")
    return messages


def _declared_points(message: bytes, byte: int, number: int) -> list[int]:
    """The points each field of a message that would be read declares (one per data representation
    section; a wave parameter _read_fields reads, by its product section), read from its sections: the
    grid's numberOfDataPoints, Ni × Nj for a latitude/longitude grid (template 3.0), the values of
    section 5; the largest of them. Every field's points are held to MAX_GRID_POINTS, read or not."""
    fields, grid, at, read = [], 0, 16, True
    while at < len(message) - 4:
        size = int.from_bytes(message[at : at + 4], "big")
        if size < 5 or at + size > len(message) - 4:
            raise ForecastError(
                "file",
                f"the GRIB2 message at byte {byte} is cut short or damaged",
                "whole GRIB2 messages",
                code="forecast_grib_damaged",
                params={"byte": byte + at},
            )
        section = message[at : at + size]
        declared = 0
        if section[4] == 3 and size >= 14:
            grid = int.from_bytes(section[6:10], "big")
            if int.from_bytes(section[12:14], "big") == 0 and size >= 38:
                grid = max(grid, int.from_bytes(section[30:34], "big") * int.from_bytes(section[34:38], "big"))
            declared = grid
        elif section[4] == 4 and size >= 11:
            template, category, parameter = int.from_bytes(section[7:9], "big"), section[9], section[10]
            read = category == 0 and parameter in READ_PARAMETERS and template not in PERIOD_RANGE_TEMPLATES
        elif section[4] == 5 and size >= 9:
            declared = max(grid, int.from_bytes(section[5:9], "big"))
            if read:
                fields.append(declared)
        if declared > MAX_GRID_POINTS:
            raise ForecastError(
                "file",
                f"GRIB2 message {number} declares a grid of {declared} points (at most {MAX_GRID_POINTS})",
                f"at most {MAX_GRID_POINTS} grid points per field",
                code="forecast_grib_grid_too_large",
                params={"message": number, "points": declared, "max_points": MAX_GRID_POINTS},
            )
        at += size
    return fields


class _Field:
    """One GRIB2 field on a regular lat/lon grid, in ascending latitude and longitude."""

    def __init__(self, handle: Any, ec: Any, where: str, at: dict[str, Any]) -> None:
        get = ec.codes_get
        grid = get(handle, "gridType")
        if grid != "regular_ll":
            raise ForecastError(
                "file",
                f"{where}: grid {grid!r}",
                "a regular latitude/longitude grid (regular_ll)",
                code="forecast_grib_grid_type",
                params={**at, "grid": str(grid)[:40]},
            )
        if get(handle, "jPointsAreConsecutive") or get(handle, "iScansNegatively"):
            raise ForecastError(
                "file",
                f"{where}: an unsupported scanning mode",
                "rows of increasing longitude",
                code="forecast_grib_scanning_mode",
                params=at,
            )
        ni, nj = get(handle, "Ni"), get(handle, "Nj")
        if ni < 2 or nj < 2:
            raise ForecastError(
                "file",
                f"{where}: a {ni}×{nj} grid",
                "at least 2×2 grid points",
                code="forecast_grib_grid_too_small",
                params={**at, "ni": ni, "nj": nj},
            )
        values = np.asarray(ec.codes_get_values(handle), dtype=float).reshape(nj, ni)
        if get(handle, "bitmapPresent"):
            values[values == get(handle, "missingValue")] = np.nan
        lat0, lat1 = get(handle, "latitudeOfFirstGridPointInDegrees"), get(handle, "latitudeOfLastGridPointInDegrees")
        lon0, lon1 = get(handle, "longitudeOfFirstGridPointInDegrees"), get(handle, "longitudeOfLastGridPointInDegrees")
        if lon1 < lon0:
            lon1 += 360.0
        lats, lons = np.linspace(lat0, lat1, nj), np.linspace(lon0, lon1, ni)
        if lats[0] > lats[-1]:
            lats, values = lats[::-1], values[::-1]
        self.lats, self.lons, self.values = lats, lons, values
        self.grid_key = (ni, nj, round(lat0, 6), round(lat1, 6), round(lon0, 6), round(lon1, 6))


def _cell(lats: np.ndarray, lons: np.ndarray, lat: float, lon: float) -> tuple[int, int, float, float] | None:
    lon = lons[0] + (lon - lons[0]) % 360.0
    if not (lats[0] <= lat <= lats[-1] and lons[0] <= lon <= lons[-1]):
        return None
    j = min(int(np.searchsorted(lats, lat, side="right")) - 1, len(lats) - 2)
    i = min(int(np.searchsorted(lons, lon, side="right")) - 1, len(lons) - 2)
    return j, i, (lat - lats[j]) / (lats[j + 1] - lats[j]), (lon - lons[i]) / (lons[i + 1] - lons[i])


def sample_grid(
    lats: np.ndarray,
    lons: np.ndarray,
    hs: np.ndarray,
    others: Sequence[np.ndarray],
    lat: float,
    lon: float,
    where: str,
    at: dict[str, Any] | None = None,
) -> tuple[float, list[float], list[str]]:
    """H1/3 (and the other fields, paired with it) at one place. All four surrounding nodes at sea:
    bilinear. Some on land (missing): the highest H1/3 of the sea nodes, with that node's other
    values (never an average with land, which would understate the sea at the coast), flagged
    `coastal_sample`. All four on land: the highest of the sea nodes one cell further out, flagged;
    none there either: refused (the point is on land for this grid)."""
    cell = _cell(lats, lons, lat, lon)
    if cell is None:
        raise ForecastError(
            "waypoints",
            f"{where} ({lat:.4f}, {lon:.4f}) is outside the forecast grid",
            f"latitude {lats[0]:g}..{lats[-1]:g}, longitude {lons[0]:g}..{lons[-1]:g}",
            code="forecast_point_outside_grid",
            params={
                **(at or {}),
                "lat": round(lat, 4),
                "lon": round(lon, 4),
                "lat_min": float(lats[0]),
                "lat_max": float(lats[-1]),
                "lon_min": float(lons[0]),
                "lon_max": float(lons[-1]),
            },
        )
    j, i, fy, fx = cell
    block = hs[j : j + 2, i : i + 2]
    if not np.isnan(block).any():
        w = np.array([[(1 - fy) * (1 - fx), (1 - fy) * fx], [fy * (1 - fx), fy * fx]])
        return float((w * block).sum()), [float((w * o[j : j + 2, i : i + 2]).sum()) for o in others], []
    for ring in range(COAST_SEARCH_CELLS + 1):
        j0, j1 = max(j - ring, 0), min(j + 2 + ring, len(lats))
        i0, i1 = max(i - ring, 0), min(i + 2 + ring, len(lons))
        near = hs[j0:j1, i0:i1]
        if not np.isnan(near).all():
            jj, ii = np.unravel_index(int(np.nanargmax(near)), near.shape)
            return float(near[jj, ii]), [float(o[j0 + jj, i0 + ii]) for o in others], ["coastal_sample"]
    raise ForecastError(
        "waypoints",
        f"{where} ({lat:.4f}, {lon:.4f}) is on land for the forecast grid",
        "waypoints at sea, within one grid cell of a sea node",
        code="forecast_point_on_land",
        params={**(at or {}), "lat": round(lat, 4), "lon": round(lon, 4)},
    )


def parse_grib2(data: bytes, source: str, points: Sequence[RoutePoint]) -> RouteForecast:
    """H1/3 and the mean period (and direction, if present) of every forecast step, sampled at the
    route's points. Needs waypoints: a grid says nothing about a route known only by its length."""
    import eccodes as ec  # imported here: the library loads only when a GRIB2 file is read

    if not points:
        raise ForecastError(
            "waypoints",
            "a GRIB2 forecast needs the route's waypoints",
            "a route with 2 to 200 waypoints",
            code="forecast_grib_needs_waypoints",
        )
    with _ECCODES_LOCK:
        fields, references, grids = _read_fields(ec, data)
    return _sample_fields(fields, references, grids, source, points)


def _read_fields(ec: Any, data: bytes) -> tuple[dict[tuple[int, dt.datetime], _Field], set[dt.datetime], set[tuple]]:
    fields: dict[tuple[int, dt.datetime], _Field] = {}
    references: set[dt.datetime] = set()
    grids: set[tuple] = set()
    for number, message in enumerate(_grib_messages(data), start=1):
        where, at = f"GRIB2 message {number}", {"message": number}
        try:
            handle = ec.codes_new_from_message(message)
        except Exception as exc:  # ecCodes raises its own family; any is a bad file
            raise ForecastError(
                "file",
                f"{where} cannot be decoded: {str(exc)[:200]}",
                "valid GRIB2",
                code="forecast_grib_undecodable",
                params={**at, "reason": str(exc)[:200]},
            ) from None
        try:
            if (ec.codes_get(handle, "discipline"), ec.codes_get(handle, "parameterCategory")) != (10, 0):
                continue
            parameter = ec.codes_get(handle, "parameterNumber")
            if parameter not in READ_PARAMETERS:
                continue
            if ec.codes_get(handle, "productDefinitionTemplateNumber") in PERIOD_RANGE_TEMPLATES:
                continue
            references.add(_grib_time(ec.codes_get(handle, "dataDate"), ec.codes_get(handle, "dataTime")))
            valid = _grib_time(ec.codes_get(handle, "validityDate"), ec.codes_get(handle, "validityTime"))
            field = _Field(handle, ec, where, at)
        except ForecastError:
            raise
        except Exception as exc:
            raise ForecastError(
                "file",
                f"{where}: {str(exc)[:200]}",
                "valid GRIB2",
                code="forecast_grib_undecodable",
                params={**at, "reason": str(exc)[:200]},
            ) from None
        finally:
            ec.codes_release(handle)
        if (parameter, valid) in fields:
            raise ForecastError(
                "file",
                f"{where}: a second field {parameter} for {valid.isoformat()}",
                "one field per parameter and time",
                code="forecast_grib_duplicate_field",
                params={**at, "parameter": parameter, "time": valid.isoformat()},
            )
        fields[(parameter, valid)] = field
        grids.add(field.grid_key)
    return fields, references, grids


def _sample_fields(
    fields: dict[tuple[int, dt.datetime], _Field],
    references: set[dt.datetime],
    grids: set[tuple],
    source: str,
    points: Sequence[RoutePoint],
) -> RouteForecast:
    hs_times = sorted(t for p, t in fields if p == HS_PARAMETER)
    if not hs_times:
        raise ForecastError(
            "file",
            "no significant wave height (GRIB2 10/0/3) in the file",
            "a GRIB2 wave forecast with swh",
            code="forecast_grib_no_wave_height",
        )
    if len(hs_times) > MAX_STEPS:
        raise ForecastError(
            "file",
            f"{len(hs_times)} forecast times of H1/3 (at most {MAX_STEPS})",
            f"at most {MAX_STEPS} forecast times",
            code="forecast_grib_too_many_steps",
            params={"steps": len(hs_times), "max_steps": MAX_STEPS},
        )
    if len(hs_times) == 1:
        raise ForecastError(
            "file",
            f"GRIB2: one forecast time only ({hs_times[0].isoformat()}); wave services publish one step to a "
            "file: send the run's files together (the file field repeated, or one zip or tar of them), or "
            "concatenated (cat f000.grib2 f003.grib2 > run.grib2)",
            "at least two forecast times of one run",
            code="forecast_grib_one_step",
            params={"format": "gpv_grib2", "time": hs_times[0].isoformat()},
        )
    if len(references) > 1:
        raise ForecastError(
            "file",
            "fields from more than one model run",
            "one reference time in a forecast",
            code="forecast_grib_several_runs",
            params={"reference_times": sorted(t.isoformat() for t in references)},
        )
    if len(grids) > 1:
        raise ForecastError(
            "file", "fields on different grids", "one grid for every field", code="forecast_grib_several_grids"
        )
    found = next(((p, k) for p, k in PERIOD_PARAMETERS if all((p, t) in fields for t in hs_times)), None)
    if found is None:
        raise ForecastError(
            "file",
            "no wave period of the total sea at every step",
            "one of GRIB2 10/0/" + ", 10/0/".join(str(p) for p, _ in PERIOD_PARAMETERS),
            code="forecast_grib_no_mean_period",
        )
    period, kind = found
    direction = next((p for p in DIRECTION_PARAMETERS if all((p, t) in fields for t in hs_times)), None)
    _increasing(hs_times, "GRIB2", {"format": "gpv_grib2"})
    grid = fields[(HS_PARAMETER, hs_times[0])]
    hs_stack = np.stack([fields[(HS_PARAMETER, t)].values for t in hs_times])
    t1_stack = np.stack([fields[(period, t)].values for t in hs_times])
    dir_stack = None if direction is None else np.stack([fields[(direction, t)].values for t in hs_times])
    out = []
    for n, point in enumerate(points):
        where, at = f"route point {n + 1}", {"point": n + 1}
        hs: list[float | None] = []
        t1: list[float | None] = []
        dirs: list[float | None] = []
        flags: set[str] = set()
        for k in range(len(hs_times)):
            others = [t1_stack[k]] + (
                [] if dir_stack is None else [_unit(dir_stack[k], np.sin), _unit(dir_stack[k], np.cos)]
            )
            h, rest, f = sample_grid(grid.lats, grid.lons, hs_stack[k], others, point.lat, point.lon, where, at)
            hs.append(h)
            t1.append(None if math.isnan(rest[0]) else rest[0])
            dirs.append(
                None
                if dir_stack is None or any(math.isnan(v) for v in rest[1:])
                else math.degrees(math.atan2(rest[1], rest[2])) % 360.0
            )
            flags.update(f)
        check_values(hs, t1, where, at)
        out.append(
            PointSeries(
                hs_times, hs, t1, dirs, point.lat, point.lon, point.along_km, point.course_deg, sorted(flags), kind
            )
        )
    return RouteForecast("gpv_grib2", source, min(references), out, points[-1].along_km)


def _unit(directions_deg: np.ndarray, fn: Any) -> np.ndarray:
    """Directions are averaged as unit vectors (so 350° and 10° give 0°, not 180°)."""
    return fn(np.radians(directions_deg))


def _grib_time(date: int, time: int) -> dt.datetime:
    return dt.datetime(date // 10000, date // 100 % 100, date % 100, time // 100, time % 100, tzinfo=dt.timezone.utc)
