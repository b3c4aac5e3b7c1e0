import pytest

from safespeed.method import Hull, InvalidInput, SeatRow, build_chart
from safespeed.method.briefing import build_briefing

HULL = Hull(20.0, 4.0, 12.5)  # exship1
SEATS = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]


@pytest.mark.parametrize("band_j", range(4))
def test_briefing_speeds_equal_the_chart_cells_for_the_same_sea(band_j):
    chart = build_chart(HULL, SEATS, 34.5, seat_impact=False).as_dict()
    brief = build_briefing(HULL, SEATS, 34.5, chart["bands_m"][band_j]).as_dict()
    for chart_row, row in zip(chart["rows"], brief["rows"]):
        cell = chart_row["cells"][band_j]
        assert row["status"] == cell["status"]
        if cell["status"] == "service":
            assert row["max_speed_exact_kn"] == 34.5
        else:
            assert row["max_speed_exact_kn"] == pytest.approx(cell["speed_exact_kn"], abs=1e-7)


def test_briefing_never_allows_more_speed_in_a_higher_sea():
    """Past ~2 m the tied sea's waves are long enough for the raw limit to rise again (exship1's front
    row: 1.5 kn at 2 m, 6.7 kn at 3.5 m); the briefing caps like the chart does."""
    speeds = [[r["max_speed_exact_kn"] for r in build_briefing(HULL, SEATS, 34.5, hs).as_dict()["rows"]]
              for hs in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5)]
    for lower, higher in zip(speeds, speeds[1:]):
        assert all(hi <= lo + 1e-12 for lo, hi in zip(lower, higher))
    assert speeds[-1][0] == pytest.approx(speeds[3][0], abs=1e-7)


def test_rows_to_close_and_the_time_cost_by_hand():
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0).as_dict()
    limits = [r["max_speed_exact_kn"] for r in brief["rows"]]
    assert [r["close_at_crossing"] for r in brief["rows"]] == [u < 20.0 for u in limits]
    assert brief["rows"][0]["close_at_crossing"] and not brief["rows"][5]["close_at_crossing"]
    first = brief["options"][0]
    assert first["closed_rows"] == [] and first["speed_kn"] == round(min(limits), 1)
    passage = lambda kn: 30_000 / (kn * 1852 / 3600) / 60  # noqa: E731
    assert first["passage_min"] == pytest.approx(passage(min(limits)), rel=1e-12)
    assert first["delay_min"] == pytest.approx(passage(min(limits)) - passage(20.0), rel=1e-12)
    last = brief["options"][-1]
    assert last["speed_kn"] == 20.0 and last["delay_min"] == 0.0
    assert last["closed_rows"] == [r["label"] for r in brief["rows"] if r["close_at_crossing"]]
    delays = [o["delay_min"] for o in brief["options"]]
    assert delays == sorted(delays, reverse=True)


def test_calm_day_nothing_to_close():
    brief = build_briefing(HULL, SEATS, 34.5, 0.5, route_length_km=30.0).as_dict()
    assert all(r["status"] == "service" and not r["close_at_crossing"] for r in brief["rows"])
    assert brief["options"] == [
        {"closed_rows": [], "speed_kn": 34.5, "passage_min": pytest.approx(30_000 / (34.5 * 1852 / 3600) / 60),
         "delay_min": 0.0}
    ]


def test_independent_period_and_flags():
    brief = build_briefing(HULL, SEATS, 34.5, 3.5, t1_s=8.0).as_dict()
    assert brief["sea"] == {"hs_m": 3.5, "t1_s": 8.0, "tied": False}
    assert {"hs_m", "t1_s", "wavelength_m"} <= set(brief["flags"])


def test_crossing_speed_above_service_is_refused():
    with pytest.raises(InvalidInput) as err:
        build_briefing(HULL, SEATS, 34.5, 1.0, crossing_speed_kn=40.0)
    assert err.value.parameter == "crossing_speed_kn"
