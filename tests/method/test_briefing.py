"""The morning briefing (method/briefing.py): the chart is its ceiling (issue 11, R2)."""

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from safespeed.method import Hull, InvalidInput, SeatRow, build_chart
from safespeed.method.briefing import ChartCeiling, build_briefing
from safespeed.method.chart import shown_speed_kn
from safespeed.method.forward import breaking_period_s

from ..validation_data import particulars, published_chart

HULL = Hull(20.0, 4.0, 12.5)  # exship1
SEATS = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]


def _exship(name: str) -> tuple[Hull, list[SeatRow], float]:
    p = particulars()[name]
    seats = [SeatRow(float(r["ss"]), r["seat_row"]) for r in published_chart(name)]
    return Hull(p["lpp_m"], p["beam_m"], p["deadrise_deg"]), seats, p["service_speed_kn"]


def test_exship1_seat_rows_are_the_published_six():
    hull, seats, service = _exship("exship1")
    assert (hull, service) == (HULL, 34.5) and [s.ss for s in seats] == [s.ss for s in SEATS]


def test_case1_briefing_at_1_2_m_is_bounded_by_the_1_5_m_cell():
    """Issue 11 case 1: at 1.2 m the briefing gave row 1 "limit 5.1 kn" and row 6 12.2 kn while the
    chart's "~1.5 m" cell says 5 kn or less (row 1) and 7.1 kn (row 6)."""
    hull, seats, service = _exship("exship1")
    chart = build_chart(hull, seats, service, seat_impact=False).as_dict()
    brief = build_briefing(hull, seats, service, 1.2).as_dict()
    assert brief["bounding_chart"]["band_m"] == 1.5 and brief["bounding_chart"]["source"] == "computed"
    assert brief["bounding_chart"]["approval_number"] is None
    row1, row6 = brief["rows"][0], brief["rows"][5]
    assert row1["computed_speed_kn"] == pytest.approx(5.13, abs=0.01)  # today's sea alone: the old answer
    assert row1["status"] == "below_min" and row1["max_speed_kn"] <= 5.0 and row1["close_at_crossing"]
    assert row6["max_speed_kn"] == 7.0 and row6["computed_speed_kn"] == pytest.approx(12.23, abs=0.01)
    for chart_row, row in zip(chart["rows"], brief["rows"]):
        cell = chart_row["cells"][2]
        assert row["chart_cell"] == {k: cell[k] for k in ("band_m", "status", "speed_kn", "speed_exact_kn")}
        assert row["status"] == cell["status"]
        assert row["max_speed_exact_kn"] <= cell["speed_exact_kn"]
    # Rows 1–4 are below the minimum in the 1.5 m band: every option keeps them closed and sails at most
    # the open rows' cells.
    assert [o["closed_rows"] for o in brief["options"]] == [["1", "2", "3", "4"], ["1", "2", "3", "4", "5"], []]
    assert [o["speed_kn"] for o in brief["options"]] == [5.8, 7.0, 5.0]  # 7.06 kn, rounded down
    # The last is the other rule's, always shown: every row open at the minimum speed or less.
    assert [o["opens_yellow_rows"] for o in brief["options"]] == [False, False, True]
    assert brief["verdict"] == "close_rows"


@pytest.mark.parametrize("hs", [2.01, 2.5, 3.5])
def test_case1_above_the_top_band_every_row_is_suspended_with_no_option(hs):
    """Issue 11 case 1: at 2.5 and 3.5 m ("over 2.0 m: suspend") the briefing offered 5.1 kn with
    rows 1–5 closed."""
    hull, seats, service = _exship("exship1")
    brief = build_briefing(hull, seats, service, hs, route_length_km=30.0).as_dict()
    assert brief["verdict"] == "suspend" and brief["suspend_reason"] == "above_top_band"
    assert brief["options"] == []
    assert brief["bounding_chart"]["above_top_band"] and brief["bounding_chart"]["band_m"] is None
    for row in brief["rows"]:
        assert row["status"] == "suspend" and row["max_speed_kn"] is None and row["close_at_crossing"]
        assert row["chart_cell"] is None


def test_over_top_band_min_speed_chart_closes_every_row_too():
    chart = build_chart(HULL, SEATS, 34.5, seat_impact=False, over_top_band="min_speed").as_dict()
    brief = build_briefing(HULL, SEATS, 34.5, 2.5, ceilings=[ChartCeiling.from_chart(chart, "default")]).as_dict()
    assert brief["verdict"] == "suspend" and [o for o in brief["options"] if not o["opens_yellow_rows"]] == []
    assert {r["status"] for r in brief["rows"]} == {"below_min"}


def test_band_edges_belong_to_their_own_band():
    """(previous edge, edge]: exactly 1.0 m is the "~1.0 m" band, just above it the "~1.5 m" band."""
    chart = build_chart(HULL, SEATS, 34.5, seat_impact=False).as_dict()
    at = build_briefing(HULL, SEATS, 34.5, 1.0).as_dict()
    above = build_briefing(HULL, SEATS, 34.5, 1.0 + 1e-9).as_dict()
    assert at["bounding_chart"]["band_m"] == 1.0 and above["bounding_chart"]["band_m"] == 1.5
    assert [r["max_speed_kn"] for r in at["rows"]] == [c["cells"][1]["speed_kn"] for c in chart["rows"]]
    assert [r["status"] for r in above["rows"]] == [c["cells"][2]["status"] for c in chart["rows"]]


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


def test_an_approved_chart_lower_than_todays_computation_bounds_the_briefing():
    """A stricter approved chart (here JCI-2014 mode with a 10 kn minimum) is the ceiling even where
    today's own computation would allow more; its identity is in the answer."""
    approved = build_chart(HULL, SEATS, 34.5, min_speed_kn=10.0, mode="jci2014", seat_impact=False).as_dict()
    ceiling = ChartCeiling.from_chart(approved, "approved", digest="ab" * 32, revision=3, approval_number="JCI-2026-000001")
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, ceilings=[ceiling]).as_dict()
    assert brief["bounding_chart"] | {} == {
        "source": "approved", "approved": True, "approval_number": "JCI-2026-000001", "digest": "ab" * 32,
        "revision": 3, "mode": "jci2014", "bands_m": [0.5, 1.0, 1.5, 2.0], "band_m": 1.0, "above_top_band": False,
        "over_top_band": "suspend",
    }
    for chart_row, row in zip(approved["rows"], brief["rows"]):
        cell = chart_row["cells"][1]
        assert row["max_speed_exact_kn"] <= cell["speed_exact_kn"] + 1e-12
        if cell["status"] == "below_min":
            assert row["status"] == "below_min" and row["close_at_crossing"]


def test_a_chart_with_other_bands_bounds_by_its_own_bands():
    chart = build_chart(HULL, SEATS, 34.5, bands_m=[0.8, 1.2], seat_impact=False).as_dict()
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, ceilings=[ChartCeiling.from_chart(chart, "default")]).as_dict()
    assert brief["bounding_chart"]["band_m"] == 1.2
    assert [r["max_speed_exact_kn"] for r in brief["rows"]] == pytest.approx(
        [min(r["computed_speed_kn"], c["cells"][1]["speed_exact_kn"]) for r, c in zip(brief["rows"], chart["rows"])])
    assert build_briefing(HULL, SEATS, 34.5, 1.3, ceilings=[ChartCeiling.from_chart(chart, "default")]).verdict == "suspend"


def test_a_bounding_chart_must_cover_every_seat_row():
    chart = build_chart(HULL, SEATS[:3], 34.5, seat_impact=False).as_dict()
    with pytest.raises(InvalidInput) as err:
        build_briefing(HULL, SEATS, 34.5, 1.0, ceilings=[ChartCeiling.from_chart(chart, "default")])
    assert err.value.parameter == "ceilings"


def test_rows_to_close_and_the_time_cost_by_hand():
    brief = build_briefing(HULL, SEATS, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0).as_dict()
    limits = [r["max_speed_exact_kn"] for r in brief["rows"]]
    assert [r["close_at_crossing"] for r in brief["rows"]] == [u < 20.0 for u in limits]
    assert brief["rows"][0]["close_at_crossing"] and not brief["rows"][5]["close_at_crossing"]
    first = brief["options"][0]
    assert first["closed_rows"] == [] and first["speed_kn"] == shown_speed_kn(min(limits), "exact") == 10.5
    passage = lambda kn: 30_000 / (kn * 1852 / 3600) / 60  # noqa: E731
    # Timed at the speed as printed (10.5 kn), the speed sailed.
    assert first["passage_min"] == pytest.approx(passage(10.5), rel=1e-12)
    assert first["delay_min"] == pytest.approx(passage(10.5) - passage(20.0), rel=1e-12)
    last = brief["options"][-1]
    assert last["speed_kn"] == 20.0 and last["delay_min"] == 0.0
    assert last["closed_rows"] == [r["label"] for r in brief["rows"] if r["close_at_crossing"]]
    delays = [o["delay_min"] for o in brief["options"]]
    assert delays == sorted(delays, reverse=True)
    assert brief["verdict"] == "close_rows"


def test_calm_day_nothing_to_close():
    brief = build_briefing(HULL, SEATS, 34.5, 0.5, route_length_km=30.0).as_dict()
    assert all(r["status"] == "service" and not r["close_at_crossing"] for r in brief["rows"])
    assert brief["verdict"] == "sail" and brief["suspend_reason"] is None
    assert brief["options"] == [
        {"closed_rows": [], "speed_kn": 34.5, "passage_min": pytest.approx(30_000 / (34.5 * 1852 / 3600) / 60),
         "delay_min": 0.0, "opens_yellow_rows": False}
    ]


def test_every_row_below_minimum_is_a_suspension_without_options():
    brief = build_briefing(HULL, SEATS[:4], 34.5, 1.5).as_dict()
    assert {r["status"] for r in brief["rows"]} == {"below_min"}
    assert brief["verdict"] == "suspend" and brief["suspend_reason"] == "no_open_row"
    # Only the other rule's option: every row open at the minimum speed or less.
    assert [(o["closed_rows"], o["speed_kn"], o["opens_yellow_rows"]) for o in brief["options"]] == [([], 5.0, True)]


def test_independent_period_and_flags():
    brief = build_briefing(HULL, SEATS, 34.5, 1.5, t1_s=8.0).as_dict()
    assert brief["sea"] == {"hs_m": 1.5, "t1_s": 8.0, "tied": False}
    assert {"t1_s", "wavelength_m"} <= set(brief["flags"])
    assert all({"t1_s", "wavelength_m"} <= set(r["flags"]) for r in brief["rows"])


def test_crossing_speed_above_service_is_refused():
    with pytest.raises(InvalidInput) as err:
        build_briefing(HULL, SEATS, 34.5, 1.0, crossing_speed_kn=40.0)
    assert err.value.parameter == "crossing_speed_kn"


# --- properties (Hypothesis, derandomised by the method suite's profile) ---------------------------

hulls = st.builds(lambda lpp, lb, beta: Hull(lpp, lpp / lb, beta),
                  st.floats(13.0, 25.0), st.floats(3.0, 6.0), st.floats(10.0, 30.0))
seat_lists = st.lists(st.floats(3.0, 9.5), min_size=1, max_size=5).map(
    lambda ss: [SeatRow(s, str(i)) for i, s in enumerate(sorted(ss, reverse=True), start=1)])
seas = st.floats(0.05, 3.0)
periods = st.none() | st.floats(2.0, 9.0)


@settings(max_examples=60, deadline=None)
@given(hulls, seat_lists, st.floats(20.0, 45.0), seas, periods, st.sampled_from(["exact", "jci2014"]))
def test_a_briefing_never_allows_more_than_its_bounding_chart(hull, seats, service, hs, t1, mode):
    assume(t1 is None or t1 >= float(breaking_period_s(hs)))  # a breaking sea is refused (R4)
    # JCI-2014 mode's raw quartics past Fn 1.36 (its 5-kn grid runs past the service speed) can give
    # a negative G: refused (R5).
    assume(mode == "exact" or math.ceil(service / 5) * 5 * 1852 / 3600 <= 1.36 * math.sqrt(9.807 * hull.lpp_m))
    brief = build_briefing(hull, seats, service, hs, t1_s=t1, mode=mode)
    ceiling = brief.ceilings[0]
    j = ceiling.band_index(hs)
    for row in brief.rows:
        if j is None:
            assert row.status in ("suspend", "below_min") and row.max_speed_kn is None
            continue
        cell = ceiling.cells_for(row.seat.ss)[j]
        assert row.max_speed_kn <= service
        if cell.speed_kn is not None:
            assert row.max_speed_kn <= cell.speed_kn
        if cell.status == "below_min":
            assert row.status == "below_min" and row.close_at_crossing
        if row.computed_speed_kn is not None:
            assert row.max_speed_kn <= row.computed_speed_kn
    for option in brief.options:
        open_rows = [r for r in brief.rows if r.seat.label not in option.closed_rows]
        if option.opens_yellow_rows:  # the other rule's option: at the minimum speed or less
            assert option.speed_kn <= 5.0 and any(r.status == "below_min" for r in open_rows)
            assert all(r.status == "below_min" or option.speed_kn <= r.max_speed_kn for r in open_rows)
            continue
        assert all(r.status != "below_min" and option.speed_kn <= r.max_speed_kn for r in open_rows)
    if j is None:
        assert brief.options == [] and brief.verdict == "suspend"


@settings(max_examples=60, deadline=None)
@given(hulls, seat_lists, st.floats(20.0, 45.0), seas, seas, periods)
def test_a_briefing_never_allows_more_in_a_higher_sea(hull, seats, service, h1, h2, t1):
    """Same period rule (tied, or one given T1) for both seas. Across bands it follows from the
    chart's own capping; within a band from R1 (a cell is the band's worst case)."""
    assume(h1 < h2)
    assume(t1 is None or t1 >= float(breaking_period_s(h2)))  # a breaking sea is refused (R4)
    lower = build_briefing(hull, seats, service, h1, t1_s=t1)
    higher = build_briefing(hull, seats, service, h2, t1_s=t1)
    rank = {"service": 0, "limit": 1, "below_min": 2, "suspend": 3}
    for lo, hi in zip(lower.rows, higher.rows):
        assert rank[hi.status] >= rank[lo.status] or (lo.status, hi.status) == ("suspend", "below_min")
        if hi.max_speed_kn is not None:
            assert lo.max_speed_kn is not None and hi.max_speed_kn <= lo.max_speed_kn + 1e-9


def test_case2_inside_a_band_the_briefing_never_allows_more_than_lower_in_that_band():
    """exship5 row 2: 4.75 kn (below the minimum) at 1.75 m; the edge value 5.24 kn at 2.0 m is a
    cell the briefing may not exceed, but a higher sea may not allow more than 1.75 m does either."""
    hull, seats, service = _exship("exship5")
    lower = build_briefing(hull, seats[1:2], service, 1.75).rows[0]
    higher = build_briefing(hull, seats[1:2], service, 2.0).rows[0]
    assert lower.status == "below_min"
    assert higher.status == "below_min" and higher.max_speed_kn <= lower.max_speed_kn


def test_a_crossing_speed_below_the_minimum_keeps_the_rows_that_allow_more():
    # Issue 29: at 1.2 m / 5 s with a 6 kn minimum, row 6 allows 7.0 kn; a crossing planned at 5 kn
    # closed nothing more, yet every option was dropped (5 < 6) and the verdict said "suspend: no row
    # can be used" over a table showing row 6 open.
    brief = build_briefing(HULL, SEATS, 34.5, 1.2, t1_s=5.0, crossing_speed_kn=5.0, min_speed_kn=6.0).as_dict()
    assert [r["close_at_crossing"] for r in brief["rows"]] == [True] * 5 + [False]
    assert brief["verdict"] == "close_rows" and brief["suspend_reason"] is None
    own = [(o["closed_rows"], o["speed_kn"]) for o in brief["options"] if not o["opens_yellow_rows"]]
    assert own == [(["1", "2", "3", "4", "5"], 5.0)]
    # Options whose rows need less than the minimum stay no options: at 30 kn, rows 1-4 closed is none.
    fast = build_briefing(HULL, SEATS, 34.5, 1.2, t1_s=5.0, crossing_speed_kn=30.0, min_speed_kn=6.0).as_dict()
    assert [(o["closed_rows"], o["speed_kn"]) for o in fast["options"] if not o["opens_yellow_rows"]] == [
        (["1", "2", "3", "4", "5"], 7.0)
    ]
