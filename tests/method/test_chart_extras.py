"""Per-cell seat impact and voyage exposure in the chart (docs/method.md, "Voyage exposure and seat impact")."""

import math

import numpy as np
import pytest

from safespeed.method import Criterion, Hull, InvalidInput, SeatRow, build_chart, limit_speed, vertical_acceleration
from safespeed.method.exposure import encounter_count, expected_max_over_significant
from safespeed.method.impact import seat_impact

HULL = Hull(20.0, 4.0, 12.5)
SEATS = [SeatRow(7.6, "1"), SeatRow(5.6, "6")]


def test_cell_impact_is_the_lift_off_model_at_service_speed():
    chart = build_chart(HULL, SEATS, 34.5).as_dict()
    for row in chart["rows"]:
        for cell in row["cells"]:
            band = cell["band_m"]
            accel = float(vertical_acceleration(HULL, row["ss"], 34.5, band).down.max_1000_g)
            expected = seat_impact(accel, 3.86 * math.sqrt(band), 34.5)
            got = cell["impact"]
            assert got["accel_g"] == pytest.approx(accel, rel=1e-12)
            assert got["lift_off"] == expected.lift_off == (accel > 1.0)
            assert got["risk"] == expected.risk
            assert ("impact_model_range" in got["flags"]) == (not expected.in_model_range)
            if expected.lift_off and expected.in_model_range:
                assert got["impact_velocity_mps"] == pytest.approx(expected.impact_velocity_mps, rel=1e-6)
                assert got["max_separation_m"] == pytest.approx(expected.max_separation_m, rel=1e-6)


def test_green_cells_never_lift_off_and_front_rows_are_worse():
    chart = build_chart(HULL, SEATS, 34.5).as_dict()
    for row in chart["rows"]:
        for cell in row["cells"]:
            if cell["status"] == "service":
                assert cell["impact"]["risk"] == "none"
    front, back = (r["cells"][1]["impact"] for r in chart["rows"])
    assert front["impact_velocity_mps"] > back["impact_velocity_mps"] > 0
    assert front["risk"] == "danger"


def test_chart_without_seat_impact():
    chart = build_chart(HULL, SEATS, 34.5, seat_impact=False).as_dict()
    assert all(c["impact"] is None for r in chart["rows"] for c in r["cells"])


def test_route_criterion_uses_the_encounter_count():
    route = Criterion(route_length_km=30.0)
    speed = float(limit_speed(HULL, 7.6, 1.0, 34.5, criterion=route).speed_kn)
    n = float(encounter_count(30.0, speed, 3.86))
    significant = float(vertical_acceleration(HULL, 7.6, speed, 1.0).down.significant_g)
    assert significant * float(expected_max_over_significant(n)) == pytest.approx(1.0, abs=1e-6)
    chart = build_chart(HULL, SEATS, 34.5, criterion=route).as_dict()
    cell = chart["rows"][0]["cells"][1]
    assert cell["speed_exact_kn"] == pytest.approx(speed, rel=1e-9)
    assert cell["encounters"] == pytest.approx(n, rel=1e-9)
    assert chart["criterion"]["statistic"] == "voyage_max" and chart["criterion"]["route_length_km"] == 30.0


def test_longer_route_means_lower_limit_speed():
    speeds = [float(limit_speed(HULL, 7.6, 1.0, 34.5, criterion=Criterion(route_length_km=km)).speed_kn)
              for km in (5.0, 30.0, 120.0)]
    assert speeds[0] > speeds[1] > speeds[2]


def test_route_only_with_the_downward_criterion():
    with pytest.raises(InvalidInput) as err:
        Criterion("upward", route_length_km=10.0)
    assert err.value.parameter == "route_length_km"


def test_fixed_criterion_cells_have_no_encounter_count():
    assert all(c["encounters"] is None for r in build_chart(HULL, SEATS, 34.5).as_dict()["rows"] for c in r["cells"])


def test_band_periods_from_a_route():
    tied = build_chart(HULL, SEATS, 34.5).as_dict()
    longer = build_chart(HULL, SEATS, 34.5, band_t1_s=[4.0, 5.0, 5.5, 6.0]).as_dict()
    assert tied["rows"][0]["cells"][1]["speed_exact_kn"] != longer["rows"][0]["cells"][1]["speed_exact_kn"]
    with pytest.raises(InvalidInput):
        build_chart(HULL, SEATS, 34.5, band_t1_s=[4.0])
    assert np.isfinite(longer["rows"][1]["cells"][3]["impact"]["accel_g"])


def test_route_search_starts_at_the_minimum_speed():
    """Slower means more waves on the route: at a crawl the expected maximum grows without bound, so
    a cell is a limit above the minimum speed or below_min, never 'limit at 0 kn'."""
    route = Criterion(route_length_km=30.0)
    chart = build_chart(HULL, SEATS, 34.5, criterion=route, bands_m=(0.5, 1.0, 1.5, 2.0, 3.0)).as_dict()
    statuses = set()
    for row in chart["rows"]:
        for cell in row["cells"]:
            statuses.add(cell["status"])
            if cell["status"] == "limit":
                assert cell["speed_exact_kn"] > 5.0
    assert "below_min" in statuses
    front_high = chart["rows"][0]["cells"][4]
    assert front_high["status"] == "below_min" and front_high["speed_exact_kn"] == pytest.approx(5.0)
    with pytest.raises(InvalidInput) as err:
        build_chart(HULL, SEATS, 34.5, criterion=route, mode="jci2014")
    assert err.value.parameter == "mode"
