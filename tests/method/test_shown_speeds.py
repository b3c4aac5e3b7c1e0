"""Issue 24 item 8: a limit is never shown above itself. Exact mode prints limit speeds rounded down to
0.1 kn (chart, briefing, their options and chart cells); JCI-2014 mode prints as the publication does."""

import math

import pytest

from safespeed.method import Hull, SeatRow, build_chart
from safespeed.method.briefing import build_briefing
from safespeed.method.chart import shown_speed_kn

HULL = Hull(20.0, 4.0, 12.5)  # exship1
SEATS = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]


def _down(speed_kn: float) -> float:
    return math.floor(round(speed_kn * 10, 6)) / 10


@pytest.mark.parametrize(("exact", "shown"), [(14.251, 14.2), (14.29999, 14.2), (14.3, 14.3), (10.5945, 10.5), (7.0, 7.0)])
def test_exact_mode_rounds_down_to_the_printed_digit(exact, shown):
    assert shown_speed_kn(exact, "exact") == shown


def test_jci2014_mode_prints_as_the_publication():
    assert shown_speed_kn(14.251, "jci2014") == 14.3 and shown_speed_kn(14.249, "jci2014") == 14.2


def test_no_chart_cell_shows_more_than_its_limit():
    chart = build_chart(HULL, SEATS, 34.5).as_dict()
    cells = [c for r in chart["rows"] for c in r["cells"] if c["speed_exact_kn"] is not None]
    assert any(c["speed_exact_kn"] - math.floor(c["speed_exact_kn"] * 10) / 10 >= 0.05 for c in cells)
    for c in cells:
        assert c["speed_kn"] == _down(c["speed_exact_kn"]) <= c["speed_exact_kn"]
    # Row 1 in the 1.0 m band: 10.59 kn is a 10.5 kn limit, not 10.6.
    assert chart["rows"][0]["cells"][1]["speed_exact_kn"] == pytest.approx(10.5945, abs=1e-4)
    assert chart["rows"][0]["cells"][1]["speed_kn"] == 10.5


def test_no_briefing_speed_shows_more_than_its_limit():
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0).as_dict()
    for row in brief["rows"]:
        assert row["max_speed_kn"] == _down(row["max_speed_exact_kn"]) <= row["max_speed_exact_kn"]
        cell = row["chart_cell"]
        if cell["speed_exact_kn"] is not None:
            assert cell["speed_kn"] == _down(cell["speed_exact_kn"])
    limits = [r["max_speed_exact_kn"] for r in brief["rows"]]
    assert brief["options"][0]["speed_kn"] == _down(min(limits)) == 10.5


def test_jci2014_charts_and_briefings_keep_the_published_rounding():
    chart = build_chart(HULL, SEATS, 34.5, mode="jci2014").as_dict()
    cells = [c for r in chart["rows"] for c in r["cells"] if c["speed_exact_kn"] is not None]
    assert all(c["speed_kn"] == round(c["speed_exact_kn"], 1) for c in cells)
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, mode="jci2014").as_dict()
    assert all(r["max_speed_kn"] == round(r["max_speed_exact_kn"], 1) for r in brief["rows"])
