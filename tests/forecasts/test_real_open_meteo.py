"""Real Open-Meteo Marine responses as they were saved in public repositories
(tests/data/real/forecasts/PROVENANCE.md), issue 25: what a user gets for each, read with the values the
file holds (checked against the file with the standard library's json, not with the reader under test)
or refused with the code that says why."""

from __future__ import annotations

import datetime as dt
import json
from pathlib import Path

import pytest

from safespeed.forecasts.formats import detect_format, parse_forecast
from safespeed.forecasts.geo import sample_route
from safespeed.forecasts.series import ForecastError

REAL = Path(__file__).resolve().parents[1] / "data" / "real" / "forecasts"
UTC = dt.timezone.utc
ISSUED = dt.datetime(2026, 11, 1, tzinfo=UTC)
BERGEN = [(60.39, 5.32), (60.30, 5.20)]
"""Byfjorden, Bergen: the Bergen response's point (60.375 N, 5.292 E) lies 2 km from its start."""
SAN_DIEGO = [(32.80, -117.30), (32.70, -117.20)]
"""Off Point Loma into San Diego Bay: the two points of the San Diego response lie along it."""


def _json(name: str):
    return json.loads((REAL / name).read_text(encoding="utf-8"))


def _refusal(name: str, waypoints=()) -> ForecastError:
    with pytest.raises(ForecastError) as caught:
        parse_forecast(
            (REAL / name).read_bytes(), name, sample_route(list(waypoints)) if waypoints else [], issued_at=ISSUED
        )
    return caught.value


def test_a_single_point_response_is_read_with_its_values():
    """Bergen, GMT, 72 hours of wave_height, wave_period and wave_direction beside the swell's."""
    truth = _json("open_meteo_bergen.json")["hourly"]
    data = (REAL / "open_meteo_bergen.json").read_bytes()
    assert detect_format(data) == "open_meteo"
    forecast = parse_forecast(data, "marine.json", sample_route(BERGEN), issued_at=ISSUED)
    (point,) = forecast.points
    assert (point.lat, point.lon) == (60.375008, 5.2916718)
    assert len(point.times) == len(truth["time"]) == 72
    assert point.times[0] == dt.datetime(2026, 11, 12, 0, 0, tzinfo=UTC)
    assert point.times[-1] == dt.datetime(2026, 11, 14, 23, 0, tzinfo=UTC)
    # The total sea's, not the swell's (0.22 m, 4.05 s at 00:00)
    assert (point.hs_m[0], point.period_s[0], point.dir_deg[0]) == (0.26, 5.55, 269.0)
    assert point.hs_m == truth["wave_height"] and point.period_s == truth["wave_period"]
    assert point.period == "open_meteo_wave_period"


def test_a_single_point_response_uploaded_gives_departures_from_its_sea(factory, app):
    """Through the API: the file's own hours, the file's point, the sea interpolated between its hours
    06:00 (0.32 m, 7.55 s) and 07:00 (0.34 m, 7.75 s) at the moment the boat passes the point."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(
        f"/api/v1/vessels/{vessel['id']}/routes",
        json={"name": "Byfjorden", "length_km": 12.0, "waypoints": [{"lat": a, "lon": o} for a, o in BERGEN]},
    ).json()
    # The file is from November 2026: let its age pass, as a stored file's would not.
    app.state.settings = app.state.settings.model_copy(update={"forecast_max_age_h": 24 * 365})
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    uploaded = operator.post(
        f"{base}/forecast",
        data={"issued_at": "2026-11-12T00:00:00Z"},
        files={"file": ("marine.json", (REAL / "open_meteo_bergen.json").read_bytes(), "application/json")},
    )
    assert uploaded.status_code == 201, uploaded.text
    stored = uploaded.json()
    assert (stored["format"], stored["points"]) == ("open_meteo", 1)
    assert (stored["valid_from"], stored["valid_until"]) == ("2026-11-12T00:00:00+00:00", "2026-11-14T23:00:00+00:00")
    assert stored["flags"] == ["route_end_uncovered"]  # one point for a 12 km route
    plan = operator.get(f"{base}/departures", params={"from": "2026-11-12T06:00:00Z", "hours": 3}).json()
    assert [d["departure_at"] for d in plan["departures"]] == [f"2026-11-12T0{h}:00:00+00:00" for h in (6, 7, 8)]
    sea = plan["departures"][0]["sea"]
    assert (sea["lat"], sea["lon"]) == (60.375008, 5.2916718)
    fraction = (dt.datetime.fromisoformat(sea["at"]) - dt.datetime(2026, 11, 12, 6, tzinfo=UTC)) / dt.timedelta(hours=1)
    assert 0 < fraction < 1
    assert sea["forecast_hs_m"] == pytest.approx(0.32 + 0.02 * fraction, abs=1e-9)
    assert sea["forecast_period_s"] == pytest.approx(7.55 + 0.20 * fraction, abs=1e-9)
    assert plan["departures"][0]["verdict"] == "sail"


def test_a_list_of_two_points_in_unix_time_is_read_point_by_point():
    """What the API returns for two comma-separated coordinates with `timeformat=unixtime`: a JSON list;
    hourly.time in seconds since 1970, UTC (1793491200 = 2026-11-01 00:00 UTC). Before, it was refused
    `forecast_json_no_time_list`."""
    truth = _json("open_meteo_san_diego_2_points_unixtime.json")
    assert isinstance(truth, list) and len(truth) == 2 and truth[0]["hourly_units"]["time"] == "unixtime"
    route = sample_route(SAN_DIEGO)
    forecast = parse_forecast(
        (REAL / "open_meteo_san_diego_2_points_unixtime.json").read_bytes(), "marine.json", route, issued_at=ISSUED
    )
    assert [(p.lat, p.lon) for p in forecast.points] == [(32.791664, -117.29166), (32.708336, -117.20833)]
    first, second = forecast.points
    assert first.along_km < second.along_km  # each at its nearest route point, in the route's order
    for point, response in zip(forecast.points, truth):
        hourly = response["hourly"]
        assert [t.timestamp() for t in point.times] == hourly["time"]
        assert point.hs_m == hourly["wave_height"] and point.period_s == hourly["wave_period"]
    assert first.times[0] == dt.datetime(2026, 11, 1, 0, 0, tzinfo=UTC) and len(first.times) == 192
    assert (first.hs_m[0], first.period_s[0], first.dir_deg[0]) == (1.08, 14.25, 215.0)
    assert (second.hs_m[0], second.period_s[0], second.dir_deg[0]) == (0.98, 14.0, 214.0)


def test_a_response_in_feet_is_refused_naming_the_unit():
    """`length_unit=imperial`: wave_height in ft (2.690 ft at the first hour), refused, not read as metres."""
    assert _json("open_meteo_feet.json")["hourly_units"]["wave_height"] == "ft"
    error = _refusal("open_meteo_feet.json")
    assert error.code == "forecast_json_wrong_unit" and error.field == "file"
    assert error.params == {"response": 1, "variable": "hourly.wave_height", "unit": "ft", "expected": "m"}


def test_a_swell_only_response_is_refused_as_missing_the_total_sea():
    """Only swell_wave_height/period/direction were asked for: the swell is not the whole sea, so the file
    is not read as if it were. Before, the refusal said wave_height was 'not a list as long as hourly.time'."""
    assert "wave_height" not in _json("open_meteo_swell_only.json")["hourly"]
    error = _refusal("open_meteo_swell_only.json")
    assert error.code == "forecast_json_missing_variable"
    assert error.params == {"response": 1, "variable": "hourly.wave_height"}
    assert "swell" in error.message


def _listed(provenance: Path) -> list[str]:
    """The files PROVENANCE.md's tables name (a row's first cell)."""
    rows = [line for line in provenance.read_text(encoding="utf-8").splitlines() if line.startswith("| `")]
    return sorted(row.split("`")[1] for row in rows)


def test_every_real_forecast_is_listed_in_the_provenance_and_none_is_missing():
    files = sorted(p.name for p in REAL.iterdir() if p.name != "PROVENANCE.md")
    assert files == _listed(REAL / "PROVENANCE.md")
    assert len(files) == 8 and sum(name.endswith(".json") for name in files) == 4
