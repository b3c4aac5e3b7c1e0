"""The planner's rows are never above the briefing of any sea the passage meets (property test over hulls,
seats and forecasts, Hypothesis derandomised), each forecast period turned into T1 at both ends of its
range, and the CLI prints the same."""

from __future__ import annotations

import datetime as dt
import json
from zoneinfo import ZoneInfo

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from safespeed.cli import main
from safespeed.forecasts import planner
from safespeed.forecasts.formats import parse_forecast
from safespeed.forecasts.geo import sample_route
from safespeed.forecasts.periods import PERIOD_KINDS, RATIOS
from safespeed.forecasts.series import passage_seas
from safespeed.method import Hull, SeatRow
from safespeed.method.briefing import build_briefing, computed_ceiling
from safespeed.method.errors import InvalidInput
from safespeed.reports.briefing import briefing_answer

from .gribgen import grib2_forecast
from .makers import UTC, WAYPOINTS, csv_forecast, help_csv, now_hour, open_meteo_file, open_meteo_response

START = dt.datetime(2026, 12, 16, 0, 0, tzinfo=UTC)
POINTS = sample_route(WAYPOINTS)


def _briefer(hull, seats, service, length_km, min_speed=5.0, yellow_rule="close"):
    ceiling = computed_ceiling(hull, seats, service, min_speed_kn=min_speed)

    def brief(hs, t1):
        try:
            result = build_briefing(hull, seats, service, hs, t1_s=t1, route_length_km=length_km, min_speed_kn=min_speed,
                                    ceilings=[ceiling], yellow_rule=yellow_rule).as_dict()
        except InvalidInput as exc:  # the sea is refused (a breaking sea): as the API's 422 becomes no_basis
            raise planner.NoBasis(str(exc), [{"field": exc.parameter}]) from None
        return briefing_answer(result, service_speed_kn=service, min_speed_kn=min_speed)
    return brief


def _met(forecast, d):
    """Every (H1/3, T1) the passage meets, as the planner briefs it: each sea at each end of its T1 range."""
    out = set()
    for sea in passage_seas(forecast, d.departure_at, d.passages_min):
        kind = PERIOD_KINDS[sea.period]
        hs = max(sea.hs_m, planner.HS_FLOOR_M)
        out |= {(hs, None)} if sea.period_s is None else {(hs, r.factor * sea.period_s) for r in kind.readings}
    return out


SEVERITY = {"service": 0, "limit": 1, "below_min": 2, "suspend": 3}


@settings(derandomize=True, max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    lpp=st.floats(15.0, 35.0), lpp_over_b=st.floats(3.5, 5.5), deadrise=st.floats(8.0, 25.0),
    service=st.floats(20.0, 40.0),
    seats=st.lists(st.floats(4.0, 8.5), min_size=1, max_size=4, unique=True),
    heights=st.lists(st.lists(st.floats(0.05, 2.8), min_size=7, max_size=7), min_size=3, max_size=3),
    periods=st.lists(st.floats(3.5, 8.0), min_size=7, max_size=7),
)
def test_every_planner_row_is_at_most_the_briefing_of_each_sea_met(lpp, lpp_over_b, deadrise, service, seats, heights,
                                                                 periods):
    hull = Hull(lpp, lpp / lpp_over_b, deadrise)
    rows = [SeatRow(ss, str(i)) for i, ss in enumerate(sorted(seats, reverse=True), start=1)]
    # Random seas every 4 h at three points along the route, an Open-Meteo mean period of unstated definition.
    responses = [open_meteo_response(lat, lon, START, 24, lambda k, h=h: h[k // 4], lambda k: periods[k // 4])
                 for (lat, lon), h in zip(WAYPOINTS, heights)]
    forecast = parse_forecast(open_meteo_file(responses), "om", POINTS, issued_at=START)
    brief = _briefer(hull, rows, service, 29.0)
    departures, _ = planner.plan(forecast, [START + dt.timedelta(hours=k) for k in range(0, 20, 3)], 29.0, service, brief)
    assert departures
    for d in departures:
        out = planner.departure_dict(d)
        if out["verdict"] == "no_basis":
            with pytest.raises(planner.NoBasis):
                for hs, t1 in _met(forecast, d):
                    brief(hs, t1)
            continue
        met = [brief(hs, t1) for hs, t1 in _met(forecast, d)]
        assert out["seas_briefed"] >= len(met)
        assert d.passages_min[0] == pytest.approx(29.0 / (service * 1.852) * 60)
        for i, row in enumerate(out["rows"]):
            for b in met:
                single = b["rows"][i]
                assert SEVERITY[row["status"]] >= SEVERITY[single["status"]]
                if single["max_speed_exact_kn"] is None:
                    assert row["max_speed_exact_kn"] is None
                elif row["max_speed_exact_kn"] is not None:
                    assert row["max_speed_exact_kn"] <= single["max_speed_exact_kn"]
                    assert row["max_speed_kn"] <= single["max_speed_kn"]
                assert not single["close_at_crossing"] or row["close_at_crossing"]
            # The binding sea is one met, and its briefing gives the row's status.
            binding = row["binding"]
            bound = brief(binding["hs_m"], None if binding["t1_from"]["quantity"] == "tied" else binding["t1_s"])
            assert bound["rows"][i]["status"] == row["status"]
        # Every option is one each sea met allows, at no more than its speed.
        for option in out["options"]:
            k = len(option["closed_rows"])
            for b in met:
                own = [o for o in b["options"] if len(o["closed_rows"]) <= k]
                assert own and option["speed_kn"] <= max(o["speed_kn"] for o in own)
            assert any(abs(option["passage_min"] - p) <= 0.5 for p in d.passages_min)
        assert VERDICTS[out["verdict"]] >= max(VERDICTS[b["verdict"]] for b in met)


VERDICTS = {"sail": 0, "close_rows": 1, "suspend": 2}


def test_a_lower_steeper_sea_binds_not_the_highest():
    # Lpp 15 m: 1.9 m / 4.8 s at departure is steeper than 2.0 m / 7.0 s half an hour later, and needs
    # less speed: the briefing of the highest sea alone would leave rows open that the steeper one closes.
    hull = Hull(15.0, 15.0 / 4.0, 15.0)
    rows = [SeatRow(ss, str(i)) for i, ss in enumerate([7.6, 7.2, 6.8, 6.4, 6.0, 5.6], start=1)]
    data = (f"# issued_at: {START.isoformat()}\ntime,H1/3,T1\n{START.isoformat()},1.9,4.8\n"
            f"{(START + dt.timedelta(minutes=30)).isoformat()},2.0,7.0\n"
            f"{(START + dt.timedelta(hours=12)).isoformat()},2.0,7.0\n").encode()
    forecast = parse_forecast(data, "c", [], issued_at=START)
    brief = _briefer(hull, rows, 30.0, 29.0)
    steep, high = brief(1.9, 4.8), brief(2.0, 7.0)
    assert high["verdict"] == "close_rows" and steep["verdict"] == "suspend"  # the premise
    (d,), _ = planner.plan(forecast, [START], 29.0, 30.0, brief)
    out = planner.departure_dict(d)
    assert out["verdict"] == "suspend"
    # No option under the organisation's rule; the other yellow rule's ("all rows open at <= 5 kn") as
    # the steep sea's own briefing offers it.
    assert [o for o in out["options"] if not o["opens_yellow_rows"]] == []
    assert [o["speed_kn"] for o in out["options"]] == [o["speed_kn"] for o in steep["options"]]
    for row, s_row in zip(out["rows"], steep["rows"]):
        assert (row["status"], row["max_speed_exact_kn"]) == (s_row["status"], s_row["max_speed_exact_kn"])
        assert row["binding"]["at"] == START.isoformat() and row["binding"]["hs_m"] == 1.9
        assert row["binding"]["t1_s"] == 4.8 and row["binding"]["t1_from"]["quantity"] == "tm01"
    assert out["sea"]["hs_m"] == 1.9 and out["sea"]["t1_s"] == 4.8  # the headline is the most severe sea


@pytest.mark.parametrize("yellow_rule", ["close", "min_speed"])
def test_a_passage_from_a_calm_sea_into_a_steep_one_keeps_both_yellow_rules(yellow_rule):
    # Departing in a calm sea (no yellow row) into the steep 1.9 m / 4.8 s one: the calm sea's briefing
    # offers no "open yellow rows" option because it has none to open, yet the passage has them.
    hull = Hull(15.0, 15.0 / 4.0, 15.0)
    rows = [SeatRow(ss, str(i)) for i, ss in enumerate([7.6, 7.2, 6.8, 6.4, 6.0, 5.6], start=1)]
    data = (f"# issued_at: {START.isoformat()}\ntime,H1/3,T1\n{START.isoformat()},0.3,4.0\n"
            f"{(START + dt.timedelta(minutes=30)).isoformat()},1.9,4.8\n"
            f"{(START + dt.timedelta(hours=12)).isoformat()},1.9,4.8\n").encode()
    forecast = parse_forecast(data, "c", [], issued_at=START)
    brief = _briefer(hull, rows, 30.0, 29.0, yellow_rule=yellow_rule)
    calm, steep = brief(0.3, 4.0), brief(1.9, 4.8)
    assert not any(r["status"] == "below_min" for r in calm["rows"])  # the premise
    assert any(r["status"] == "below_min" for r in steep["rows"])
    (d,), _ = planner.plan(forecast, [START], 29.0, 30.0, brief)
    out = planner.departure_dict(d)
    opening = [o for o in out["options"] if o["opens_yellow_rows"]]
    assert opening, out["options"]
    # At the steep sea's own speed (the calm sea allows more), closing no more rows than it does.
    assert [(o["speed_kn"], o["closed_rows"]) for o in opening] == [
        (o["speed_kn"], o["closed_rows"]) for o in steep["options"] if o["opens_yellow_rows"]
    ]
    if yellow_rule == "min_speed":  # the rule's own options: the passage can be sailed, as the steep sea's
        assert out["verdict"] == steep["verdict"] != "suspend"
    else:  # the other rule's option, shown last
        assert out["options"][-1] == opening[0] and out["verdict"] == "suspend"


def test_peak_period_briefed_at_both_ends_of_its_t1_range():
    # A GRIB2 file with the peak period alone (NOAA WAVEWATCH III's PERPW, 10/0/11): T1 is 0.77–0.83 Tp.
    hull = Hull(20.0, 4.0, 12.5)
    rows = [SeatRow(ss, str(i)) for i, ss in enumerate([7.6, 6.8, 6.0], start=1)]
    fields = {3: lambda la, lo, s: 1.2 + 0 * la, 11: lambda la, lo, s: 6.0 + 0 * la, 10: lambda la, lo, s: 140 + 0 * la}
    forecast = parse_forecast(grib2_forecast(START, [0, 6], fields), "ww3.grib2", POINTS)
    brief = _briefer(hull, rows, 34.5, 29.0)
    (d,), _ = planner.plan(forecast, [START], 29.0, 34.5, brief)
    out = planner.departure_dict(d)
    ends = sorted({round(b.t1_s, 3) for b in d.seas})
    assert ends == pytest.approx([0.7718 * 6.0, 0.8343 * 6.0], abs=2e-3)  # never 6.0 s unconverted
    for i, row in enumerate(out["rows"]):
        assert row["max_speed_exact_kn"] <= min(brief(1.2, t1)["rows"][i]["max_speed_exact_kn"] for t1 in ends)
    assert out["sea"]["t1_from"]["text"]["en"] in ("T1 from Tp × 0.77 (peak period)", "T1 from Tp × 0.83 (peak period)")
    assert out["sea"]["t1_from"]["field"] == "GRIB2 10/0/11 perpw"
    assert out["sea"]["t1_from"]["text"]["ja"].endswith("（ピーク周期）")


def test_period_ratios_are_the_jonswap_spectrum_s():
    # DNV-RP-C205 §3.5.5's fits: T1/Tp and Tz/Tp at γ = 1 and 3.3; Pierson–Moskowitz Tm−1,0/Tp = 0.857.
    for gamma in (1.0, 3.3):
        r = RATIOS[gamma]
        assert r["tm01"] == pytest.approx(0.7303 + 0.04936 * gamma - 0.006556 * gamma**2 + 0.000361 * gamma**3, rel=3e-3)
        assert r["tm02"] == pytest.approx(0.6673 + 0.05037 * gamma - 0.00623 * gamma**2 + 0.0003341 * gamma**3, rel=3e-3)
    assert RATIOS[1.0]["tm10"] == pytest.approx(0.857, abs=1e-3)
    kinds = {k: sorted(r.factor for r in v.readings) for k, v in PERIOD_KINDS.items()}
    assert kinds["grib2_perpw"] == pytest.approx([0.772, 0.834], abs=1e-3)
    assert kinds["grib2_mwp"] == pytest.approx([0.900, 0.924], abs=1e-3)  # ECMWF mwp, m−1/m0
    assert kinds["grib2_mp1"] == [1.0]
    # A period of unstated definition (Open-Meteo's is ECMWF's m−1/m0 or GFS Wave's peak period): from a peak
    # period's T1 to a zero-crossing period's.
    assert kinds["open_meteo_wave_period"] == pytest.approx([0.772, 1.086], abs=1e-3)


def test_open_meteo_points_short_of_the_route_end_flagged_and_worst_known_sea_taken():
    # Responses for the first two waypoints only: the last ~15 km of the route has no point of its own.
    calm = open_meteo_response(*WAYPOINTS[0], START, 12, lambda k: 0.6, lambda k: 5.0)
    rough = open_meteo_response(*WAYPOINTS[1], START, 12, lambda k: 0.6 if k < 1 else 1.8, lambda k: 5.0)
    forecast = parse_forecast(open_meteo_file([calm, rough]), "om", POINTS, issued_at=START)
    assert forecast.uncovered_km() == [(pytest.approx(POINTS[-1].along_km / 2, abs=1.2),
                                        pytest.approx(POINTS[-1].along_km), "route_end_uncovered")]
    # 29 km at 29 kn: ~32 min. The mid-route point is passed at ~16 min (0.6 m), not at arrival.
    departure = START + dt.timedelta(minutes=30)
    seas = passage_seas(forecast, departure, [29.0 / (29.0 * 1.852) * 60])
    mid = [s for s in seas if s.along_km and not s.flags]
    assert max(s.at for s in mid) < departure + dt.timedelta(minutes=20)
    # The uncovered stretch (the last half, met from ~16 to ~32 min) takes every known point's sea then.
    stand_ins = [s for s in seas if "route_end_uncovered" in s.flags]
    assert stand_ins and max(s.hs_m for s in stand_ins) > max(s.hs_m for s in mid)
    assert max(s.at for s in stand_ins) == departure + dt.timedelta(minutes=29.0 / (29.0 * 1.852) * 60)


def test_calm_forecast_briefed_at_the_floor():
    forecast = parse_forecast(csv_forecast(START, 6, lambda k: 0.0), "c", [], issued_at=START)
    seen = []
    real = _briefer(Hull(20.0, 4.0, 12.5), [SeatRow(7.0, "1")], 30.0, 20.0)
    planner.plan(forecast, [START], 20.0, 30.0, lambda hs, t1: seen.append((hs, t1)) or real(hs, t1))
    assert set(seen) == {(planner.HS_FLOOR_M, 5.0)}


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
    # A rising sea: every row binds at the passage's end, and is that sea's briefing row.
    assert {r["binding"]["at"] for r in departure["rows"]} == {sea["at"]}
    assert [{k: v for k, v in r.items() if k != "binding"} for r in departure["rows"]] == briefing["rows"]
    assert departure["verdict"] == briefing["verdict"]
    assert main(_cli_args(path, "--route-km", "29", "--hours", "3", "--from", start.isoformat())) == 0
    text = capsys.readouterr().out
    assert "issued" in text and text.count("\n") == 2 + 3
    assert "T1 = the forecast's mean period (m0/m1)" in text


def test_cli_reads_the_help_csv_on_the_route_clock_as_the_api_does(tmp_path, capsys):
    start = now_hour() - dt.timedelta(hours=1)
    zone = "Pacific/Auckland"
    path = tmp_path / "f.csv"
    path.write_bytes(help_csv(start, 24, zone, issued_at=start.astimezone(ZoneInfo(zone)).strftime("%Y/%m/%d %H:%M")))
    args = _cli_args(path, "--route-km", "29", "--hours", "6", "--from", start.isoformat(), "--json")
    assert main(args + ["--timezone", zone]) == 0
    forecast = json.loads(capsys.readouterr().out)["forecast"]
    assert forecast["local_time_zone"] == zone
    assert dt.datetime.fromisoformat(forecast["issued_at"]) == start == dt.datetime.fromisoformat(forecast["valid_from"])


def test_cli_refuses_a_forecast_issued_in_the_future_as_the_api_does(tmp_path, capsys):
    ahead = now_hour() + dt.timedelta(hours=30)
    path = tmp_path / "ahead.csv"
    path.write_bytes(csv_forecast(ahead, 40, lambda k: 1.0, issued_at=ahead))
    assert main(_cli_args(path, "--route-km", "29")) == 2
    assert "--forecast: the forecast's issue time" in capsys.readouterr().err
    # Within the tolerance (a clock a little fast) it is used, as by the API.
    near = now_hour() + dt.timedelta(minutes=30)
    path.write_bytes(csv_forecast(near, 40, lambda k: 1.0, issued_at=near))
    assert main(_cli_args(path, "--route-km", "29", "--hours", "1", "--from", (near + dt.timedelta(hours=1)).isoformat())) == 0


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


def test_no_forecast_period_briefs_the_tied_sea_and_says_so():
    response = open_meteo_response(*WAYPOINTS[0], START, 6, lambda k: 1.0, lambda k: 5.0)
    response["hourly"]["wave_period"] = [None] * 7
    forecast = parse_forecast(open_meteo_file([response]), "om", [], issued_at=START)
    brief = _briefer(Hull(20.0, 4.0, 12.5), [SeatRow(7.6, "1"), SeatRow(6.0, "2")], 34.5, 29.0)
    (d,), _ = planner.plan(forecast, [START], 29.0, 34.5, brief)
    out = planner.departure_dict(d)
    assert out["sea"]["tied"] and out["sea"]["t1_from"]["quantity"] == "tied"
    assert out["sea"]["t1_from"]["text"]["en"] == "no forecast period: the tied sea's T1 (3.86·√H1/3)"
    assert out["rows"][0]["max_speed_exact_kn"] == brief(1.0, None)["rows"][0]["max_speed_exact_kn"]
