"""R1, the band's worst case: in exact mode a cell is the lowest limit speed over its whole band
(previous edge, edge]; no wave height in the band gives a limit lower by more than BAND_TOLERANCE_KN.
JCI-2014 mode keeps the published procedure (the edge value) and the chart says which rule it used."""

import numpy as np
import pytest

from safespeed.method import Hull, SeatRow, build_chart, limit_speed
from safespeed.method.chart import BAND_TOLERANCE_KN

from tests.validation_data import particulars, published_chart

DENSE = 400


def exship(vessel: str):
    p = particulars()[vessel]
    seats = [SeatRow(float(r["ss"]), r["seat_row"]) for r in published_chart(vessel)]
    return Hull(p["lpp_m"], p["beam_m"], p["deadrise_deg"]), seats, p["service_speed_kn"]


def dense_band_minimum(hull, ss, lower, upper, service, t1_s=None, mitigation=True):
    """The limit at DENSE heights spread over (lower, upper]: min over the band, NaN when none reaches it."""
    heights = lower + (upper - lower) * np.arange(1, DENSE + 1) / DENSE
    speeds = limit_speed(hull, ss, heights, service, t1_s=t1_s, mitigation=mitigation).speed_kn
    return np.nan if np.all(np.isnan(speeds)) else float(np.nanmin(speeds))


def assert_band_worst(chart, hull, service, band_t1_s=None, mitigation=True):
    bands = chart.bands_m
    for row in chart.rows:
        for j, cell in enumerate(row.cells):
            lower = 0.0 if j == 0 else bands[j - 1]
            t1 = None if band_t1_s is None else band_t1_s[j]
            dense = dense_band_minimum(hull, row.seat.ss, lower, bands[j], service, t1, mitigation)
            if np.isnan(dense):
                assert cell.status == "service" or cell.speed_kn is not None  # capped by the band before
                continue
            assert cell.speed_kn is not None, (row.seat.ss, bands[j], dense)
            assert dense >= cell.speed_kn - BAND_TOLERANCE_KN, (row.seat.ss, bands[j], dense, cell.speed_kn)


def test_case_2_exship5_row_2_is_its_bands_worst():
    """Issue case 2: exship5 row 2, "~2.0 m": 5.24 kn at 2.0 m but 4.75 kn at 1.75 m (below 5 kn)."""
    hull, seats, service = exship("exship5")
    edge = build_chart(hull, seats[1:2], service, band_rule="upper_edge").rows[0].cells[3]
    worst = build_chart(hull, seats[1:2], service).rows[0].cells[3]
    assert edge.speed_kn == pytest.approx(5.24, abs=0.005) and edge.status == "limit"
    at_175 = float(limit_speed(hull, seats[1].ss, 1.75, service).speed_kn)
    assert at_175 == pytest.approx(4.75, abs=0.01)
    assert worst.status == "below_min" and worst.speed_kn <= at_175 + 1e-9
    assert 1.5 < worst.worst_hs_m < 2.0


@pytest.mark.parametrize("vessel", [f"exship{i}" for i in range(1, 7)])
def test_no_wave_height_in_a_band_gives_a_lower_limit(vessel):
    hull, seats, service = exship(vessel)
    assert_band_worst(build_chart(hull, seats, service), hull, service)


def test_band_worst_with_route_periods_and_without_mitigation():
    hull, seats, service = exship("exship2")
    periods = [3.0, 4.0, 4.5, 5.5]
    for mitigation in (True, False):
        chart = build_chart(hull, seats, service, band_t1_s=periods, mitigation=mitigation)
        assert_band_worst(chart, hull, service, periods, mitigation)


def test_the_chart_says_which_rule_it_used():
    hull, seats, service = exship("exship1")
    assert build_chart(hull, seats, service).as_dict()["band_rule"] == "band_worst"
    assert build_chart(hull, seats, service, mode="jci2014").as_dict()["band_rule"] == "upper_edge"
    assert build_chart(hull, seats, service, band_rule="upper_edge").as_dict()["band_rule"] == "upper_edge"


def test_band_worst_is_never_above_the_edge_value():
    for i in range(1, 7):
        hull, seats, service = exship(f"exship{i}")
        worst, edge = build_chart(hull, seats, service), build_chart(hull, seats, service, band_rule="upper_edge")
        for rw, re in zip(worst.rows, edge.rows):
            for cw, ce in zip(rw.cells, re.cells):
                if ce.speed_kn is not None:
                    assert cw.speed_kn is not None and cw.speed_kn <= ce.speed_kn + 1e-9
