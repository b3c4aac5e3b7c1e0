"""Seat lift-off model (docs/method.md, "Voyage exposure and seat impact") against JTSB/NMRI Table 13 (Nankyu 10, T = 4 s, 11.6 kn, head seas)."""

import math

import numpy as np
import pytest

from safespeed.method.exposure import encounter_frequency_rad_s
from safespeed.method import Hull, SeatRow, build_chart
from safespeed.method.impact import IMPACT_ACCEL_MAX_G, IMPACT_SEPARATION_MAX_M, seat_impact, seat_impacts

from tests.validation_data import VALIDATION_DIR, particulars, read_csv

ROWS = read_csv(VALIDATION_DIR / "seat_impact_nankyu10_table13_11.6kn.csv")
ROUNDING_G = 0.005  # the accelerations are printed to 0.01 G
PRINT_ROUNDING = 0.005  # and the results to 0.01


@pytest.mark.parametrize("row", ROWS, ids=[r["position"] for r in ROWS])
def test_table_13_within_the_rounding_band(row):
    accel_g = float(row["max_vertical_acc_G"])
    central = seat_impact(accel_g, 4.0, float(row["condition_value"]))
    if not row["collision_velocity_mps"]:
        assert not central.lift_off and central.impact_velocity_mps is None and central.risk == "none"
        return
    low = seat_impact(accel_g - ROUNDING_G, 4.0, 11.6)
    high = seat_impact(accel_g + ROUNDING_G, 4.0, 11.6)
    assert central.lift_off
    for field, printed in (
        ("impact_velocity_mps", float(row["collision_velocity_mps"])),
        ("max_separation_m", float(row["max_relative_distance_m"])),
    ):
        lo, hi = getattr(low, field), getattr(high, field)
        assert lo - PRINT_ROUNDING <= printed <= hi + PRINT_ROUNDING, (field, lo, printed, hi)
        assert getattr(central, field) == pytest.approx(printed, rel=0.15, abs=0.04)


def test_spec_example_row1():
    result = seat_impact(1.41, 4.0, 11.6)
    assert result.impact_velocity_mps == pytest.approx(4.65, abs=0.07)
    assert result.max_separation_m == pytest.approx(0.60, abs=0.01)
    assert result.risk == "danger"


def test_risk_levels_follow_the_jtsb_danger_line():
    assert seat_impact(1.13, 4.0, 11.6).risk == "caution"  # 1.05 m/s
    assert seat_impact(0.97, 4.0, 11.6).risk == "none"


def test_head_sea_encounter_frequency_by_hand():
    omega = 2 * math.pi / 4.0
    expected = omega + omega**2 * 11.6 * 1852 / 3600 / 9.807
    assert float(encounter_frequency_rad_s(4.0, 11.6)) == pytest.approx(expected, rel=1e-12)
    assert float(encounter_frequency_rad_s(4.0, 11.6, heading_deg=0.0)) == pytest.approx(
        omega - omega**2 * 11.6 * 1852 / 3600 / 9.807, rel=1e-12
    )


def test_impact_grows_with_acceleration():
    speeds = [seat_impact(a, 4.0, 11.6).impact_velocity_mps for a in (1.01, 1.1, 1.3, 1.6, 1.8, 1.86)]
    assert all(b > a for a, b in zip(speeds, speeds[1:]))


RANK = {"none": 0, "caution": 1, "danger": 2}


def test_case_3_risk_and_velocity_never_fall_as_acceleration_rises():
    """Issue case 3: at ω_e 3.07 rad/s the velocity was 20 m/s at 3.3 G and 0.8 m/s at 4.6 G, with 16 m
    of separation. Now: monotonic up to the model's range, then danger with no velocity."""
    a = np.linspace(0.0, 6.0, 6001)
    result = seat_impacts(a, 3.07)
    ranks = np.array([RANK[r] for r in result.risk])
    assert np.all(np.diff(ranks) >= 0)
    velocity = result.impact_velocity_mps
    solved = result.lift_off & result.in_model_range
    assert np.all(np.diff(velocity[solved]) >= 0) and np.all(np.diff(result.max_separation_m[solved]) >= 0)
    beyond = result.lift_off & ~result.in_model_range
    assert np.all(np.isnan(velocity[beyond])) and np.all(result.risk[beyond] == "danger")
    # Once beyond, beyond for every higher acceleration; the bound is where the tables stop (2.325 G).
    first = int(np.argmax(beyond))
    assert np.all(beyond[first:]) and a[first] == pytest.approx(IMPACT_ACCEL_MAX_G, abs=1.5e-3)
    assert np.all(result.max_separation_m[solved] <= IMPACT_SEPARATION_MAX_M)
    for accel in (3.3, 4.6):
        single = seat_impact(accel, 4.0, 11.6)
        assert single.risk == "danger" and single.impact_velocity_mps is None and single.flags == ["impact_model_range"]


TABLE_13_OMEGA_E = float(encounter_frequency_rad_s(4.0, 11.6))


def test_the_range_spans_the_jtsb_tables_up_to_2_32_g():
    """Issue 24 item 7: the tables reach 2.32 G (Table 15: 2.32 G, 15.5 m/s; 1.88 G, 10.67 m/s). Both get a
    velocity; 2.32 G at Table 13's encounter gives the printed 15.5 m/s; past the tables' last printed
    digit (2.325 G) the lift-off is danger, flagged, with no velocity."""
    for accel_g in (1.88, 2.32):
        result = seat_impact(accel_g, 4.0, 11.6)
        assert result.flags == [] and result.impact_velocity_mps is not None, accel_g
        assert result.risk == "danger"
    assert seat_impact(1.88, 4.0, 11.6).impact_velocity_mps == pytest.approx(10.67, rel=0.03)
    low, high = (seat_impact(a, 4.0, 11.6).impact_velocity_mps for a in (2.32 - ROUNDING_G, 2.32 + ROUNDING_G))
    assert low - 0.05 <= 15.5 <= high + 0.05
    assert IMPACT_ACCEL_MAX_G == pytest.approx(2.32 + ROUNDING_G)
    beyond = seat_impact(2.33, 4.0, 11.6)
    assert beyond.risk == "danger" and beyond.impact_velocity_mps is None and beyond.flags == ["impact_model_range"]


def test_separation_bound_at_long_encounter_periods():
    # Slow encounters (ω_e 1.5 rad/s): 1.6 G separates the passenger 4.8 m from the seat in the model,
    # more than the tables' span reaches: beyond the model's range, though inside its accelerations.
    result = seat_impacts(np.array([1.2, 1.5, 1.6]), 1.5)
    assert list(result.in_model_range) == [True, True, False] and list(result.risk) == ["danger"] * 3
    assert result.max_separation_m[1] <= IMPACT_SEPARATION_MAX_M < 4.8


def test_case_3_exship6_seat_between_two_dangerous_seats_is_dangerous():
    """Issue case 3: ss 7.12 in exship6's 2.0 m band showed "caution" between ss 7.0 and 7.3 "danger"."""
    p = particulars()["exship6"]
    hull = Hull(p["lpp_m"], p["beam_m"], p["deadrise_deg"])
    chart = build_chart(hull, [SeatRow(7.3), SeatRow(7.12), SeatRow(7.0)], p["service_speed_kn"]).as_dict()
    impacts = [row["cells"][3]["impact"] for row in chart["rows"]]
    assert [i["risk"] for i in impacts] == ["danger"] * 3
    fn_service = p["service_speed_kn"] * 1852 / 3600 / (9.807 * p["lpp_m"]) ** 0.5
    assert fn_service > 1.36
    for row in chart["rows"]:
        for cell in row["cells"]:
            # The impact is the service speed's: it carries the Fn > 1.36 flag, whatever the cell's speed.
            assert "froude_extrapolated" in cell["impact"]["flags"]
            beyond = "impact_model_range" in cell["impact"]["flags"]
            assert beyond == (cell["impact"]["lift_off"] and cell["impact"]["impact_velocity_mps"] is None)
    assert "impact_model_range" in chart["flags"]


def test_barely_above_one_g_lands_softly():
    result = seat_impact(1.0 + 1e-9, 4.0, 11.6)
    assert result.lift_off and result.impact_velocity_mps < 1e-3
