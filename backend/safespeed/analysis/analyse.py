"""A recording analysed: per steady-speed leg the measured statistics, the excursions beyond 1 G, the
seat impacts they cause, the slams, and the method's prediction for the same hull, station, speed and
sea. A recording with long gaps is analysed stretch by stretch (parse.Repairs); no leg spans a gap."""

from __future__ import annotations

import numpy as np

from ..method.errors import InvalidInput
from ..method.forward import tied_sea_period_s, vertical_acceleration
from ..method.impact import MODEL_RANGE_FLAG, seat_impacts
from . import encounters as enc
from .conditions import Conditions, PredictionMissing
from .legs import Leg, steady_legs
from .parse import Recording, parse_recording
from .vertical import Vertical, filters_description, vertical

HEAD_SEAS_DEG = 180.0
HEADING_TOLERANCE_DEG = 45.0
SERIES_POINTS = 1500
ANALYSIS_VERSION = 3  # 2: time_base and prediction_missing as codes; 3: slams, repairs, wave scale


def _round(value, digits: int = 5):
    if value is None:
        return None
    if isinstance(value, list):
        return [_round(v, digits) for v in value]
    return round(float(value), digits)


def _stats_out(s: dict) -> dict:
    return {k: (v if k == "n" else _round(v)) for k, v in s.items()}


def _impacts(down_g: np.ndarray, period_s: np.ndarray) -> dict:
    """The lift-off model (method/impact.py) applied to each excursion beyond 1 G, as a sinusoidal
    seat motion of that cycle's amplitude and period — the model's own assumption. Beyond the model's
    range an impact is dangerous and has no velocity, as on the chart; so the largest velocity and
    separation are given only when every impact is within it."""
    lifting = down_g > 1.0
    if not lifting.any():
        return {
            "lift_offs": 0,
            "max_impact_velocity_mps": None,
            "max_separation_m": None,
            "dangerous": 0,
            "beyond_model_range": 0,
            "flags": [],
        }
    result = seat_impacts(down_g[lifting], 2.0 * np.pi / period_s[lifting])
    beyond = int((~result.in_model_range).sum())
    return {
        "lift_offs": int(lifting.sum()),
        "max_impact_velocity_mps": None if beyond else _round(result.impact_velocity_mps.max(), 4),
        "max_separation_m": None if beyond else _round(result.max_separation_m.max(), 4),
        "dangerous": int((result.risk == "danger").sum()),
        "beyond_model_range": beyond,
        "flags": [MODEL_RANGE_FLAG] if beyond else [],
    }


def _slams(v: Vertical, inside: np.ndarray, minutes: float) -> dict:
    peaks = v.slams.peak_g[inside]
    return {
        "count": int(peaks.size),
        "per_minute": _round(peaks.size / minutes if minutes > 0 else 0.0, 4),
        "max_peak_g": _round(peaks.max(), 4) if peaks.size else None,
        "mean_peak_g": _round(peaks.mean(), 4) if peaks.size else None,
    }


def _prediction(
    conditions: Conditions, speed_kn: float | None, down: dict
) -> tuple[dict | None, PredictionMissing | None]:
    if conditions.hull is None:
        return None, "no_hull"
    if speed_kn is None:
        return None, "no_speed"
    if conditions.hs_m is None:
        return None, "no_hs"
    accel = vertical_acceleration(conditions.hull, conditions.ss, speed_kn, conditions.hs_m, conditions.t1_s)
    flags = accel.flags()
    if (
        conditions.heading_deg is not None
        and abs(((conditions.heading_deg - HEAD_SEAS_DEG) + 180) % 360 - 180) > HEADING_TOLERANCE_DEG
    ):
        flags = [*flags, "heading_not_head_seas"]
    predicted = {
        "down": {
            "mean_g": _round(accel.down.mean_g),
            "significant_g": _round(accel.down.significant_g),
            "max_1000_g": _round(accel.down.max_1000_g),
        },
        "up": {
            "mean_g": _round(accel.up.mean_g),
            "significant_g": _round(accel.up.significant_g),
            "max_1000_g": _round(accel.up.max_1000_g),
        },
        "t1_s": _round(conditions.t1_s if conditions.t1_s is not None else tied_sea_period_s(conditions.hs_m), 4),
        "tied_sea": conditions.t1_s is None,
        "flags": flags,
    }
    ratio = None
    p_max, p_sig = float(accel.down.max_1000_g), float(accel.down.significant_g)
    if down["max_1000_g"] is not None and p_max > 0:
        lo, hi = down["max_1000_interval_g"]
        ratio = {
            "max_1000": _round(down["max_1000_g"] / p_max, 4),
            "max_1000_interval": [_round(lo / p_max, 4), _round(hi / p_max, 4)],
            "significant": None
            if down["significant_g"] is None or p_sig <= 0
            else _round(down["significant_g"] / p_sig, 4),
        }
    predicted["measured_over_predicted"] = ratio
    return predicted, None


def _leg_result(
    index: int, leg: Leg, speed_source: str | None, v: Vertical, cyc: enc.Cycles, conditions: Conditions
) -> dict:
    t = v.t_s
    inside = (t[cyc.start] >= leg.start_s) & (t[cyc.end] <= leg.end_s)
    down, up, period = cyc.down_g[inside], cyc.up_g[inside], cyc.period_s[inside]
    double = down + up
    down_stats, up_stats = enc.amplitude_statistics(down, double), enc.amplitude_statistics(up, double)
    minutes = leg.duration_s / 60.0
    beyond = int((down > 1.0).sum())
    slam_times = t[v.slams.peak_index] if v.slams.peak_index.size else np.empty(0)
    warnings = []
    if down.size < enc.STABLE_ENCOUNTERS:
        warnings.append("fewer_than_200_encounters")
    prediction, missing = (
        (None, "too_few_encounters") if down.size < 2 else _prediction(conditions, leg.speed_kn, down_stats)
    )
    return {
        "index": index,
        "start_s": _round(leg.start_s, 3),
        "end_s": _round(leg.end_s, 3),
        "duration_s": _round(leg.duration_s, 3),
        "speed_kn": _round(leg.speed_kn, 3),
        "speed_spread_kn": _round(leg.speed_spread_kn, 3),
        "speed_source": speed_source,
        "encounters": int(down.size),
        "encounter_period_s": _round(period.mean(), 4) if period.size else None,
        "down": _stats_out(down_stats),
        "up": _stats_out(up_stats),
        "beyond_1g": {"count": beyond, "per_minute": _round(beyond / minutes if minutes > 0 else 0.0, 4)},
        "seat_impact": _impacts(down, period),
        "slams": _slams(v, (slam_times >= leg.start_s) & (slam_times <= leg.end_s), minutes),
        "prediction": prediction,
        "prediction_missing": missing,
        "histogram_down": enc.histogram(down, down_stats["rayleigh_sigma_g"]),
        "warnings": warnings,
    }


def _series(t: np.ndarray, x: np.ndarray, points: int = SERIES_POINTS) -> dict:
    """For drawing: per bucket its minimum and maximum, so that no peak disappears in decimation."""
    buckets = max(1, min(points, x.size // 2))
    edges = np.linspace(0, x.size, buckets + 1).astype(np.int64)
    lows, highs = np.minimum.reduceat(x, edges[:-1]), np.maximum.reduceat(x, edges[:-1])
    times = t[edges[:-1]]
    t_out = np.repeat(times, 2)
    v_out = np.column_stack([lows, highs]).ravel()
    return {"t_s": [round(float(v), 3) for v in t_out], "a_g": [round(float(v), 4) for v in v_out]}


def verdict(leg: dict, *, digits: int = 2) -> str | None:
    """One line: '1/1000 downward measured 0.82 G, predicted 0.95 G at 24 kn, H1/3 1.1 m'."""
    measured = leg["down"]["max_1000_g"]
    if measured is None:
        return None
    text = f"1/1000 downward measured {measured:.{digits}f} G"
    if leg["prediction"] is not None:
        text += f", predicted {leg['prediction']['down']['max_1000_g']:.{digits}f} G"
    if leg["speed_kn"] is not None:
        text += f" at {leg['speed_kn']:.0f} kn"
    return text


def _legs(recording: Recording, conditions: Conditions, start: float, end: float, notes: list[str]):
    if recording.speed_kn is not None and recording.speed_kn.size >= 2:
        assert recording.speed_t_s is not None  # speed_t_s comes with speed_kn
        return steady_legs(recording.speed_t_s, recording.speed_kn, start, end), "file"
    return [Leg(start, end, conditions.speed_kn, None)], ("given" if conditions.speed_kn is not None else None)


def analyse(recording: Recording, conditions: Conditions) -> dict:
    notes = list(recording.notes)
    with_speed = recording.speed_kn is not None and recording.speed_kn.size >= 2
    if with_speed and conditions.speed_kn is not None:
        notes.append("speed_kn was given, but the file's speed data were used")
    results: list[dict] = []
    series_t, series_a, gravity, change = [], [], [], 0.0
    all_down, slam_count = [], 0
    for start, end in recording.repairs.stretches_s:
        # The times increase (parse._repair_time): a stretch is a slice, a view, not a copy.
        first = int(np.searchsorted(recording.t_s, start, side="left"))
        stop = int(np.searchsorted(recording.t_s, end, side="right"))
        v = vertical(recording.t_s[first:stop], recording.accel_g[first:stop], recording.sample_rate_hz)
        cyc = enc.cycles(v)
        legs, source = _legs(recording, conditions, float(v.t_s[0]), float(v.t_s[-1]), notes)
        results += [_leg_result(len(results) + i, leg, source, v, cyc, conditions) for i, leg in enumerate(legs)]
        points = max(2, round(SERIES_POINTS * (end - start) / max(recording.duration_s, 1e-9)))
        drawn = _series(v.t_s, v.extremes_g, points)
        series_t += drawn["t_s"]
        series_a += drawn["a_g"]
        gravity.append(v.gravity_magnitude_g)
        change = max(change, v.orientation_change_deg)
        all_down.append(cyc.down_g)
        slam_count += int(v.slams.peak_g.size)
    if with_speed and not results:
        notes.append("no steady-speed leg of at least 2 minutes in the speed data")
    for leg in results:
        line = verdict(leg)
        if line is not None and conditions.hs_m is not None:
            line += f", H1/3 {conditions.hs_m:g} m"
        leg["verdict"] = line
    down_g = np.concatenate(all_down)
    return {
        "analysis_version": ANALYSIS_VERSION,
        "recording": recording.describe(),
        "conditions": {
            "ss": conditions.ss,
            "speed_kn": conditions.speed_kn,
            "hs_m": conditions.hs_m,
            "t1_s": conditions.t1_s,
            "heading_deg": conditions.heading_deg,
            "hull": None
            if conditions.hull is None
            else {
                "lpp_m": conditions.hull.lpp_m,
                "beam_m": conditions.hull.beam_m,
                "deadrise_deg": conditions.hull.deadrise_deg,
            },
        },
        "filters": filters_description(v),
        "gravity_magnitude_g": _round(float(np.median(gravity)), 4),
        "orientation_change_deg": _round(change, 2),
        "encounters": int(down_g.size),
        "beyond_1g_total": int((down_g > 1.0).sum()),
        "slams_total": slam_count,
        "legs": results,
        "notes": notes,
        "series": {"t_s": series_t, "a_g": series_a},
        "speed_series": None if recording.speed_kn is None else _speed_series(recording),
    }


def _speed_series(recording: Recording, points: int = 600) -> dict:
    assert recording.speed_t_s is not None and recording.speed_kn is not None  # called for a recording with speed only
    step = max(1, recording.speed_kn.size // points)
    return {
        "t_s": [round(float(t), 2) for t in recording.speed_t_s[::step]],
        "speed_kn": [round(float(s), 3) for s in recording.speed_kn[::step]],
    }


def analyse_file(data: bytes, filename: str, conditions: Conditions) -> dict:
    """Parse and analyse; raises RecordingError for the file, InvalidInput for the conditions."""
    return analyse(parse_recording(data, filename), conditions)


__all__ = ["Conditions", "InvalidInput", "analyse", "analyse_file", "verdict"]
