"""The analysis package on recordings generated with known amplitudes and periods (tests/recordings/synth.py).

Tolerances, and why:
- clean signals, 50/100/200 Hz: the statistics of the measured extremes within 1 % of those of the
  generated amplitudes. The sampled peak of a half-sine of ≥ 0.3 s misses its crest by ≤ 0.2 % at 50 Hz,
  the 15 Hz extreme filter takes ≤ 0.5 % off such a pulse; the count of encounters and of excursions
  beyond 1 G is exact (no generated amplitude lies within 3 % of 1 G).
- noise (0.01 G rms, several times a phone accelerometer's) and engine vibration (0.2–0.3 G at
  30–60 Hz) on a slowly turning phone: within 1 % + 0.015 G. After the 15 Hz filter the noise left is
  ≈ 0.0055 G rms at 100 Hz, and the extreme of a cycle is its largest excursion, biased by about +2σ
  of that (0.011 G); the vibration is ≥ 48 dB down.
- timestamps jittering by ±0.1 sample are fine for the motion; with engine vibration they would not
  be (sampling 58 Hz at uneven instants spreads it over all frequencies), so the vibration tests use
  even timestamps, as phones' sensor time stamps nearly are.
- the Rayleigh 95 % interval of σ (χ² with 2n degrees of freedom) covers the true σ in 95 ± 3 % of 600
  independent samples (binomial standard error 0.9 %).
"""

from __future__ import annotations

import numpy as np
import pytest

from safespeed.analysis import Conditions, RecordingError, parse_recording
from safespeed.analysis.analyse import analyse
from safespeed.analysis.encounters import amplitude_statistics
from safespeed.method import Hull, vertical_acceleration
from safespeed.method.impact import seat_impacts

from . import synth

HULL = Hull(20.0, 4.0, 12.5)


def _truth(down: np.ndarray) -> dict:
    ordered = np.sort(down)[::-1]
    return {"mean_g": down.mean(), "significant_g": ordered[: down.size // 3].mean(),
            "tenth_g": ordered[: down.size // 10].mean(), "max_g": ordered[0]}


def _analyse(data: bytes, name: str = "rec.csv", **conditions) -> dict:
    return analyse(parse_recording(data, name), Conditions(HULL, 7.6, **conditions))


def _check(leg: dict, s: synth.Synthetic, rel: float, abs_g: float = 0.0) -> None:
    for key, want in _truth(s.down_g).items():
        assert leg["down"][key] == pytest.approx(want, rel=rel, abs=abs_g), key
    for key, want in _truth(s.up_g).items():
        assert leg["up"][key] == pytest.approx(want, rel=rel, abs=abs_g), key
    assert leg["encounter_period_s"] == pytest.approx(s.period_s.mean(), rel=rel)


@pytest.mark.parametrize("fs", [50, 100, 200])
def test_clean_signal_any_rate_gives_the_generated_amplitudes_exactly_counted(fs):
    s = synth.crossing(fs, 600, tilt_deg=35, seed=fs, time_jitter_s=0.1 / fs)
    result = _analyse(synth.generic_csv(s) if fs == 50 else synth.phyphox_csv(s), speed_kn=24.0, hs_m=1.0)
    assert result["recording"]["sample_rate_hz"] == pytest.approx(fs, rel=1e-6)
    (leg,) = result["legs"]
    assert leg["encounters"] == s.down_g.size
    _check(leg, s, rel=0.01)
    assert leg["beyond_1g"]["count"] == int((s.down_g > 1.0).sum()) > 0
    assert leg["beyond_1g"]["per_minute"] == pytest.approx(leg["beyond_1g"]["count"] / (leg["duration_s"] / 60), rel=1e-3)
    lo, hi = leg["down"]["rayleigh_sigma_interval_g"]
    assert lo < 0.35 < hi


@pytest.mark.parametrize("fs", [100, 200])
def test_noise_vibration_and_a_turning_phone(fs):
    s = synth.crossing(fs, 600, tilt_deg=120, turn_deg=75, noise_g=0.01, seed=7,
                       vibration=((32.0, 0.3), (47.0, 0.2), (58.0, 0.3)))
    result = _analyse(synth.phyphox_csv(s, locale="de"), speed_kn=24.0, hs_m=1.0)
    (leg,) = result["legs"]
    assert leg["encounters"] == pytest.approx(s.down_g.size, rel=0.01)
    _check(leg, s, rel=0.01, abs_g=0.015)
    assert result["orientation_change_deg"] > 10


def test_without_the_filter_vibration_would_show(monkeypatch):
    """The test above can fail: with the extreme filter opened up to Nyquist, the vibration adds to the peaks."""
    from safespeed.analysis import vertical as vertical_module

    s = synth.crossing(200, 300, vibration=((45.0, 0.3),), seed=3)
    monkeypatch.setattr(vertical_module, "EXTREME_CUTOFF_HZ", 95.0)
    leg = _analyse(synth.phyphox_csv(s))["legs"][0]
    assert leg["up"]["significant_g"] > 1.2 * _truth(s.up_g)["significant_g"]


def test_speed_steps_make_legs_each_with_its_prediction():
    steps = ((600.0, 15.0), (1200.0, 25.0), (1800.0, 32.0))
    s = synth.crossing(100, 1800, speed_steps=steps, seed=11)
    result = _analyse(synth.phyphox_zip(s), "crossing.zip", hs_m=1.2, t1_s=4.5)
    legs = result["legs"]
    assert [round(leg["speed_kn"]) for leg in legs] == [15, 25, 32]
    assert all(leg["speed_source"] == "file" for leg in legs)
    assert legs[0]["start_s"] < 30 and legs[-1]["end_s"] > 1770
    for leg, (until, speed) in zip(legs, steps):
        assert leg["speed_kn"] == pytest.approx(speed, abs=0.3)
        # the median filter and the tolerance let a leg run a few seconds into the next ramp
        assert until - 600 <= leg["start_s"] and leg["end_s"] <= until + 10
        accel = vertical_acceleration(HULL, 7.6, leg["speed_kn"], 1.2, 4.5)
        assert leg["prediction"]["down"]["max_1000_g"] == pytest.approx(float(accel.down.max_1000_g), rel=1e-4)
        ratio = leg["prediction"]["measured_over_predicted"]
        assert ratio["max_1000"] == pytest.approx(leg["down"]["max_1000_g"] / float(accel.down.max_1000_g), rel=1e-3)
        assert ratio["max_1000_interval"][0] < ratio["max_1000"] < ratio["max_1000_interval"][1]
    # the ramps between the steps are no leg: fewer encounters in the legs than in the recording
    assert sum(leg["encounters"] for leg in legs) < result["encounters"]


def test_seat_impacts_from_the_excursions_beyond_1g():
    s = synth.crossing(100, 600, sigma_g=0.5, seed=5)
    leg = _analyse(synth.phyphox_csv(s), speed_kn=30.0)["legs"][0]
    lifting = s.down_g > 1.0
    want = seat_impacts(s.down_g[lifting], 2 * np.pi / s.period_s[lifting])
    assert leg["seat_impact"]["lift_offs"] == int(lifting.sum()) == leg["beyond_1g"]["count"]
    assert leg["seat_impact"]["max_impact_velocity_mps"] == pytest.approx(np.nanmax(want.impact_velocity_mps), rel=0.02)
    # amplitudes measured to ≈ 0.5 % may put one impact either side of the 2 m/s line
    assert abs(leg["seat_impact"]["dangerous"] - int((want.impact_velocity_mps > 2.0).sum())) <= 1
    assert leg["prediction"] is None and leg["prediction_missing"] == "no_hs"


def test_rayleigh_interval_covers_the_true_sigma_95_percent_of_the_time():
    rng = np.random.default_rng(2026)
    covered = 0
    for _ in range(600):
        lo, hi = amplitude_statistics(rng.rayleigh(0.4, 250))["rayleigh_sigma_interval_g"]
        covered += lo < 0.4 < hi
    assert 0.92 <= covered / 600 <= 0.98


def test_rayleigh_amplitudes_give_the_methods_ratios():
    """For Rayleigh amplitudes significant/mean = 1.60 (the method's factor) and 1/10/mean = 2.03."""
    x = np.random.default_rng(1).rayleigh(0.3, 200_000)
    stats = amplitude_statistics(x)
    assert stats["significant_g"] / stats["mean_g"] == pytest.approx(1.60, rel=0.005)
    assert stats["tenth_g"] / stats["mean_g"] == pytest.approx(2.03, rel=0.005)
    assert stats["significant_over_rayleigh"] == pytest.approx(1.0, abs=0.005)
    # the 1/1000 value is the method's: 3.096 × the mean amplitude
    assert stats["max_1000_g"] == pytest.approx(3.096 * 0.3 * np.sqrt(np.pi / 2), rel=0.003)
    assert stats["max_1000_g"] == pytest.approx(3.096 * stats["mean_g"], rel=0.003)


# --- formats --------------------------------------------------------------------------------------

SHORT = synth.crossing(100, 240, tilt_deg=50, seed=21, speed_steps=((240.0, 22.0),))


@pytest.mark.parametrize("name,make,fmt,unit", [
    ("a.csv", lambda s: synth.phyphox_csv(s, locale="en"), "phyphox-csv", "m/s^2"),
    ("a.csv", lambda s: synth.phyphox_csv(s, locale="de"), "phyphox-csv", "m/s^2"),
    ("a.zip", lambda s: synth.phyphox_zip(s, locale="en"), "phyphox-zip", "m/s^2"),
    ("a.zip", lambda s: synth.phyphox_zip(s, locale="de"), "phyphox-zip", "m/s^2"),
    ("a.csv", lambda s: synth.physics_toolbox_csv(s), "physics-toolbox", "G"),
    ("a.csv", lambda s: synth.physics_toolbox_csv(s, clock=True), "physics-toolbox", "G"),
    ("a.csv", lambda s: synth.generic_csv(s), "generic", "G"),
    ("a.csv", lambda s: synth.generic_csv(s, unit="m/s^2"), "generic", "m/s^2"),
    ("a.csv", lambda s: synth.generic_csv(s, unit="m/s^2", header_unit=True), "generic", "m/s^2"),
    ("a.csv", lambda s: synth.generic_csv(s, with_speed=True), "generic", "G"),
])
def test_each_format_parses_to_the_same_statistics(name, make, fmt, unit):
    result = _analyse(make(SHORT), name, speed_kn=22.0)
    assert result["recording"]["format"] == fmt and result["recording"]["accel_unit"] == unit
    assert result["recording"]["sample_rate_hz"] == pytest.approx(100, rel=1e-3)
    (leg,) = result["legs"]
    # with the file's speed the leg ends with the location track, a second before the accelerometer
    assert SHORT.down_g.size - 1 <= leg["encounters"] <= SHORT.down_g.size
    assert leg["down"]["significant_g"] == pytest.approx(_truth(SHORT.down_g)["significant_g"], rel=0.01)
    if fmt == "phyphox-zip" or "speed" in result["recording"]["columns"]:
        assert leg["speed_source"] == "file" and leg["speed_kn"] == pytest.approx(22.0, abs=0.3)
    assert result["recording"]["time_base"]


def _csv(rows: list[str], header: str = "t,az") -> bytes:
    return (header + "\n" + "\n".join(rows) + "\n").encode()


def _generic_rows(fs: float = 100.0, seconds: float = 70.0) -> list[str]:
    return [f"{i / fs:.4f},{1.0 + 0.2 * np.sin(i / fs * 5):.4f}" for i in range(int(fs * seconds))]


@pytest.mark.parametrize("mutate,words", [
    (lambda rows: [f"{i / 10:.2f},1.0" for i in range(1000)], ["10 Hz", "under 20 Hz"]),
    (lambda rows: rows[:3000] + rows[3010:], ["gap", "row 3002", "'t'"]),
    (lambda rows: rows[:500] + [rows[498]] + rows[501:], ["row 502", "does not follow", "'t'"]),
    (lambda rows: rows[:41] + ["0.4100,abc"] + rows[42:], ["'az'", "row 43", "'abc'"]),
    (lambda rows: rows[:200], ["lasts", "at least 60 s"]),
])
def test_refusals_name_the_column_row_and_value(mutate, words):
    with pytest.raises(RecordingError) as info:
        parse_recording(_csv(mutate(_generic_rows())))
    for word in words:
        assert word in str(info.value)


def test_refusals_of_files_without_a_usable_axis():
    with pytest.raises(RecordingError, match="no usable acceleration columns.*'time', 'pressure'"):
        parse_recording(_csv(["0,1013"], header="time,pressure"))
    linear = b'"Time (s)","Linear Acceleration x (m/s^2)","Linear Acceleration y (m/s^2)","Linear Acceleration z (m/s^2)"\n0,0,0,0\n'
    with pytest.raises(RecordingError, match="gravity removed"):
        parse_recording(linear)
    with pytest.raises(RecordingError, match="column 'az': the unit cannot be told"):
        parse_recording(_csv([f"{i / 100:.2f},{3.0 + 0.1 * np.sin(i):.3f}" for i in range(8000)]))
    with pytest.raises(RecordingError, match="at most 64 MiB"):
        parse_recording(b"t,az\n" + b"0" * (64 * 2**20))
    with pytest.raises(RecordingError, match="zip"):
        parse_recording(b"PK\x03\x04 not really a zip")
