"""Reading each forecast format, sampling along the waypoints, and refusing what cannot be used."""

from __future__ import annotations

import datetime as dt
import json
import math

import numpy as np
import pytest

from safespeed.forecasts.formats import detect_format, parse_forecast, sample_grid
from safespeed.forecasts.geo import distance_km, relative_heading_deg, sample_route
from safespeed.forecasts.series import ForecastError, NotCovered, passage_seas

from .gribgen import grib2_forecast
from .makers import UTC, WAYPOINTS, csv_forecast, open_meteo_file, open_meteo_response

REFERENCE = dt.datetime(2026, 12, 16, 0, 0, tzinfo=UTC)
POINTS = sample_route(WAYPOINTS)


def passage_sea(forecast, departure, passage_min):
    """The highest sea of those met on one passage."""
    return max(passage_seas(forecast, departure, [passage_min]), key=lambda s: s.hs_m)


def test_route_sampling_keeps_waypoints_and_spacing():
    assert (POINTS[0].lat, POINTS[0].lon) == WAYPOINTS[0] and (POINTS[-1].lat, POINTS[-1].lon) == WAYPOINTS[-1]
    gaps = [distance_km(a.lat, a.lon, b.lat, b.lon) for a, b in zip(POINTS, POINTS[1:])]
    assert max(gaps) <= 2.0 + 1e-9 and min(gaps) > 0
    assert POINTS[-1].along_km == pytest.approx(sum(gaps), rel=1e-3)
    # Heading south-east: course ~140°; waves from the south-east are head seas, from the north-west following.
    assert 130 < POINTS[0].course_deg < 150
    assert relative_heading_deg(POINTS[0].course_deg, POINTS[0].course_deg) == 0.0
    assert relative_heading_deg(90.0, 270.0) == 180.0


def _linear_fields():
    # Known fields: H1/3 rises 1 m per degree north and 0.5 m per degree east, +0.1 m per forecast hour;
    # the mean period is 4 s + 1 s per degree east; waves from 100°.
    return {
        3: lambda la, lo, s: 0.5 + (la - 30.0) + 0.5 * (lo - 129.5) + 0.1 * s,
        25: lambda la, lo, s: 4.0 + (lo - 129.5),
        34: lambda la, lo, s: 9.0 + 0 * la,
        14: lambda la, lo, s: 100.0 + 0 * la,
    }


def test_grib2_known_fields_sampled_bilinearly_along_the_route():
    data = grib2_forecast(REFERENCE, [0, 3, 6], _linear_fields())
    assert detect_format(data) == "gpv_grib2"
    forecast = parse_forecast(data, "test.grib2", POINTS)
    assert forecast.format == "gpv_grib2" and forecast.issued_at == REFERENCE
    assert [t.hour for t in forecast.points[0].times] == [0, 3, 6]
    for point, series in zip(POINTS, forecast.points):
        for k, step in enumerate((0, 3, 6)):
            # A linear field is reproduced exactly by bilinear interpolation (to the 16-bit packing).
            assert series.hs_m[k] == pytest.approx(0.5 + (point.lat - 30) + 0.5 * (point.lon - 129.5) + 0.1 * step, abs=2e-3)
            assert series.period_s[k] == pytest.approx(4.0 + point.lon - 129.5, abs=2e-3)  # mp1, not the peak period
            assert series.dir_deg[k] == pytest.approx(100.0, abs=0.05)
        assert series.flags == [] and series.period == "grib2_mp1"


def test_grib2_direction_averaged_as_vectors():
    lats, lons = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    hs = np.ones((2, 2))
    d = np.radians(np.array([[350.0, 10.0], [350.0, 10.0]]))
    h, (s, c), flags = sample_grid(lats, lons, hs, [np.sin(d), np.cos(d)], 0.5, 0.5, "p")
    assert math.degrees(math.atan2(s, c)) % 360 == pytest.approx(0.0, abs=1e-9) or math.degrees(math.atan2(s, c)) % 360 == pytest.approx(360.0, abs=1e-9)


def test_grib2_coast_takes_the_worst_sea_node_and_land_is_refused():
    lats, lons = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0])
    hs = np.array([[1.0, 2.0, 0.5], [np.nan, 3.0, 0.5], [np.nan, np.nan, np.nan]])
    t1 = np.array([[4.0, 5.0, 4.0], [np.nan, 6.0, 4.0], [np.nan, np.nan, np.nan]])
    # Cell (0..1, 0..1) has one land node: not an average with land, the highest sea node (3.0 m, 6 s).
    h, (t,), flags = sample_grid(lats, lons, hs, [t1], 0.5, 0.5, "p")
    assert (h, t, flags) == (3.0, 6.0, ["coastal_sample"])
    # Fully at sea: bilinear.
    h, (t,), flags = sample_grid(lats, lons, hs, [t1], 0.5, 1.5, "p")
    assert h == pytest.approx((2.0 + 0.5 + 3.0 + 0.5) / 4) and flags == []
    # All four nodes land, one ring out has sea: flagged.
    land = np.full((4, 4), np.nan)
    land[0, 0] = 1.2
    h, _, flags = sample_grid(np.arange(4.0), np.arange(4.0), land, [land], 1.5, 1.5, "p")
    assert h == 1.2 and flags == ["coastal_sample"]
    with pytest.raises(ForecastError) as refused:
        sample_grid(np.arange(6.0), np.arange(6.0), np.where(np.arange(36).reshape(6, 6) == 0, 1.0, np.nan), [], 4.5, 4.5, "p")
    assert refused.value.field == "waypoints" and "on land" in refused.value.message
    with pytest.raises(ForecastError, match="outside the forecast grid"):
        sample_grid(lats, lons, hs, [], 5.0, 0.5, "p")


def test_grib2_with_land_on_the_grid_flags_coastal_points():
    # Land north of 30.97° N: the first waypoint (31.0 N) sits in a cell with land to its north.
    data = grib2_forecast(REFERENCE, [0, 1], _linear_fields(), land=lambda la, lo: la > 30.97)
    forecast = parse_forecast(data, "coast.grib2", POINTS)
    assert forecast.points[0].flags == ["coastal_sample"]
    assert forecast.points[-1].flags == []
    # The waypoint is a grid node whose cell (31.00–31.05 N) is all land: the highest sea node one cell
    # further out, 30.95 N 130.10 E, not an average with land.
    assert forecast.points[0].hs_m[0] == pytest.approx(0.5 + 0.95 + 0.5 * 0.6, abs=2e-3)


@pytest.mark.parametrize("breakage, message", [
    (lambda d: d[:-10], "cut short"),
    (lambda d: b"GRIB" + b"\x00\x00\x00\x01" + d[8:], "GRIB edition 1"),
    (lambda d: d.replace(b"7777", b"7770", 1), "damaged"),
])
def test_malformed_grib2_refused(breakage, message):
    data = grib2_forecast(REFERENCE, [0], _linear_fields())
    with pytest.raises(ForecastError, match=message):
        parse_forecast(breakage(data), "bad.grib2", POINTS)


@pytest.mark.parametrize("parameters, kind", [
    ((25, 28, 15, 34, 11), "grib2_mp1"), ((28, 15, 34, 11), "grib2_mp2"), ((15, 34, 11), "grib2_mwp"),
    ((34, 11), "grib2_pp1d"), ((11,), "grib2_perpw"),
])
def test_grib2_period_kept_with_what_it_is(parameters, kind):
    # 11.17 s in every period field: which one is read, and as what (WMO table 4.2.10.0 via ecCodes).
    fields = {3: lambda la, lo, s: 1.0 + 0 * la, 14: lambda la, lo, s: 100.0 + 0 * la}
    fields.update({p: (lambda la, lo, s: 11.17 + 0 * la) for p in parameters})
    forecast = parse_forecast(grib2_forecast(REFERENCE, [0, 1], fields), "ww3.grib2", POINTS)
    assert {p.period for p in forecast.points} == {kind}
    assert forecast.points[0].period_s[0] == pytest.approx(11.17, abs=2e-3)  # the forecast's own value, not T1


def test_grib2_partition_periods_alone_refused():
    fields = _linear_fields()
    del fields[25], fields[34]
    fields[6] = lambda la, lo, s: 4.0 + 0 * la  # mean period of wind waves: not the total sea's
    data = grib2_forecast(REFERENCE, [0, 1], fields)
    with pytest.raises(ForecastError, match="no wave period of the total sea"):
        parse_forecast(data, "partitions.grib2", POINTS)


@pytest.mark.parametrize("column, kind", [
    ("T1", "csv_t1"), ("tp_s", "csv_tp"), ("Tz", "csv_tz"), ("te_s", "csv_te"), ("T1/3", "csv_t13"),
    ("wave_period", "csv_mean"),
])
def test_csv_period_column_says_which_period(column, kind):
    data = f"time,H1/3,{column}\n2026-12-16T00:00Z,1.0,5\n2026-12-16T01:00Z,1.0,5\n".encode()
    assert parse_forecast(data, "f.csv", [], issued_at=REFERENCE).points[0].period == kind


def test_grib2_waypoints_outside_grid_refused():
    data = grib2_forecast(REFERENCE, [0, 1], _linear_fields(), lat_range=(33.0, 34.0))
    with pytest.raises(ForecastError) as refused:
        parse_forecast(data, "far.grib2", POINTS)
    assert refused.value.field == "waypoints"


def test_csv_one_place_for_the_whole_route():
    data = csv_forecast(REFERENCE, 6, lambda k: 1.0 + 0.1 * k, lambda k: 5.0, lambda k: 200.0, issued_at=REFERENCE)
    assert detect_format(data) == "csv"
    from safespeed.forecasts.formats import issued_from_csv

    assert issued_from_csv(data) == REFERENCE
    forecast = parse_forecast(data, "f.csv", POINTS, issued_at=REFERENCE)
    (series,) = forecast.points
    assert series.along_km is None and series.times[0] == REFERENCE and series.hs_m[6] == pytest.approx(1.6)
    assert series.dir_deg[0] == 200.0
    # Passage 02:30–03:30: the highest sea is at its end (1.35 m), linear between steps.
    sea = passage_sea(forecast, REFERENCE + dt.timedelta(hours=2, minutes=30), 60.0)
    assert sea.hs_m == pytest.approx(1.35) and sea.at == REFERENCE + dt.timedelta(hours=3, minutes=30)
    with pytest.raises(NotCovered):
        passage_sea(forecast, REFERENCE + dt.timedelta(hours=5, minutes=30), 60.0)


@pytest.mark.parametrize("text, message", [
    (b"time,H1/3\n2026-12-16T00:00Z,1.0\n", "no period column"),
    (b"time,H1/3,T1\n2026-12-16T00:00,1.0,5\n2026-12-16T01:00,1.0,5\n", "no UTC offset"),
    (b"time,H1/3,T1\n2026-12-16T00:00Z,abc,5\n2026-12-16T01:00Z,1.0,5\n", "not a number"),
    (b"time,H1/3,T1\n2026-12-16T00:00Z,-1,5\n2026-12-16T01:00Z,1.0,5\n", "not a sea"),
    (b"time,H1/3,T1\n2026-12-16T00:00Z,1,0\n2026-12-16T01:00Z,1.0,5\n", "not a sea"),
    (b"time,H1/3,T1\n2026-12-16T01:00Z,1,5\n2026-12-16T00:00Z,1.0,5\n", "not increasing"),
    (b"time,H1/3,T1\n2026-12-16T01:00Z,1,5\n", "one forecast time"),
    (b"\xff\xfe\x00", "neither UTF-8 nor Shift_JIS"),
])
def test_malformed_csv_refused(text, message):
    with pytest.raises(ForecastError, match=message) as refused:
        parse_forecast(text, "bad.csv", [], issued_at=REFERENCE)
    assert refused.value.field == "file"


TOKYO = dt.timezone(dt.timedelta(hours=9))
HELP_CSV = "時刻,有義波高,平均周期,波向\n2026/12/16 9:00,1.0,5.0,45\n2026/12/16 12:00:00,1.2,5.5,50\n2027/1/5 6:00,1.4,6,55\n"
"""As the screen's help describes it, with Excel's times (single-digit month, day and hour in the third)."""


def test_csv_as_the_help_describes_it_read_in_the_route_zone():
    help_csv = HELP_CSV.replace("2027/1/5 6:00", "2026/12/16 15:00:30.5")
    forecast = parse_forecast(help_csv.encode(), "f.csv", [], issued_at=dt.datetime(2026, 12, 15, 23, 0, tzinfo=UTC),
                              time_zone="Asia/Tokyo")
    (series,) = forecast.points
    assert series.times == [dt.datetime(2026, 12, 16, h, m, s, us, tzinfo=TOKYO).astimezone(UTC)
                            for h, m, s, us in ((9, 0, 0, 0), (12, 0, 0, 0), (15, 0, 30, 500_000))]
    assert forecast.issued_at == dt.datetime(2026, 12, 15, 23, 0, tzinfo=UTC)
    assert (series.hs_m, series.period_s, series.dir_deg) == ([1.0, 1.2, 1.4], [5.0, 5.5, 6.0], [45.0, 50.0, 55.0])
    assert series.period == "csv_t1" and forecast.local_time_zone == "Asia/Tokyo"
    assert forecast.as_dict()["local_time_zone"] == "Asia/Tokyo"
    # The same times with their offset: no zone was needed, none is said.
    aware = "time,H1/3,T1\n2026-12-16T09:00+09:00,1,5\n2026-12-16T12:00+09:00,1,5\n"
    assert parse_forecast(aware.encode(), "f.csv", [], issued_at=REFERENCE, time_zone="Asia/Tokyo").local_time_zone is None


@pytest.mark.parametrize("header", ["時刻,H1/3,T1,波向", "時刻,有義波高(m),平均周期（秒）,波向[°]", "time,hs_m,t1_s,dir_deg",
                                    "Time,H1/3 [m],T1 (s),Direction"])
def test_csv_headers_japanese_english_and_with_units(header):
    data = f"{header}\n2026-12-16 09:00,1.0,5.0,45\n2026-12-16 10:00,1.1,5.0,45\n".encode()
    forecast = parse_forecast(data, "f.csv", [], issued_at=REFERENCE, time_zone="Asia/Tokyo")
    assert forecast.points[0].times[0] == dt.datetime(2026, 12, 16, 0, 0, tzinfo=UTC)
    assert forecast.points[0].period == "csv_t1" and forecast.points[0].dir_deg == [45.0, 45.0]


@pytest.mark.parametrize("japanese, english", [
    ("平均周期", "T1"), ("ゼロクロス周期", "Tz"), ("エネルギー周期", "Te"), ("ピーク周期", "Tp"), ("有義波周期", "T1/3")])
def test_japanese_period_names_the_same_kind_as_english(japanese, english):
    def kind(name):
        data = f"時刻,有義波高,{name}\n2026-12-16T00:00Z,1,5\n2026-12-16T01:00Z,1,5\n".encode()
        return parse_forecast(data, "f.csv", [], issued_at=REFERENCE).points[0].period

    assert kind(japanese) == kind(english) != "csv_mean"


def test_csv_saved_by_excel_in_shift_jis():
    forecast = parse_forecast(HELP_CSV.encode("cp932"), "f.csv", [], issued_at=REFERENCE, time_zone="Asia/Tokyo")
    assert forecast.points[0].hs_m == [1.0, 1.2, 1.4]


def test_times_without_an_offset_need_the_route_zone():
    with pytest.raises(ForecastError) as refused:
        parse_forecast(HELP_CSV.encode(), "f.csv", [], issued_at=REFERENCE)
    assert (refused.value.code, refused.value.params) == (
        "forecast_time_no_offset", {"line": 2, "column": "時刻", "value": "2026-12-16T09:00:00"})
    with pytest.raises(ForecastError) as refused:
        parse_forecast(HELP_CSV.encode(), "f.csv", [], issued_at=dt.datetime(2026, 12, 16, 8, 0))
    assert refused.value.field == "issued_at" and refused.value.code == "forecast_time_no_offset"


@pytest.mark.parametrize("value", ["2026/13/40 9:00", "16.12.2026 09:00", "2026/12/16", "12/16/2026 9:00"])
def test_unreadable_time_names_line_column_and_the_formats(value):
    data = f"時刻,有義波高,平均周期\n2026/12/16 8:00,1,5\n{value},1,5\n".encode()
    with pytest.raises(ForecastError) as refused:
        parse_forecast(data, "f.csv", [], issued_at=REFERENCE, time_zone="Asia/Tokyo")
    error = refused.value
    assert (error.field, error.code) == ("file", "forecast_not_a_time")
    assert error.params["line"] == 3 and error.params["column"] == "時刻" and error.params["value"] == value
    assert "yyyy/mm/dd hh:mm" in error.allowed and any("ISO 8601" in f for f in error.params["formats"])


@pytest.mark.parametrize("value", ["0001/1/1 0:00", "0001-01-01T00:00+09:00", "9999-12-31T23:59-05:00", "1999/12/31 23:00"])
def test_a_time_beyond_any_forecast_is_out_of_range_not_an_overflow(value):
    data = f"時刻,有義波高,平均周期\n{value},1,5\n2026/12/16 9:00,1,5\n".encode()
    with pytest.raises(ForecastError) as refused:
        parse_forecast(data, "f.csv", [], issued_at=REFERENCE, time_zone="Asia/Tokyo")
    assert (refused.value.code, refused.value.params) == (
        "forecast_time_out_of_range", {"line": 2, "column": "時刻", "value": value, "min_year": 2000, "max_year": 2100})


def test_in_file_issue_time_without_offset_in_the_route_zone():
    from safespeed.forecasts.formats import issued_from_csv

    data = ("# issued_at: 2026/12/16 8:00\n" + HELP_CSV).encode()
    issued = issued_from_csv(data)
    assert issued == dt.datetime(2026, 12, 16, 8, 0)
    forecast = parse_forecast(data, "f.csv", [], issued_at=issued, time_zone="Asia/Tokyo")
    assert forecast.issued_at == dt.datetime(2026, 12, 15, 23, 0, tzinfo=UTC)
    assert forecast.local_time_zone == "Asia/Tokyo"
    aware = b"time,H1/3,T1\n2026-12-16T09:00+09:00,1,5\n2026-12-16T12:00+09:00,1,5\n"
    assert parse_forecast(aware, "f.csv", [], issued_at=issued, time_zone="Asia/Tokyo").local_time_zone == "Asia/Tokyo"


def test_csv_and_json_need_an_issue_time():
    with pytest.raises(ForecastError) as refused:
        parse_forecast(csv_forecast(REFERENCE, 2, lambda k: 1.0), "f.csv", [])
    assert refused.value.field == "issued_at"


def test_open_meteo_points_placed_along_the_route_in_their_utc_offset():
    responses = [open_meteo_response(lat + 0.01, lon, REFERENCE, 24, lambda k, i=i: 1.0 + i, lambda k: 5.5)
                 for i, (lat, lon) in enumerate(WAYPOINTS)]
    data = open_meteo_file(responses)
    assert detect_format(data) == "open_meteo"
    forecast = parse_forecast(data, "om.json", POINTS, issued_at=REFERENCE)
    assert [p.along_km for p in forecast.points] == pytest.approx([0.0, POINTS[-1].along_km / 2, POINTS[-1].along_km], abs=1.2)
    assert forecast.points[0].times[0] == REFERENCE  # JST wall clock + utc_offset_seconds → UTC
    # Departing at 06:00 at 60 min passage: the last point (3 m) met at 07:00.
    sea = passage_sea(forecast, REFERENCE + dt.timedelta(hours=6), 60.0)
    assert sea.hs_m == 3.0 and sea.at == REFERENCE + dt.timedelta(hours=7) and sea.heading_deg is not None


def test_open_meteo_gap_on_the_way_is_no_answer():
    response = open_meteo_response(*WAYPOINTS[0], REFERENCE, 6, lambda k: 1.0, lambda k: 5.0)
    response["hourly"]["wave_height"][3] = None
    forecast = parse_forecast(open_meteo_file([response]), "om.json", [], issued_at=REFERENCE)
    with pytest.raises(NotCovered):
        passage_sea(forecast, REFERENCE + dt.timedelta(hours=2, minutes=30), 60.0)
    assert passage_sea(forecast, REFERENCE, 60.0).hs_m == 1.0


@pytest.mark.parametrize("mutate, message", [
    (lambda r: r["hourly"].pop("wave_period"), "wave_period"),
    (lambda r: r["hourly"]["wave_height"].pop(), "not a list as long"),
    (lambda r: r["hourly_units"].update(wave_height="ft"), "in 'ft'"),
    (lambda r: r.pop("latitude"), "latitude"),
    (lambda r: r["hourly"]["wave_height"].__setitem__(0, "high"), "holds 'high'"),
    (lambda r: r.update(latitude=35.0), "km from the route"),
])
def test_malformed_open_meteo_refused(mutate, message):
    response = open_meteo_response(*WAYPOINTS[0], REFERENCE, 6, lambda k: 1.0, lambda k: 5.0)
    mutate(response)
    with pytest.raises(ForecastError, match=message):
        parse_forecast(json.dumps([response]).encode(), "om.json", POINTS, issued_at=REFERENCE)


def test_not_json_refused():
    with pytest.raises(ForecastError, match="not valid JSON"):
        parse_forecast(b"{nope", "x.json", [], issued_at=REFERENCE)


def test_wave_heights_of_a_period_range_beside_swh_are_not_read():
    """ECMWF's wave stream carries h1012, h1214 … (10/0/3 under product template 4.103, the waves of 10–12 s
    only) beside swh: they were a "second field 10/0/3" and refused the file."""
    import eccodes as ec

    from safespeed.forecasts.formats import _grib_messages

    reference = dt.datetime(2026, 12, 22, 0, tzinfo=dt.timezone.utc)
    whole = grib2_forecast(reference, [0, 3], {3: lambda la, lo, s: 1.5 + 0 * la, 25: lambda la, lo, s: 6.0 + 0 * la})
    banded = bytearray()
    for message in _grib_messages(grib2_forecast(reference, [0, 3], {3: lambda la, lo, s: 0.2 + 0 * la})):
        handle = ec.codes_new_from_message(message)
        ec.codes_set(handle, "productDefinitionTemplateNumber", 103)
        ec.codes_set(handle, "typeOfWavePeriodInterval", 7)
        ec.codes_set(handle, "scaledValueOfLowerWavePeriodLimit", 10)
        ec.codes_set(handle, "scaledValueOfUpperWavePeriodLimit", 12)
        banded += ec.codes_get_message(handle)
        ec.codes_release(handle)
    forecast = parse_forecast(bytes(banded) + whole, "ecmwf", sample_route(WAYPOINTS))
    assert forecast.points[0].hs_m == pytest.approx([1.5, 1.5], abs=1e-3)
