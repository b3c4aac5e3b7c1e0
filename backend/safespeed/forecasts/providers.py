"""Where an organisation's forecasts come from besides uploads: the newest model run's GRIB2 files in
its drop directory, or the Open-Meteo Marine service at the installation's configured base URL (one request per
waypoint). Nothing is fetched unless that URL is configured."""

from __future__ import annotations

import datetime as dt
import json
import urllib.parse
import urllib.request
from collections.abc import Sequence
from pathlib import Path

from .formats import MAX_FILE_BYTES
from .series import FORECAST_ERROR_CODES, ForecastError

GRIB2_SUFFIXES = (".grib2", ".grb2", ".bin")
OPEN_METEO_HOURLY = "wave_height,wave_period,wave_direction"
OPEN_METEO_MAX_RESPONSE_BYTES = 5_000_000
FORECAST_DAYS = 3


class ProviderUnavailable(Exception):
    """The provider has nothing to give (no file, the service is down or answers an error). The message
    is English; `code` (a `provider_…` one of FORECAST_ERROR_CODES) and `params` say the same for
    translation."""

    def __init__(self, message: str, *, code: str, params: dict | None = None) -> None:
        if code not in FORECAST_ERROR_CODES:
            raise ValueError(f"unknown forecast error code {code!r}")
        super().__init__(message)
        self.message = message
        self.code = code
        self.params = dict(params or {})


def reference_time(head: bytes) -> dt.datetime | None:
    """The model run (reference time) a GRIB2 file's first message states in its section 1, read from
    its first bytes; None for a file that is not GRIB2 or says no valid time."""
    if len(head) < 35 or head[:4] != b"GRIB" or head[7] != 2 or head[20] != 1:
        return None
    try:
        return dt.datetime(
            int.from_bytes(head[28:30], "big"), head[30], head[31], head[32], head[33], head[34], tzinfo=dt.timezone.utc
        )
    except ValueError:
        return None


def newest_run(directory: Path, organisation: str) -> list[tuple[str, bytes]]:
    """The organisation's drop folder's newest model run: every GRIB2 file whose first message has the
    latest reference time (the services publish a run one step to a file), in name order. A folder whose
    files say no reference time gives its most recently modified file alone, for the parser to judge."""
    folder = directory / organisation
    files = (
        [p for p in folder.iterdir() if p.is_file() and p.suffix.lower() in GRIB2_SUFFIXES] if folder.is_dir() else []
    )
    if not files:
        raise ProviderUnavailable(
            f"no GRIB2 file in the drop directory for organisation {organisation}", code="provider_no_file"
        )
    runs: dict[dt.datetime, list[Path]] = {}
    for path in files:
        with path.open("rb") as handle:
            reference = reference_time(handle.read(64))
        if reference is not None:
            runs.setdefault(reference, []).append(path)
    chosen = (
        sorted(runs[max(runs)], key=lambda p: p.name)
        if runs
        else [max(files, key=lambda p: (p.stat().st_mtime_ns, p.name))]
    )
    size = sum(p.stat().st_size for p in chosen)
    if size > MAX_FILE_BYTES:
        raise ForecastError(
            "file",
            f"{chosen[0].name} and its run are too large" if len(chosen) > 1 else f"{chosen[0].name} is too large",
            f"at most {MAX_FILE_BYTES} bytes",
            code="provider_file_too_large",
            params={"file": chosen[0].name, "size_bytes": size, "max_bytes": MAX_FILE_BYTES},
        )
    return [(p.name, p.read_bytes()) for p in chosen]


def open_meteo_url(base_url: str, lat: float, lon: float) -> str:
    query = urllib.parse.urlencode(
        {
            "latitude": f"{lat:.5f}",
            "longitude": f"{lon:.5f}",
            "hourly": OPEN_METEO_HOURLY,
            "timezone": "GMT",
            "forecast_days": FORECAST_DAYS,
            "cell_selection": "sea",
        }
    )
    return f"{base_url.rstrip('/')}/v1/marine?{query}"


def fetch_open_meteo(base_url: str, waypoints: Sequence[tuple[float, float]], timeout_s: float) -> bytes:
    """One response per waypoint, as one JSON list (the upload format for several points)."""
    responses = []
    for lat, lon in waypoints:
        url = open_meteo_url(base_url, lat, lon)
        request = urllib.request.Request(url, headers={"Accept": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=timeout_s) as answer:  # the configured http(s) base URL only
                body = answer.read(OPEN_METEO_MAX_RESPONSE_BYTES + 1)
        except OSError as exc:  # URLError, HTTPError, timeouts: the service is unavailable
            raise ProviderUnavailable(
                f"the Open-Meteo service did not answer for {lat:.4f}, {lon:.4f}: {exc}",
                code="provider_unreachable",
                params={"lat": round(lat, 4), "lon": round(lon, 4)},
            ) from None
        if len(body) > OPEN_METEO_MAX_RESPONSE_BYTES:
            raise ProviderUnavailable(
                "the Open-Meteo answer is too large",
                code="provider_answer_too_large",
                params={"max_bytes": OPEN_METEO_MAX_RESPONSE_BYTES},
            )
        try:
            responses.append(json.loads(body))
        except ValueError:
            raise ProviderUnavailable(
                "the Open-Meteo service answered something that is not JSON", code="provider_answer_not_json"
            ) from None
    return json.dumps(responses).encode()
