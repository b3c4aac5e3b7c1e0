"""Every parser of an uploaded file, fuzzed: GRIB2, Open-Meteo JSON and the forecast CSV; phyphox (CSV
and zip), Physics Toolbox and the generic recording CSV. Whatever the bytes, a parser answers with its
own refusal (ForecastError, RecordingError) or a result, never another exception (which the API would
answer as a 500), and never takes more than the upload's memory cap.

Hypothesis with generated structures: valid files mutated (bytes flipped, cut, repeated, spliced), and
files built from the formats' own pieces (headers, numbers, times, separators) in random order. Bounded
in the suite (FUZZ_EXAMPLES per parser, derandomised); `make fuzz` runs SAFESPEED_FUZZ_EXAMPLES of them
with fresh randomness."""

from __future__ import annotations

import datetime as dt
import io
import json
import os
import resource
import tarfile
import zipfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from safespeed.analysis.parse import RecordingError, parse_recording
from safespeed.forecasts.formats import detect_format, issued_from_csv, joined_files, parse_forecast
from safespeed.forecasts.geo import sample_route
from safespeed.forecasts.series import ForecastError
from tests.forecasts.gribgen import grib2_forecast
from tests.forecasts.makers import WAYPOINTS, csv_forecast, help_csv, open_meteo_file, open_meteo_response
from tests.recordings import synth

FUZZ_EXAMPLES = int(os.environ.get("SAFESPEED_FUZZ_EXAMPLES", "60"))
LONG_RUN = "SAFESPEED_FUZZ_EXAMPLES" in os.environ
MEMORY_CAP_BYTES = 512 * 2**20
"""The most one parse may take (issue 26: a single upload's parse stays under 512 MB)."""
FUZZ = settings(
    max_examples=FUZZ_EXAMPLES,
    derandomize=not LONG_RUN,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
START = dt.datetime(2026, 12, 22, 0, 0, tzinfo=dt.timezone.utc)
POINTS = sample_route(WAYPOINTS)

GRIB = grib2_forecast(
    START,
    [0, 3],
    {3: lambda la, lo, s: 1.0 + 0 * la, 25: lambda la, lo, s: 5.0 + 0 * la, 14: lambda la, lo, s: 140.0 + 0 * la},
    step_deg=0.25,
)
OPEN_METEO = open_meteo_file(
    [open_meteo_response(lat, lon, START, 6, lambda k: 1.0 + 0.1 * k, lambda k: 5.0) for lat, lon in WAYPOINTS]
)
FORECAST_CSV = csv_forecast(START, 6, lambda k: 1.0 + 0.1 * k, lambda k: 5.0, lambda k: 135.0, issued_at=START)
HELP_CSV = help_csv(START, 12, "Asia/Tokyo", issued_at="2026/12/22 9:00").decode().encode("cp932")
CROSSING = synth.crossing(50, 70, seed=7, speed_steps=((35.0, 20.0), (70.0, 24.0)))
RECORDINGS = {
    "phyphox.csv": synth.phyphox_csv(CROSSING),
    "phyphox_de.csv": synth.phyphox_csv(CROSSING, locale="de"),
    "phyphox.zip": synth.phyphox_zip(CROSSING),
    "toolbox.csv": synth.physics_toolbox_csv(CROSSING),
    "toolbox_clock.csv": synth.physics_toolbox_csv(CROSSING, clock=True),
    "generic.csv": synth.generic_csv(CROSSING, with_speed=True),
}


@st.composite
def mutated(draw: st.DrawFn, original: bytes) -> bytes:
    """The file with a few edits: bytes overwritten, a stretch cut out, repeated or spliced in."""
    data = bytearray(original)
    for _ in range(draw(st.integers(1, 6))):
        if not data:
            break
        at = draw(st.integers(0, len(data) - 1))
        kind = draw(st.sampled_from(["flip", "cut", "repeat", "insert", "truncate"]))
        span = draw(st.integers(1, 64))
        if kind == "flip":
            data[at : at + span] = draw(st.binary(min_size=span, max_size=span))
        elif kind == "cut":
            del data[at : at + span]
        elif kind == "repeat":
            data[at:at] = data[at : at + span] * draw(st.integers(1, 50))
        elif kind == "insert":
            data[at:at] = draw(st.binary(max_size=span))
        else:
            del data[at:]
    return bytes(data)


NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(["", "nan", "-0", "1e309", "1,5", "１．５", "0x10", "=HYPERLINK(\"x\")", "\"1.0\"", " "]),
)
TIMES = st.one_of(
    st.datetimes(min_value=dt.datetime(1, 1, 1), max_value=dt.datetime(9999, 12, 31)).map(lambda t: t.isoformat()),
    st.sampled_from(["2026-12-22 14:00", "2026/12/22 12:00", "2026-12-22T00:00:00+09:00", "24:00", "T", "Z",
                     "2026/1/5 6:00:59.9", "2026/12/31 24:00", "0001/1/1 0:00", "9999/12/31 23:59", "2026/02/30 1:00"]),
)


@st.composite
def csv_text(draw: st.DrawFn, headers: list[str]) -> bytes:
    """A CSV from the format's own pieces: some of its header names, then rows of numbers and times."""
    sep = draw(st.sampled_from([",", ";", "\t", "|"]))
    names = draw(st.lists(st.sampled_from(headers), min_size=1, max_size=8))
    lines = [sep.join(names)]
    for _ in range(draw(st.integers(0, 40))):
        lines.append(sep.join(draw(st.one_of(NUMBERS, TIMES)) for _ in range(draw(st.integers(0, 8)))))
    prefix = draw(st.sampled_from(["", "# issued_at: 2026-12-22T00:00:00Z\n", "\ufeff", "# issued_at: 9999-99\n"]))
    return (prefix + "\n".join(lines) + "\n").encode("utf-8", "surrogatepass")


JSON_VALUES = st.recursive(
    st.one_of(st.none(), st.booleans(), st.floats(), st.integers(), st.text(max_size=20), TIMES),
    lambda inner: st.lists(inner, max_size=8) | st.dictionaries(st.text(max_size=12), inner, max_size=6),
    max_leaves=40,
)
OPEN_METEO_KEYS = ["latitude", "longitude", "hourly", "time", "wave_height", "wave_period", "wave_direction",
                   "utc_offset_seconds", "timezone", "hourly_units", "wind_wave_period", "swell_wave_period"]


@st.composite
def open_meteo_like(draw: st.DrawFn) -> bytes:
    """Open-Meteo's keys with values of any JSON type, at any depth."""
    def response() -> dict:
        keys = draw(st.lists(st.sampled_from(OPEN_METEO_KEYS), max_size=len(OPEN_METEO_KEYS)))
        body: dict = {k: draw(JSON_VALUES) for k in keys}
        if draw(st.booleans()):
            body["hourly"] = {k: draw(JSON_VALUES) for k in draw(st.lists(st.sampled_from(OPEN_METEO_KEYS)))}
        return body

    top = [response() for _ in range(draw(st.integers(1, 3)))]
    return json.dumps(top if len(top) > 1 or draw(st.booleans()) else top[0]).encode()


def _within_cap(parse, *args, **kwargs):
    """The parse, its refusal allowed, under the memory cap: the process's address space is held to what it
    holds now plus the cap, so a parse that would take more fails here as it would in the upload's worker."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/status") as status:
        size = next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmSize:"))
    resource.setrlimit(resource.RLIMIT_AS, (size + MEMORY_CAP_BYTES, hard))
    try:
        return parse(*args, **kwargs)
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def _forecast(data: bytes, issued_at: dt.datetime | None = None, time_zone: str | None = None) -> None:
    """As the upload's parse does it: a CSV's own issue time if none is given, times without an offset in
    the route's zone."""
    try:
        if issued_at is None and detect_format(data) == "csv":
            issued_at = issued_from_csv(data)
        _within_cap(parse_forecast, data, "fuzz", POINTS, issued_at=issued_at, time_zone=time_zone)
    except ForecastError:
        pass


def _forecast_files(files: list[tuple[str, bytes]]) -> None:
    try:
        _within_cap(lambda: parse_forecast(joined_files(files), "fuzz", POINTS, issued_at=None))
    except ForecastError:
        pass


def _archive(kind: str, members: list[tuple[str, bytes]]) -> bytes:
    buffer = io.BytesIO()
    if kind == "zip":
        with zipfile.ZipFile(buffer, "w") as archive:
            for name, content in members:
                archive.writestr(name, content)
    else:
        with tarfile.open(fileobj=buffer, mode="w:gz" if kind == "tar.gz" else "w") as archive:
            for name, content in members:
                info = tarfile.TarInfo(name)
                info.size = len(content)
                archive.addfile(info, io.BytesIO(content))
    return buffer.getvalue()


FORECAST_FILES = [GRIB, GRIB[: len(GRIB) // 2], OPEN_METEO, FORECAST_CSV, b""]


def _recording(data: bytes, name: str) -> None:
    try:
        _within_cap(parse_recording, data, name)
    except RecordingError:
        pass


@FUZZ
@given(data=mutated(GRIB))
def test_grib2_mutated(data):
    _forecast(data)


@FUZZ
@given(data=st.one_of(mutated(OPEN_METEO), open_meteo_like()))
def test_open_meteo(data):
    _forecast(data)


@FUZZ
@given(data=st.one_of(mutated(FORECAST_CSV), csv_text(["time", "時刻", "H1/3", "有義波高", "T1", "平均周期", "Tp",
                                                           "wave_period", "direction", "波向", "hs_m", "t1_s"])))
def test_forecast_csv(data):
    _forecast(data)


@FUZZ
@given(data=st.one_of(mutated(HELP_CSV), csv_text(["時刻", "日時", "有義波高(m)", "平均周期（秒）", "T1 [s]", "波向",
                                                       "ピーク周期", "有義波周期"]).map(lambda b: b.decode().encode("cp932", "replace"))),
       issued_at=st.sampled_from([None, dt.datetime(2026, 12, 22, 9, 0), START]),
       zone=st.sampled_from(["Asia/Tokyo", "Pacific/Chatham", "Europe/London"]))
def test_forecast_csv_on_the_route_clock(data, issued_at, zone):
    _forecast(data, issued_at, zone)


@pytest.mark.parametrize("name", sorted(RECORDINGS))
@FUZZ
@given(data=st.data())
def test_recording_mutated(name, data):
    _recording(data.draw(mutated(RECORDINGS[name])), name)


@FUZZ
@given(data=csv_text(["Time (s)", "X (m/s^2)", "Linear Acceleration z (m/s^2)", "time", "gFx", "gFy", "gFz", "TgF",
                      "t", "az", "az_g", "az_mps2", "ax", "ay", "speed_kn", "Zeit (s)", "Beschleunigung z (m/s^2)"]))
def test_recording_csv_built(data):
    _recording(data, "built.csv")


@FUZZ
@given(members=st.lists(st.tuples(st.sampled_from(["Accelerometer.csv", "Linear Acceleration.csv", "Location.csv",
                                                   "meta/device.csv", "../x.csv", "a" * 300]),
                                  st.sampled_from(sorted(RECORDINGS.values()))), max_size=4))
def test_recording_zip_built(members):
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, content in members:
            archive.writestr(name, content)
    _recording(buffer.getvalue(), "built.zip")


@FUZZ
@given(kind=st.sampled_from(["zip", "tar", "tar.gz"]), data=st.data(),
       members=st.lists(st.tuples(st.sampled_from(["f000.grib2", "f003.grib2", "a/b/f006.grib2", "f000.grib2.idx",
                                                   "__MACOSX/._f000", ".hidden", "../x.grib2", "a" * 300]),
                                  st.sampled_from(FORECAST_FILES)), max_size=4))
def test_forecast_archive_built_then_mutated(kind, data, members):
    """A run's files in a zip or tar (the upload's archive), whole or with a few edits, alone or beside a file."""
    archive = _archive(kind, members)
    if data.draw(st.booleans()):
        archive = data.draw(mutated(archive))
    _forecast_files([("run." + kind, archive), *data.draw(st.lists(st.sampled_from(
        [("f009.grib2", GRIB), ("notes.csv", FORECAST_CSV)]), max_size=1))])
