"""Real GRIB2 wave forecasts as the services publish them (tests/data/real/forecasts/PROVENANCE.md), issue 25:
one forecast step to a file, so a run is several files, sent together (the `file` field repeated, a zip or a
tar), concatenated, or read from the drop directory by reference time; one step alone is refused saying how
to give several. The CLI and `GET …/departures` give the same departures for the same files.

NOAA's West Coast file is the analysis (f000) of one run; no second step of that run is public in a
repository, so its f003 is made here from the real f000: the same messages, with only their forecast time
set to 3 h by ecCodes (the real values, grid and packing kept)."""

from __future__ import annotations

import datetime as dt
import io
import json
import tarfile
import zipfile
from pathlib import Path

import pytest

from safespeed.cli import main
from safespeed.forecasts import service
from safespeed.forecasts.formats import _grib_messages, joined_files, parse_forecast
from safespeed.forecasts.geo import sample_route
from safespeed.forecasts.providers import newest_run
from safespeed.forecasts.series import ForecastError

REAL = Path(__file__).resolve().parents[1] / "data" / "real" / "forecasts"
WCOAST_F000 = "gdaswave.t00z.wcoast.0p16.f000.grib2"
REFERENCE = dt.datetime(2021, 11, 30, 0, 0, tzinfo=dt.timezone.utc)
MONTEREY = [(36.5, -122.5), (36.0, -122.2)]
"""The issue's route, off Monterey Bay: in the West Coast grid (25–50 N, 210–250 E)."""
BLOCK_ISLAND = [(41.2, -71.8), (41.6, -71.3)]
"""Inside the multi_1 Atlantic extracts (41–42 N, 288–289 E)."""


def _real(name: str) -> bytes:
    return (REAL / name).read_bytes()


def _restepped(data: bytes, hours: int) -> bytes:
    """The same messages with their forecast time set to `hours` (nothing else changed)."""
    import eccodes as ec

    out = bytearray()
    for message in _grib_messages(data):
        handle = ec.codes_new_from_message(message)
        try:
            ec.codes_set(handle, "forecastTime", hours)
            out += ec.codes_get_message(handle)
        finally:
            ec.codes_release(handle)
    return bytes(out)


@pytest.fixture(scope="module")
def run() -> list[tuple[str, bytes]]:
    f000 = _real(WCOAST_F000)
    return [("gdaswave.t00z.wcoast.0p16.f000.grib2", f000), ("gdaswave.t00z.wcoast.0p16.f003.grib2", _restepped(f000, 3))]


def _refusal(files, waypoints=MONTEREY) -> ForecastError:
    with pytest.raises(ForecastError) as caught:
        parse_forecast(joined_files(files), "test", sample_route(waypoints))
    return caught.value


def test_one_published_step_alone_is_refused_saying_how_to_give_several():
    error = _refusal([(WCOAST_F000, _real(WCOAST_F000))])
    assert error.code == "forecast_grib_one_step" and error.field == "file"
    assert error.params == {"format": "gpv_grib2", "time": "2021-11-30T00:00:00+00:00"}
    assert "file field repeated" in error.message and "zip or tar" in error.message and "cat f000" in error.message
    atlantic = _refusal([("f147", _real("multi_1.at_10m.t12z.f147.grib2"))], BLOCK_ISLAND)
    assert (atlantic.code, atlantic.params["time"]) == ("forecast_grib_one_step", "2020-09-09T15:00:00+00:00")


def test_the_run_read_together_repeated_concatenated_zipped_or_tarred(run):
    zipped = io.BytesIO()
    with zipfile.ZipFile(zipped, "w") as archive:
        for name, data in run:
            archive.writestr(f"gfs.20211130/00/wave/{name}", data)
        archive.writestr("gfs.20211130/00/wave/gdaswave.t00z.wcoast.0p16.f000.grib2.idx", b"1:0:d=2021113000:WIND")
        archive.writestr("__MACOSX/._f000", b"\x00\x05\x16\x07")
    tarred = io.BytesIO()
    with tarfile.open(fileobj=tarred, mode="w:gz") as archive:
        for name, data in run:
            info = tarfile.TarInfo(name)
            info.size = len(data)
            archive.addfile(info, io.BytesIO(data))
    points = sample_route(MONTEREY)
    answers = [
        parse_forecast(joined_files(files), "test", points).as_dict()
        for files in (run, [("run.grib2", run[0][1] + run[1][1])], [("run.zip", zipped.getvalue())],
                      [("run.tar.gz", tarred.getvalue())])
    ]
    assert all(a == answers[0] for a in answers[1:])
    first = answers[0]["points"][0]
    assert first["times"] == ["2021-11-30T00:00:00+00:00", "2021-11-30T03:00:00+00:00"]
    # NOAA's own values at the first waypoint: H1/3 1.79 m, primary wave mean period 11.15 s from 289.8°.
    assert first["hs_m"] == pytest.approx([1.79, 1.79]) and first["period_s"] == pytest.approx([11.15, 11.15])
    assert first["period"] == "grib2_perpw" and first["dir_deg"] == pytest.approx([289.8, 289.8], abs=0.05)
    assert len(answers[0]["points"]) == 32 and all(p["flags"] == [] for p in answers[0]["points"])


def test_files_of_two_runs_or_not_all_grib2_are_refused(run):
    runs = _refusal([run[0], ("f147", _real("multi_1.at_10m.t12z.f147.grib2"))])
    assert runs.code == "forecast_grib_several_runs"
    assert runs.params == {"reference_times": ["2020-09-03T12:00:00+00:00", "2021-11-30T00:00:00+00:00"]}
    mixed = _refusal([run[0], ("notes.csv", b"time,hs_m,t1_s\n")])
    assert (mixed.code, mixed.params) == ("forecast_files_not_grib2", {"files": 2, "file": "notes.csv"})
    broken = _refusal([("run.zip", b"PK\x03\x04" + b"\x00" * 40)])
    assert broken.code == "forecast_archive_unreadable" and broken.params["file"] == "run.zip"


@pytest.mark.parametrize(
    ("name", "code", "params"),
    [
        ("multi_1.at_10m.t00z.f005.grib2", "forecast_grib_grid_too_small", {"message": 5, "ni": 1, "nj": 1}),
        ("multi_1.nww3.t12z.grib2", "forecast_grib_too_many_messages", {"max_messages": 500}),
    ],
)
def test_real_files_this_product_cannot_use_are_refused_with_their_code(name, code, params):
    """A one-point extract (1×1 grid), and a 61-step point extract of 976 messages beyond the message cap."""
    error = _refusal([(name, _real(name))], BLOCK_ISLAND)
    assert (error.code, error.params) == (code, params)


def test_the_drop_directory_reads_the_newest_run_by_reference_time(tmp_path, run):
    folder = tmp_path / "org"
    folder.mkdir()
    for name, data in run:
        (folder / name).write_bytes(data)
    older = folder / "multi_1.at_10m.t12z.f147.grib2"
    older.write_bytes(_real("multi_1.at_10m.t12z.f147.grib2"))  # written last: the newest file, of an older run
    (folder / "notes.bin").write_bytes(b"not a forecast")
    assert newest_run(tmp_path, "org") == sorted(run)


def _cli(paths, *extra):
    return ["departures", *[a for p in paths for a in ("--forecast", str(p))], "--lpp", "20", "--beam", "4",
            "--deadrise", "12.5", "--service-speed", "34.5", "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6",
            "--waypoints", ";".join(f"{lat},{lon}" for lat, lon in MONTEREY), "--from", REFERENCE.isoformat(),
            "--hours", "3", "--speed", "34.5", "--max-age-h", "1000000", "--json", *extra]


def _essentials(departure):
    return (departure["departure_at"], departure["verdict"], departure["sea"]["hs_m"], departure["sea"]["t1_s"],
            [(r["status"], r["max_speed_kn"]) for r in departure["rows"]],
            [o["speed_kn"] for o in departure["options"]], departure["options_beyond_forecast"])


def test_the_same_two_steps_give_the_same_departures_from_the_cli_and_the_api(factory, tmp_path, capsys, run,
                                                                                monkeypatch):
    """Issue 25: the CLI gave three departures and the API none ("uncovered") for f000 + f003. Each
    departure's slower options (down to the 5 kn minimum: a 6-hour passage) reach beyond the 3-hour forecast;
    they made the whole departure "uncovered". The departure stands on the passage the forecast covers, the
    options it does not reach are left out (options_beyond_forecast)."""
    for name, data in run:
        (tmp_path / name).write_bytes(data)
    assert main(_cli([tmp_path / "gdaswave.t00z.wcoast.0p16.f0??.grib2"])) == 0  # a glob
    cli = json.loads(capsys.readouterr().out)
    assert main(_cli([tmp_path / name for name, _ in run])) == 0  # repeated
    assert json.loads(capsys.readouterr().out)["departures"] == cli["departures"]
    assert cli["uncovered_departures"] == [] and len(cli["departures"]) == 3
    assert all(d["options_beyond_forecast"] for d in cli["departures"])

    monkeypatch.setattr(service, "utcnow", lambda: REFERENCE + dt.timedelta(hours=1))
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json={
        "name": "Monterey Bay", "length_km": round(cli["route_length_km"], 3),
        "waypoints": [{"lat": lat, "lon": lon} for lat, lon in MONTEREY]})
    assert route.status_code == 201, route.text
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route.json()['id']}"
    # The whole published files (281,650 bytes of JPEG 2000 each, bracket bytes and all), `file` repeated.
    stored = operator.post(f"{url}/forecast",
                           files=[("file", (name, data, "application/octet-stream")) for name, data in run])
    assert stored.status_code == 201, stored.text
    assert stored.json()["valid_until"] == "2021-11-30T03:00:00+00:00"
    assert stored.json()["source"] == "upload:" + ",".join(name for name, _ in run)
    api = operator.get(f"{url}/departures", params={"from": REFERENCE.isoformat(), "hours": 3, "speed": 34.5})
    assert api.status_code == 200, api.text
    assert api.json()["uncovered_departures"] == []
    assert [_essentials(d) for d in api.json()["departures"]] == [_essentials(d) for d in cli["departures"]]

    alone = operator.post(f"{url}/forecast", files={"file": run[0]})
    assert alone.status_code == 422, alone.text
    assert alone.json()["errors"][0]["code"] == "forecast_grib_one_step"


def test_a_run_over_the_json_body_limit_goes_through_repeated_or_zipped(factory, run, monkeypatch):
    """Four whole steps are 1.13 MB, beyond the 1 MB limit of JSON bodies (413 before): a forecast upload has
    its own limit (max_forecast_body_bytes), and is never scanned as JSON."""
    steps = [*run, *((f"gdaswave.t00z.wcoast.0p16.f00{h}.grib2", _restepped(run[0][1], h)) for h in (6, 9))]
    assert sum(len(data) for _, data in steps) > 1_100_000
    monkeypatch.setattr(service, "utcnow", lambda: REFERENCE + dt.timedelta(hours=1))
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json={
        "name": "Monterey Bay", "length_km": 62.0, "waypoints": [{"lat": lat, "lon": lon} for lat, lon in MONTEREY]})
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route.json()['id']}/forecast"
    repeated = operator.post(url, files=[("file", (name, data, "application/octet-stream")) for name, data in steps])
    assert repeated.status_code == 201, repeated.text
    assert repeated.json()["valid_until"] == "2021-11-30T09:00:00+00:00"
    zipped = io.BytesIO()
    with zipfile.ZipFile(zipped, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in steps:
            archive.writestr(name, data)
    as_zip = operator.post(url, files={"file": ("gdaswave.t00z.zip", zipped.getvalue(), "application/zip")})
    assert as_zip.status_code == 201, as_zip.text
    assert as_zip.json()["valid_until"] == "2021-11-30T09:00:00+00:00"
    assert as_zip.json()["digest"] != repeated.json()["digest"]  # the digest is of the bytes sent


def test_the_cli_says_which_forecast_option_names_nothing_or_gives_one_step(tmp_path, capsys, run):
    (tmp_path / run[0][0]).write_bytes(run[0][1])
    assert main(_cli([tmp_path / "gfswave.*.grib2"])) == 2
    assert "--forecast: no file" in capsys.readouterr().err
    assert main(_cli([tmp_path / run[0][0]])) == 2
    err = capsys.readouterr().err
    assert "--forecast: GRIB2: one forecast time only (2021-11-30T00:00:00+00:00)" in err and "cat f000" in err


def test_a_csv_of_6700_lines_is_read_not_counted_as_json_members(factory):
    """Issue 25: ~6,700 CSV lines hold 20,000 colons (three a time stamp), past the JSON member cap had the
    upload body been scanned as JSON ("too many members"); the forecast's own parser reads it."""
    from .makers import csv_forecast, now_hour

    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json={"name": "Satsuma", "length_km": 29.0})
    start = now_hour()
    data = csv_forecast(start, 6700, lambda k: 1.0, lambda k: 5.0, lambda k: 135.0, issued_at=start)
    assert data.count(b":") > 20_000
    stored = operator.post(f"/api/v1/vessels/{vessel['id']}/routes/{route.json()['id']}/forecast",
                           files={"file": ("long.csv", data, "text/csv")})
    assert stored.status_code == 201, stored.text
    assert stored.json()["format"] == "csv"


def test_a_published_72_hour_run_of_whole_files_is_read(factory, run, monkeypatch):
    """25 whole West Coast files, f000 to f072 every 3 h (7 MB, 475 messages): each carries 15 wave fields of
    which 3 are read. All 15 counted were 13.6 million points, past the 12 million cap of fields decoded
    (forecast_grib_too_many_values before); the fields read are 2.7 million, parsed in the parser's process
    within its limits."""
    steps = [(f"gdaswave.t00z.wcoast.0p16.f{h:03d}.grib2", _restepped(run[0][1], h)) for h in range(0, 73, 3)]
    tarred = io.BytesIO()
    with tarfile.open(fileobj=tarred, mode="w") as archive:
        for name, data in steps:
            info = tarfile.TarInfo(f"gfs.20211130/00/wave/gridded/{name}")
            info.size = len(data)
            archive.addfile(info, io.BytesIO(data))
    monkeypatch.setattr(service, "utcnow", lambda: REFERENCE + dt.timedelta(hours=1))
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json={
        "name": "Monterey Bay", "length_km": 62.0, "waypoints": [{"lat": lat, "lon": lon} for lat, lon in MONTEREY]})
    stored = operator.post(f"/api/v1/vessels/{vessel['id']}/routes/{route.json()['id']}/forecast",
                           files={"file": ("gdaswave.t00z.tar", tarred.getvalue(), "application/x-tar")})
    assert stored.status_code == 201, stored.text
    assert stored.json()["valid_until"] == "2021-12-03T00:00:00+00:00"
