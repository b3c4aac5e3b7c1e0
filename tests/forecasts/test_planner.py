"""The planner's rows are the briefing's rows for the same sea (property test over hulls, seats and
forecasts, Hypothesis derandomised), its sea the worst of the passage, and the CLI prints the same."""

from __future__ import annotations

import datetime as dt
import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from safespeed.cli import main
from safespeed.forecasts import planner
from safespeed.forecasts.formats import parse_forecast
from safespeed.forecasts.geo import sample_route
from safespeed.forecasts.series import passage_sea
from safespeed.method import Hull, SeatRow
from safespeed.method.briefing import build_briefing, computed_ceiling
from safespeed.method.errors import InvalidInput
from safespeed.reports.briefing import briefing_answer

from .makers import UTC, WAYPOINTS, csv_forecast, now_hour, open_meteo_file, open_meteo_response

START = dt.datetime(2026, 12, 16, 0, 0, tzinfo=UTC)
POINTS = sample_route(WAYPOINTS)


def _briefer(hull, seats, service, length_km, min_speed=5.0):
    ceiling = computed_ceiling(hull, seats, service, min_speed_kn=min_speed)

    def brief(hs, t1):
        try:
            result = build_briefing(hull, seats, service, hs, t1_s=t1, route_length_km=length_km, min_speed_kn=min_speed,
                                    ceilings=[ceiling]).as_dict()
        except InvalidInput as exc:  # the sea is refused (a breaking sea): as the API's 422 becomes no_basis
            raise planner.NoBasis(str(exc), [{"field": exc.parameter}]) from None
        return briefing_answer(result, service_speed_kn=service, min_speed_kn=min_speed)
    return brief


@settings(derandomize=True, max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    lpp=st.floats(15.0, 35.0), lpp_over_b=st.floats(3.5, 5.5), deadrise=st.floats(8.0, 25.0),
    service=st.floats(20.0, 40.0),
    seats=st.lists(st.floats(4.0, 8.5), min_size=1, max_size=4, unique=True),
    heights=st.lists(st.floats(0.05, 2.8), min_size=3, max_size=3),
    t1=st.floats(3.5, 7.5), rise=st.floats(-0.05, 0.05),
)
def test_planner_rows_are_the_briefings_for_the_same_sea(lpp, lpp_over_b, deadrise, service, seats, heights, t1, rise):
    hull = Hull(lpp, lpp / lpp_over_b, deadrise)
    rows = [SeatRow(ss, str(i)) for i, ss in enumerate(sorted(seats, reverse=True), start=1)]
    responses = [open_meteo_response(lat, lon, START, 30, lambda k, h=h: max(0.0, h + rise * k), lambda k: t1)
                 for (lat, lon), h in zip(WAYPOINTS, heights)]
    forecast = parse_forecast(open_meteo_file(responses), "om", POINTS, issued_at=START)
    brief = _briefer(hull, rows, service, 29.0)
    departures, _ = planner.plan(forecast, [START + dt.timedelta(hours=k) for k in range(0, 24, 3)], 29.0, service, brief)
    assert departures
    for d in departures:
        out = planner.departure_dict(d)
        try:
            briefed = brief(max(d.sea.hs_m, planner.HS_FLOOR_M), d.sea.t1_s)
        except planner.NoBasis:
            assert out["verdict"] == "no_basis" and out["rows"] == [] and out["problem"]["errors"] == [{"field": "t1_s"}]
            continue
        assert out["rows"] == briefed["rows"] and out["options"] == briefed["options"]
        assert out["verdict"] == briefed["verdict"]
        # The sea is the highest on every passage the planner considered, at the crossing speed first.
        for p in d.passages_min:
            assert passage_sea(forecast, d.departure_at, p).hs_m <= d.sea.hs_m + 1e-12
        assert d.passages_min[0] == pytest.approx(29.0 / (service * 1.852) * 60)
        # Every slower option's passage was searched too.
        for option in briefed["options"]:
            assert any(abs(option["passage_min"] - p) <= 0.5 for p in d.passages_min)


def test_calm_forecast_briefed_at_the_floor():
    forecast = parse_forecast(csv_forecast(START, 6, lambda k: 0.0), "c", [], issued_at=START)
    seen = []
    planner.plan(forecast, [START], 20.0, 30.0, lambda hs, t1: seen.append((hs, t1)) or {"options": []})
    assert seen == [(planner.HS_FLOOR_M, 5.0)]


def test_refused_sea_is_no_basis_not_a_guess():
    forecast = parse_forecast(csv_forecast(START, 6, lambda k: 2.0, lambda k: 1.0), "c", [], issued_at=START)

    def refuse(hs, t1):
        raise planner.NoBasis("t1_s too short for this H1/3", [{"field": "t1_s"}])
    (d,), _ = planner.plan(forecast, [START], 20.0, 30.0, refuse)
    out = planner.departure_dict(d)
    assert out["verdict"] == "no_basis" and out["rows"] == [] and out["problem"]["errors"] == [{"field": "t1_s"}]


def test_timetable_across_days_and_hourly():
    times = planner.departure_times(dt.datetime(2026, 12, 16, 0, 30, tzinfo=UTC), 48, ["07:00", "16:30"], "Asia/Tokyo")
    assert [t.isoformat() for t in times] == [
        "2026-12-16T07:30:00+00:00", "2026-12-16T22:00:00+00:00", "2026-12-17T07:30:00+00:00", "2026-12-17T22:00:00+00:00"]
    hourly = planner.departure_times(dt.datetime(2026, 12, 16, 0, 30, tzinfo=UTC), 3, [], "Asia/Tokyo")
    assert [t.hour for t in hourly] == [1, 2, 3]


def _cli_args(path, *extra):
    return ["departures", "--forecast", str(path), "--lpp", "20", "--beam", "4", "--deadrise", "12.5",
            "--service-speed", "34.5", "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6", *extra]


def test_cli_prints_the_briefing_of_each_departure(tmp_path, capsys):
    start = now_hour()
    path = tmp_path / "f.csv"
    path.write_bytes(csv_forecast(start, 30, lambda k: 0.5 + 0.05 * k, lambda k: 4.5, lambda k: 140.0, issued_at=start))
    assert main(_cli_args(path, "--route-km", "29", "--hours", "12", "--from", start.isoformat(), "--json")) == 0
    answer = json.loads(capsys.readouterr().out)
    assert len(answer["departures"]) == 12 and answer["forecast"]["format"] == "csv"
    departure = answer["departures"][5]
    sea = departure["sea"]
    assert main(["briefing", "--lpp", "20", "--beam", "4", "--deadrise", "12.5", "--service-speed", "34.5",
                 "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6", "--hs", repr(sea["hs_m"]), "--t1", repr(sea["t1_s"]),
                 "--route-km", "29", "--json"]) == 0
    briefing = json.loads(capsys.readouterr().out)
    assert departure["rows"] == briefing["rows"] and departure["verdict"] == briefing["verdict"]
    assert main(_cli_args(path, "--route-km", "29", "--hours", "3", "--from", start.isoformat())) == 0
    text = capsys.readouterr().out
    assert "issued" in text and text.count("\n") == 2 + 3


def test_cli_refuses_stale_and_malformed_forecasts(tmp_path, capsys):
    old = now_hour() - dt.timedelta(hours=30)
    path = tmp_path / "old.csv"
    path.write_bytes(csv_forecast(old, 40, lambda k: 1.0, issued_at=old))
    assert main(_cli_args(path, "--route-km", "29")) == 2
    assert "stale" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_bytes(b"time,H1/3,T1\n2026-12-16T00:00Z,x,5\n")
    assert main(_cli_args(bad, "--route-km", "29", "--issued-at", now_hour().isoformat())) == 2
    assert "--forecast: CSV line 2: a value is not a number" in capsys.readouterr().err
    assert main(_cli_args(bad, "--issued-at", now_hour().isoformat())) == 2
    assert "--route-km or --waypoints" in capsys.readouterr().err
