"""Recordings as phones and seas make them (issue 24): gravity removed, impacts beyond the model's range,
slams and hull ringing, repeated time stamps and holes. Truth from tests/recordings/synth.py.

Tolerances, and why:
- slam peaks within 5 % (the issue's bound) of the true largest acceleration during the slam; the light
  signal's Gaussian (σ 2.5 ms) takes ≤ 2 % off a 40 ms half-sine and the parabola through the top three
  samples finds a crest between them to ≤ 1 % at 100 Hz.
- a sea of downward amplitudes all ≤ 0.94 G with slams on it: no lift-off; each trough within 0.02 G
  (the crossings' hysteresis) of its true depth; the 1/1000 value within 2 % of the Rayleigh fit of the
  true amplitudes (which is what the 1/1000 value of clean data is held to).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from safespeed.analysis import Conditions, RecordingError, parse_recording
from safespeed.analysis.analyse import _impacts, analyse
from safespeed.analysis.encounters import MAX1000_PER_SIGMA, amplitude_statistics, cycles
from safespeed.analysis.vertical import Vertical, moving_average, wave_and_slams
from safespeed.method import Hull
from safespeed.method.impact import seat_impacts

from . import synth

HULL = Hull(20.0, 4.0, 12.5)


def _analyse(data: bytes, name: str = "rec.csv", **conditions) -> dict:
    return analyse(parse_recording(data, name), Conditions(HULL, 7.6, **conditions))


def _rayleigh_max_1000(down: np.ndarray) -> float:
    return float(MAX1000_PER_SIGMA * np.sqrt(np.dot(down, down) / (2 * down.size)))


# --- 3. gravity-free data ---------------------------------------------------------------------------

CROSSING = synth.crossing(100, 240, tilt_deg=40, seed=31)
FREE = synth.without_gravity(CROSSING)


@pytest.mark.parametrize("name,data", [
    ("Accelerometer.csv", synth.phyphox_csv(FREE, plain_axes=True)),
    ("Accelerometer.csv", synth.phyphox_csv(FREE, locale="de")),
    ("crossing.zip", synth.phyphox_zip(FREE)),
    ("toolbox.csv", synth.physics_toolbox_csv(FREE)),
    ("az.csv", synth.generic_csv(CROSSING, unit="m/s^2", gravity=False)),
    ("az.csv", synth.generic_csv(CROSSING, unit="m/s^2", header_unit=True, gravity=False)),
    ("az.csv", synth.generic_csv(CROSSING, unit="G", header_unit=True, gravity=False)),
])
def test_gravity_free_data_is_refused_whatever_the_format(name, data):
    with pytest.raises(RecordingError) as info:
        parse_recording(data, name)
    assert info.value.code == "file_no_gravity"
    assert abs(info.value.params["gravity_g"]) < 0.1
    assert info.value.params["min_g"] == 0.8 and info.value.params["max_g"] == 1.2
    assert "not about 1 G" in info.value.message


def test_the_same_crossing_with_gravity_gives_its_gravity():
    recording = parse_recording(synth.phyphox_csv(CROSSING, plain_axes=True), "Accelerometer.csv")
    assert recording.gravity_g == pytest.approx(1.0, abs=0.01)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    fmt=st.sampled_from(["phyphox", "phyphox-de", "zip", "toolbox", "generic-mps2", "generic-g"]),
    sigma_g=st.floats(0.05, 1.2),
    period_s=st.floats(0.6, 3.0),
    tilt_deg=st.floats(0.0, 180.0),
    turn_deg=st.floats(0.0, 120.0),
    fs=st.sampled_from([50, 100, 200]),
    seed=st.integers(0, 10_000),
)
def test_gravity_free_input_never_yields_statistics(fmt, sigma_g, period_s, tilt_deg, turn_deg, fs, seed):
    s = synth.crossing(fs, 90, sigma_g=sigma_g, period_s=period_s, tilt_deg=tilt_deg, turn_deg=turn_deg, seed=seed)
    free = synth.without_gravity(s)
    data = {
        "phyphox": lambda: synth.phyphox_csv(free, plain_axes=True),
        "phyphox-de": lambda: synth.phyphox_csv(free, locale="de"),
        "zip": lambda: synth.phyphox_zip(free),
        "toolbox": lambda: synth.physics_toolbox_csv(free),
        "generic-mps2": lambda: synth.generic_csv(s, unit="m/s^2", gravity=False),
        "generic-g": lambda: synth.generic_csv(s, unit="G", header_unit=True, gravity=False),
    }[fmt]()
    with pytest.raises(RecordingError) as info:
        analyse(parse_recording(data, "a.zip" if fmt == "zip" else "a.csv"), Conditions(HULL, 7.6, speed_kn=20.0))
    assert info.value.code in {"file_no_gravity", "file_unit_unknown"}


# --- 4. impacts beyond the model's range ------------------------------------------------------------


def test_impacts_beyond_the_models_range_are_dangerous_with_no_velocity():
    s = synth.crossing(100, 600, sigma_g=0.75, seed=44)
    leg = _analyse(synth.phyphox_csv(s), speed_kn=30.0)["legs"][0]
    lifting = s.down_g > 1.0
    truth = seat_impacts(s.down_g[lifting], 2 * np.pi / s.period_s[lifting])
    beyond = int((~truth.in_model_range).sum())
    assert beyond > 0 and int(lifting.sum()) > beyond
    impact = leg["seat_impact"]
    assert impact["lift_offs"] == int(lifting.sum())
    assert impact["beyond_model_range"] == beyond and impact["flags"] == ["impact_model_range"]
    # the product's own rule (method.impact.risk_level): beyond the range is danger; amplitudes measured
    # to ≈ 0.5 % may put one impact either side of the 2 m/s line
    assert abs(impact["dangerous"] - int((truth.risk == "danger").sum())) <= 1 and impact["dangerous"] >= beyond
    assert impact["max_impact_velocity_mps"] is None and impact["max_separation_m"] is None


def test_six_lift_offs_at_1_2_to_2_4_g_count_as_the_chart_counts_them():
    down = np.array([1.2, 1.45, 1.7, 1.9, 2.15, 2.4])
    period = np.full(6, 1.3)
    truth = seat_impacts(down, 2 * np.pi / period)
    impact = _impacts(down, period)
    assert impact["dangerous"] == int((truth.risk == "danger").sum()) >= 3
    beyond = int((truth.lift_off & ~truth.in_model_range).sum())
    assert beyond >= 1  # 2.4 G is beyond the tables' span (2.325 G)
    assert impact["beyond_model_range"] == beyond and impact["max_impact_velocity_mps"] is None


def test_within_the_models_range_the_largest_velocity_is_given():
    s = synth.crossing(100, 600, sigma_g=0.42, seed=5, max_down_g=1.8)
    impact = _analyse(synth.phyphox_csv(s), speed_kn=30.0)["legs"][0]["seat_impact"]
    assert impact["lift_offs"] > 0 and impact["beyond_model_range"] == 0 and impact["flags"] == []
    assert impact["max_impact_velocity_mps"] > 0


# --- 5. slams and hull ringing ----------------------------------------------------------------------


@pytest.mark.parametrize("fs", [100, 200])
@pytest.mark.parametrize("ringing", [None, (12.0, 1.5, 0.08)], ids=["slams", "slams-and-ringing"])
def test_slams_and_hull_ringing_make_no_lift_off_and_are_reported_as_slams(fs, ringing):
    # slams just past the trough, the bow meeting the water while still falling: where a filter that
    # rings would deepen the trough
    s = synth.crossing(fs, 900, sigma_g=0.3, max_down_g=0.94, seed=3, slams=(60, 4.0, 0.04), slam_phase=0.55,
                       ringing=ringing)
    result = _analyse(synth.phyphox_csv(s), speed_kn=24.0, hs_m=1.0)
    (leg,) = result["legs"]
    assert leg["encounters"] == s.down_g.size
    assert leg["seat_impact"]["lift_offs"] == 0 and leg["beyond_1g"]["count"] == 0
    assert leg["down"]["max_g"] <= 0.94 + 0.02
    assert leg["down"]["max_1000_g"] == pytest.approx(_rayleigh_max_1000(s.down_g), rel=0.02)
    assert leg["slams"]["count"] == 60 == result["slams_total"]
    assert leg["slams"]["per_minute"] == pytest.approx(60 / (leg["duration_s"] / 60), rel=1e-3)
    assert leg["slams"]["max_peak_g"] == pytest.approx(s.slam_peak_g.max(), rel=0.05)
    # the upward extreme of a slamming cycle is the slam's peak (JCI 2014 §4.2)
    assert leg["up"]["max_g"] == pytest.approx(s.slam_peak_g.max(), rel=0.05)


@settings(max_examples=80, deadline=None)
@given(
    fs=st.sampled_from([100, 200]),
    height_g=st.floats(1.0, 6.0),
    width_s=st.floats(0.04, 0.15),
    phase=st.floats(0.55, 1.0),
    seed=st.integers(0, 10_000),
    ringing=st.one_of(st.none(), st.tuples(st.floats(10.0, 20.0), st.floats(0.05, 0.2), st.floats(0.03, 0.1))),
)
def test_slam_peaks_within_5_percent_and_no_trough_deepened(fs, height_g, width_s, phase, seed, ringing):
    """Slams of 1–6 G lasting 40–150 ms, anywhere from just past the trough to the turn upwards, hull
    ringing at 10–20 Hz of up to 20 % of the slam's height decaying within 0.1 s. Every peak within 5 %;
    for slams up to 60 ms every wave cycle found and its trough within 0.03 G: the troughs' tolerance
    (vertical.TROUGH_TOLERANCE_G, 0.02 G) and the ringing the 5 Hz filter lets through (1 % at 10 Hz). A
    longer pulse is partly wave-scale motion: what the filter passes of it stays in the wave, and with
    ringing on it can add a cycle."""
    ring = None if ringing is None else (ringing[0], ringing[1] * height_g, ringing[2])
    s = synth.crossing(fs, 60, sigma_g=0.3, max_down_g=0.94, seed=seed, slams=(10, height_g, width_s),
                       slam_phase=phase, ringing=ring)
    light, wave, troughs, extremes, slams = wave_and_slams(s.vertical_g, float(fs))
    assert slams.peak_g.size == s.slam_t_s.size
    # within 5 % of the slam's height (its peak acceleration is the wave's there plus the pulse)
    np.testing.assert_allclose(slams.peak_g, s.slam_peak_g, rtol=0, atol=0.05 * height_g)
    if width_s > 0.06:
        return
    v = Vertical(float(fs), s.t_s, wave, light, troughs, extremes, moving_average(wave, round(0.2 * fs)), slams,
                 1.0, 0.0, 5.0, 15.0)
    cyc = cycles(v)
    assert cyc.down_g.size == s.down_g.size
    assert (cyc.down_g <= s.down_g + 0.03).all()
    assert (cyc.down_g >= s.down_g - 0.03).all()


def test_double_amplitudes_rank_the_highest_third():
    """JCI 2014 §4.2: the cycles of the highest third are those of the highest double amplitudes."""
    down = np.array([1.0, 0.2, 0.5, 0.9, 0.3, 0.4])
    up = np.array([0.1, 2.0, 0.6, 0.2, 0.3, 0.2])
    # double amplitudes 1.1, 2.2, 1.1, 1.1, 0.6, 0.6: the top third is cycles 1 and 0 (stable order)
    assert amplitude_statistics(down, down + up)["significant_g"] == pytest.approx((0.2 + 1.0) / 2)
    assert amplitude_statistics(up, down + up)["significant_g"] == pytest.approx((2.0 + 0.1) / 2)


# --- 6. repeated time stamps and holes --------------------------------------------------------------


def _phyphox_rows(s: synth.Synthetic) -> tuple[str, list[str]]:
    header, *rows = synth.phyphox_csv(s).decode().splitlines()
    return header, rows


def _join(header: str, rows: list[str]) -> bytes:
    return ("\n".join([header, *rows]) + "\n").encode()


LONG = synth.crossing(100, 1800, tilt_deg=20, seed=61)


def _truth_significant(down: np.ndarray) -> float:
    ordered = np.sort(down)[::-1]
    return float(ordered[: down.size // 3].mean())


def test_a_repeated_time_stamp_and_a_65_ms_hole_are_repaired_and_said():
    header, rows = _phyphox_rows(LONG)
    rows = rows[:40_000] + [rows[40_000]] + rows[40_000:90_000] + rows[90_006:]  # one twice; 6 missing: 70 ms
    result = _analyse(_join(header, rows), speed_kn=24.0)
    repairs = result["recording"]["repairs"]
    assert repairs["duplicate_times_removed"] == 1
    assert repairs["gaps_filled"] == 1 and repairs["longest_gap_filled_s"] == pytest.approx(0.07, abs=1e-3)
    assert repairs["gaps_split"] == [] and len(repairs["stretches_s"]) == 1
    (leg,) = result["legs"]
    assert leg["encounters"] == LONG.down_g.size
    assert leg["down"]["significant_g"] == pytest.approx(_truth_significant(LONG.down_g), rel=0.01)


def test_a_gap_of_five_steps_is_filled():
    header, rows = _phyphox_rows(CROSSING)
    rows = rows[:10_000] + rows[10_004:]  # 4 samples missing: a step of 5
    repairs = parse_recording(_join(header, rows), "a.csv").repairs
    assert repairs.gaps_filled == 1 and repairs.longest_gap_filled_s == pytest.approx(0.05, abs=1e-3)


def test_a_long_gap_splits_the_recording_and_no_leg_spans_it():
    header, rows = _phyphox_rows(LONG)
    rows = rows[:60_000] + rows[60_500:176_000] + rows[176_200:]  # 5 s lost at 600 s; 2 s at 1760 s
    result = _analyse(_join(header, rows), speed_kn=24.0)
    repairs = result["recording"]["repairs"]
    assert [g["after_s"] for g in repairs["gaps_split"]] == pytest.approx([599.99, 1759.99], abs=0.01)
    assert [g["gap_s"] for g in repairs["gaps_split"]] == pytest.approx([5.01, 2.01], abs=0.01)
    # the stretch after the second gap is under 60 s: left out, and said
    assert len(repairs["stretches_s"]) == 2 and len(repairs["left_out_s"]) == 1
    legs = result["legs"]
    assert len(legs) == 2
    assert legs[0]["end_s"] <= 600.0 and legs[1]["start_s"] >= 605.0 and legs[1]["end_s"] <= 1760.0
    kept = (LONG.cycle_start_s > 1.0) & (LONG.cycle_start_s < 1758.0)
    # every cycle but the ones cut by the gaps and the ends
    assert abs(sum(leg["encounters"] for leg in legs) - int(kept.sum())) <= 8
    for leg in legs:
        assert leg["down"]["significant_g"] == pytest.approx(_truth_significant(LONG.down_g), rel=0.03)


def test_only_what_cannot_be_analysed_is_refused():
    header, rows = _phyphox_rows(CROSSING)
    pieces = rows[:5000] + rows[5200:10_000] + rows[10_200:15_000] + rows[15_200:20_000] + rows[20_200:]
    with pytest.raises(RecordingError) as info:  # 240 s cut into stretches of under 60 s
        parse_recording(_join(header, pieces), "a.csv")
    assert info.value.code == "file_gap"
    assert info.value.params["row"] == 5002 and info.value.params["max_gap_s"] == 0.1
    with pytest.raises(RecordingError) as info:  # time going back cannot be put right
        parse_recording(_join(header, rows[:5000] + [rows[4000]] + rows[5000:]), "a.csv")
    assert info.value.code == "file_time_not_increasing"
