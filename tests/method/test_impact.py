"""Seat lift-off model (SPEC §9) against JTSB/NMRI Table 13 (Nankyu 10, T = 4 s, 11.6 kn, head seas)."""

import math

import pytest

from safespeed.method.exposure import encounter_frequency_rad_s
from safespeed.method.impact import seat_impact

from tests.validation_data import VALIDATION_DIR, read_csv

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
    speeds = [seat_impact(a, 4.0, 11.6).impact_velocity_mps for a in (1.01, 1.1, 1.3, 1.6, 2.0, 3.0)]
    assert all(b > a for a, b in zip(speeds, speeds[1:]))


def test_barely_above_one_g_lands_softly():
    result = seat_impact(1.0 + 1e-9, 4.0, 11.6)
    assert result.lift_off and result.impact_velocity_mps < 1e-3
