"""From the phone's three axes to the seat's vertical acceleration, its waves and its slams.

Gravity: a phone taped under a seat lies in any orientation and may be turned during the crossing.
The specific force averaged over tens of seconds is gravity (the craft's vertical acceleration averages
to zero), so a zero-phase low-pass of each axis at GRAVITY_CUTOFF_HZ tracks the gravity vector through
slow orientation changes. The vertical is the projection on its direction, in units of its median
magnitude (which also takes out the sensor's scale error), minus 1, less what drifts slower than
DRIFT_CUTOFF_HZ: positive up, in G.

What is read from it (JCI 2014 §4.2 reads extremes from lightly smoothed data and the zero crossings
that delimit each cycle from heavier smoothing; defined here in time, not in samples, so that 50, 100
and 200 Hz recordings give the same numbers):
- light: a Gaussian smoothing of PEAK_SIGMA_S. Its kernel is positive, so it can neither ring nor
  create an undershoot, and a 40 ms half-sine pulse keeps its peak within 2 %: the slams' peaks.
- slams: upward pulses standing more than SLAM_MIN_G above the wave-scale motion, found on a
  FIND_SIGMA_S smoothing (which takes 30–60 Hz engine vibration down by ≥ 18 dB), no longer than
  SLAM_MAX_S; pulses within SLAM_MERGE_S of one another are one slam (the highest) and its ringing.
  Each is cut out of the light signal (drawn straight across) before any filter below: left in, it
  would ring through them and deepen the troughs beside it.
- wave: the cut signal through a zero-phase 4th-order Butterworth low-pass at WAVE_CUTOFF_HZ (8th
  order after filtfilt): 12 Hz hull ringing 61 dB down, engine vibration more. Its zero crossings
  (after the report's 200 ms moving average) delimit the cycles: at wave scale.
- smooth: the cut signal through the same filter at EXTREME_CUTOFF_HZ: 30–60 Hz engine vibration
  ≥ 48 dB down, a wave's half-cycle within 0.5 % of its height. The upward extremes are read from it,
  the slams put back from the light signal (JCI 2014 §4.2 reads a slamming cycle's maximum at the
  slam's peak).
- troughs: the smooth signal where it keeps within TROUGH_TOLERANCE_G of the wave; where they part
  (hull ringing, which the smooth filter passes) the higher of the two, so that ringing deepens no
  trough by more than that tolerance and what the wave filter lets through of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage, signal

GRAVITY_CUTOFF_HZ = 0.05
DRIFT_CUTOFF_HZ = 0.01
WAVE_CUTOFF_HZ = 5.0
EXTREME_CUTOFF_HZ = 15.0
PEAK_SIGMA_S = 0.0025
FIND_SIGMA_S = 0.01
SLAM_MIN_G = 0.15
SLAM_FLOOR_G = 0.05
"""a slam runs on either side of its core while it stands this much above the wave"""
SLAM_REACH_S = 0.05
SLAM_SETTLE_G = 0.02
SLAM_MERGE_S = 0.25
SLAM_MAX_S = 0.5
SLAM_PASSES = 3
CROSSING_WINDOW_S = 0.2
TROUGH_TOLERANCE_G = 0.02


@dataclass(frozen=True)
class Slams:
    start: np.ndarray
    """first sample of each slam (with its ringing)"""
    end: np.ndarray
    """one past its last sample"""
    peak_index: np.ndarray
    peak_g: np.ndarray
    """the largest upward vertical acceleration during the slam, from the light signal [G]"""


@dataclass(frozen=True)
class Vertical:
    fs_hz: float
    t_s: np.ndarray
    wave_g: np.ndarray
    """the wave-scale vertical acceleration [G, up positive]: cycles, their amplitudes and lift-offs"""
    light_g: np.ndarray
    """lightly smoothed, slams and all"""
    troughs_g: np.ndarray
    """each cycle's downward extreme is read from this: see wave_and_slams"""
    extremes_g: np.ndarray
    """the smooth signal with the slams put back from the light one: each cycle's upward extreme"""
    crossings_g: np.ndarray
    """the heavier-smoothed signal whose zero crossings delimit the cycles"""
    slams: Slams
    gravity_magnitude_g: float
    """the median measured gravity in G (sensor scale check)"""
    orientation_change_deg: float
    """the largest angle the gravity direction moved from its median during the recording"""
    wave_cutoff_hz: float
    extreme_cutoff_hz: float


def resample_uniform(t_s: np.ndarray, values: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Phone sensors time-stamp with jitter: linear interpolation onto an even grid at the mean rate."""
    n = int(np.floor((t_s[-1] - t_s[0]) * fs_hz)) + 1
    grid = t_s[0] + np.arange(n) / fs_hz
    out = np.empty((n, values.shape[1]))
    for j in range(values.shape[1]):
        out[:, j] = np.interp(grid, t_s, values[:, j])
    return grid, out


def moving_average(x: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average (no delay), shrinking at the ends."""
    if window <= 1:
        return x.copy()
    csum = np.concatenate([[0.0], np.cumsum(x)])
    half_lo, half_hi = window // 2, window - window // 2
    n = x.size
    # The full windows without index arrays (three of them would take 24 bytes a sample).
    out = np.empty(n)
    first, last = half_lo, n - half_hi
    if last >= first:
        np.subtract(csum[window:], csum[: n - window + 1], out=out[first : last + 1])
        out[first : last + 1] /= window
        ends = np.concatenate([np.arange(first), np.arange(last + 1, n)])
    else:
        ends = np.arange(n)
    lo, hi = np.maximum(ends - half_lo, 0), np.minimum(ends + half_hi, n)
    out[ends] = (csum[hi] - csum[lo]) / (hi - lo)
    return out


def _gaussian(x: np.ndarray, sigma_s: float, fs_hz: float) -> np.ndarray:
    sigma = sigma_s * fs_hz
    return x.copy() if sigma < 0.3 else ndimage.gaussian_filter1d(x, sigma, mode="nearest")


def _slam_spans(standing_g: np.ndarray, fs_hz: float) -> list[tuple[int, int]]:
    """[start, end) of each slam: the highest of the cores above SLAM_MIN_G that follow one another
    within SLAM_MERGE_S, widened while above SLAM_FLOOR_G (by at most SLAM_REACH_S or the core's own
    width). The other cores of the group are its hull ringing: no slams of their own, and left in, for
    the wave filter to take out whole (cutting out only their upper halves would leave the lower ones to
    pull the wave down)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], (standing_g > SLAM_MIN_G).astype(np.int8), [0]])))
    cores = list(zip(edges[::2].tolist(), edges[1::2].tolist()))
    groups: list[list[tuple[int, int]]] = []
    for core in cores:
        if groups and core[0] - groups[-1][-1][1] < SLAM_MERGE_S * fs_hz:
            groups[-1].append(core)
        else:
            groups.append([core])
    spans = []
    for group in groups:
        s0, e0 = max(group, key=lambda c: float(standing_g[c[0] : c[1]].max()))
        reach = max(int(np.ceil(SLAM_REACH_S * fs_hz)), e0 - s0)
        s, e = s0, e0
        while s > max(s0 - reach, 0) and standing_g[s - 1] > SLAM_FLOOR_G:
            s -= 1
        while e < min(e0 + reach, standing_g.size) and standing_g[e] > SLAM_FLOOR_G:
            e += 1
        if e - s <= SLAM_MAX_S * fs_hz:
            spans.append((s, e))
    return spans


def _settled(spans: list[tuple[int, int]], off_g: np.ndarray, reach: int) -> list[tuple[int, int]]:
    """Each span's ends moved out to the first sample within SLAM_SETTLE_G of the wave (at most `reach`
    out; else the nearest there): a straight line from or to a lobe of hull ringing would shift the
    wave across the whole span."""

    def first_near(candidates: np.ndarray) -> int:
        near = np.flatnonzero(off_g[candidates] <= SLAM_SETTLE_G)
        return int(candidates[near[0]] if near.size else candidates[np.argmin(off_g[candidates])])

    out = []
    for s, e in spans:
        a = first_near(np.arange(max(s - 1, 0), max(s - 1 - reach, 0) - 1, -1))
        b = first_near(np.arange(min(e, off_g.size - 1), min(e + reach, off_g.size - 1) + 1))
        out.append((a + 1, b))
    return out


def _cut(x: np.ndarray, spans: list[tuple[int, int]], ends: np.ndarray | None = None) -> np.ndarray:
    """x drawn straight across each span, from the sample before it to the sample after, at the values
    `ends` has there (x's own by default)."""
    ends = x if ends is None else ends
    y = x.copy()
    for s, e in spans:
        a, b = max(s - 1, 0), min(e, x.size - 1)
        y[a : b + 1] = np.linspace(ends[a], ends[b], b - a + 1)
    return y


def _peak(x: np.ndarray, i: int) -> float:
    """The crest through the sample i and its neighbours (a parabola): a short pulse's top falls
    between samples."""
    if i == 0 or i == x.size - 1:
        return float(x[i])
    lo, mid, hi = x[i - 1], x[i], x[i + 1]
    curvature = lo - 2.0 * mid + hi
    return float(mid) if curvature >= 0 else float(mid - 0.125 * (hi - lo) ** 2 / curvature)


def wave_and_slams(a_v: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Slams]:
    """The light, wave, troughs and extremes signals and the slams of a vertical acceleration a_v [G]."""
    sos = signal.butter(4, min(WAVE_CUTOFF_HZ, 0.4 * fs_hz), fs=fs_hz, output="sos")
    find = _gaussian(a_v, FIND_SIGMA_S, fs_hz)
    spans: list[tuple[int, int]] = []
    # Each pass finds the slams above the wave of the previous one, which has fewer slams in it.
    for _ in range(SLAM_PASSES):
        previous = signal.sosfiltfilt(sos, _cut(find, spans))
        spans = _slam_spans(find - previous, fs_hz)
    light = _gaussian(a_v, PEAK_SIGMA_S, fs_hz)
    off = light - previous
    np.abs(off, out=off)
    spans = _settled(spans, off, int(np.ceil(SLAM_REACH_S * fs_hz)))
    del off
    # The line runs between the previous pass's wave values: the light signal's own there may be on a
    # lobe of hull ringing, which would shift the wave across the whole span.
    cut = _cut(light, spans, previous)
    del previous
    wave = signal.sosfiltfilt(sos, cut)
    extremes = signal.sosfiltfilt(signal.butter(4, min(EXTREME_CUTOFF_HZ, 0.4 * fs_hz), fs=fs_hz, output="sos"), cut)
    del cut
    # Troughs: the smooth signal's (`extremes` before the slams go in) where it keeps within
    # TROUGH_TOLERANCE_G of the wave; elsewhere (hull ringing) the higher of the two. Before a slam
    # strikes, the motion is the wave's own: there both are the straight line drawn across the slam, and
    # the find signal (no ringing, little vibration) is used.
    apart = extremes - wave
    np.abs(apart, out=apart)
    near = apart <= TROUGH_TOLERANCE_G
    del apart
    troughs = np.maximum(wave, extremes)
    np.copyto(troughs, extremes, where=near)
    del near
    where = []
    for s, e in spans:
        extremes[s:e] = light[s:e]
        i = s + int(np.argmax(light[s:e]))
        troughs[s:i] = find[s:i]
        where.append(i)
    slams = Slams(
        np.asarray([s for s, _ in spans], dtype=np.int64),
        np.asarray([e for _, e in spans], dtype=np.int64),
        np.asarray(where, dtype=np.int64),
        np.asarray([_peak(light, i) for i in where], dtype=float),
    )
    return light, wave, troughs, extremes, slams


def vertical(t_s: np.ndarray, accel_g: np.ndarray, fs_hz: float) -> Vertical:
    t, accel = resample_uniform(t_s, accel_g, fs_hz)
    gravity_sos = signal.butter(2, GRAVITY_CUTOFF_HZ, fs=fs_hz, output="sos")
    # A long even extension: the filter settles (time constant ≈ 3 s) before it reaches the data,
    # instead of starting from the first sample, waves and all.
    pad = min(accel.shape[0] - 1, int(3.0 / GRAVITY_CUTOFF_HZ * fs_hz))
    # Axis by axis, and in place below: a filter over all three axes at once holds several (n, 3)
    # temporaries, the largest share of an upload's memory (recordings/worker.LIMITS).
    direction = np.empty_like(accel)
    for j in range(accel.shape[1]):
        direction[:, j] = signal.sosfiltfilt(gravity_sos, accel[:, j], padtype="even", padlen=pad)
    norm = np.sqrt(np.einsum("ij,ij->i", direction, direction))
    direction /= norm[:, None]
    # The direction comes from the low-pass, the magnitude is the recording's median: the local
    # low-pass also holds the few hundredths of a G that the waves leave in a 20 s window, along the
    # vertical — harmless to the direction, but not to the level of every peak.
    magnitude = float(np.median(norm))
    del norm
    a_v = np.einsum("ij,ij->i", accel, direction)
    del accel
    a_v /= magnitude
    a_v -= 1.0
    # What is left of slow offsets (a phone's per-axis bias projected differently as it turns).
    drift_sos = signal.butter(2, DRIFT_CUTOFF_HZ, fs=fs_hz, output="sos")
    drift_pad = min(a_v.size - 1, int(3.0 / DRIFT_CUTOFF_HZ * fs_hz))
    a_v -= signal.sosfiltfilt(drift_sos, a_v, padtype="even", padlen=drift_pad)
    mean_direction = np.array([np.median(direction[:, j]) for j in range(direction.shape[1])])
    mean_direction /= np.linalg.norm(mean_direction)
    cosine = direction @ mean_direction
    del direction
    change = float(np.degrees(np.arccos(np.clip(cosine.min(), -1.0, 1.0))))
    del cosine
    light, wave, troughs, extremes, slams = wave_and_slams(a_v, fs_hz)
    heavy = moving_average(wave, round(CROSSING_WINDOW_S * fs_hz))
    return Vertical(
        fs_hz,
        t,
        wave,
        light,
        troughs,
        extremes,
        heavy,
        slams,
        magnitude,
        change,
        min(WAVE_CUTOFF_HZ, 0.4 * fs_hz),
        min(EXTREME_CUTOFF_HZ, 0.4 * fs_hz),
    )


def filters_description(v: Vertical) -> dict:
    return {
        "gravity": f"zero-phase Butterworth low-pass, order 2, {GRAVITY_CUTOFF_HZ:g} Hz, of each axis: the gravity "
        "direction tracked through slow orientation changes",
        "extremes": f"slams (pulses more than {SLAM_MIN_G:g} G above the waves) from a Gaussian smoothing of σ "
        f"{PEAK_SIGMA_S * 1000:g} ms (no ringing, no undershoot), then cut out; the rest through a zero-phase "
        f"Butterworth low-pass, order 4, {v.extreme_cutoff_hz:g} Hz (removes 30–60 Hz engine vibration), its "
        f"troughs held to within {TROUGH_TOLERANCE_G:g} G of the wave signal ({v.wave_cutoff_hz:g} Hz: removes "
        "hull ringing)",
        "crossings": f"centred {CROSSING_WINDOW_S * 1000:g} ms moving average of the wave signal (the report's "
        "heavier smoothing)",
        "resampled_hz": round(v.fs_hz, 3),
    }
