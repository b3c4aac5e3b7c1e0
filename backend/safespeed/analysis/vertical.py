"""From the phone's three axes to the seat's vertical acceleration, and the report's two smoothings.

Gravity: a phone taped under a seat lies in any orientation and may be turned during the crossing.
The specific force averaged over tens of seconds is gravity (the craft's vertical acceleration averages
to zero), so a zero-phase low-pass of each axis at GRAVITY_CUTOFF_HZ tracks the gravity vector through
slow orientation changes. The vertical is the projection on its direction, in units of its median
magnitude (which also takes out the sensor's scale error), minus 1, less what drifts slower than
DRIFT_CUTOFF_HZ: positive up, in G.

Smoothing (JCI 2014 §4.2: extremes from lightly smoothed data — a 2-point moving average, 40 ms at
50 Hz — and the zero crossings that delimit each cycle from heavier smoothing — a 10-point moving
average, 200 ms):
- extremes: a zero-phase 4th-order Butterworth low-pass at 15 Hz (8th order after filtfilt). A 40 ms
  moving average keeps 30–60 Hz engine vibration at up to −13 dB, which would add straight to every
  peak; the Butterworth takes it down by ≥ 48 dB from 30 Hz while leaving the slam pulses, whose shortest
  full-scale width is about 120 ms (§4.2), within 1 % of their height. Defined in Hz, not in samples, so
  50, 100 and 200 Hz recordings give the same extremes.
- crossings: the report's 200 ms moving average of that signal, defined in time for the same reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

GRAVITY_CUTOFF_HZ = 0.05
DRIFT_CUTOFF_HZ = 0.01
EXTREME_CUTOFF_HZ = 15.0
CROSSING_WINDOW_S = 0.2


@dataclass(frozen=True)
class Vertical:
    fs_hz: float
    t_s: np.ndarray
    extremes_g: np.ndarray
    """the vertical acceleration lightly smoothed: the extremes are read from this [G, up positive]"""
    crossings_g: np.ndarray
    """the heavier-smoothed signal whose zero crossings delimit the cycles"""
    gravity_magnitude_g: float
    """the median measured gravity in the file's unit converted to G (sensor scale check)"""
    orientation_change_deg: float
    """the largest angle the gravity direction moved from its median during the recording"""
    extreme_cutoff_hz: float


def resample_uniform(t_s: np.ndarray, values: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Phone sensors time-stamp with jitter: linear interpolation onto an even grid at the median rate."""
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
    idx = np.arange(x.size)
    lo = np.maximum(idx - half_lo, 0)
    hi = np.minimum(idx + half_hi, x.size)
    return (csum[hi] - csum[lo]) / (hi - lo)


def vertical(t_s: np.ndarray, accel_g: np.ndarray, fs_hz: float, gravity_included: bool = True) -> Vertical:
    t, accel = resample_uniform(t_s, accel_g, fs_hz)
    gravity_sos = signal.butter(2, GRAVITY_CUTOFF_HZ, fs=fs_hz, output="sos")
    # A long even extension: the filter settles (time constant ≈ 3 s) before it reaches the data,
    # instead of starting from the first sample, waves and all.
    pad = min(accel.shape[0] - 1, int(3.0 / GRAVITY_CUTOFF_HZ * fs_hz))
    gravity = signal.sosfiltfilt(gravity_sos, accel, axis=0, padtype="even", padlen=pad)
    if not gravity_included:  # a generic vertical already without gravity: only its slow drift goes
        a_v = accel[:, 0] - gravity[:, 0]
        magnitude, change = float("nan"), 0.0
    else:
        norm = np.linalg.norm(gravity, axis=1)
        direction = gravity / norm[:, None]
        # The direction comes from the low-pass, the magnitude is the recording's median: the local
        # low-pass also holds the few hundredths of a G that the waves leave in a 20 s window, along the
        # vertical — harmless to the direction, but not to the level of every peak.
        magnitude = float(np.median(norm))
        a_v = np.einsum("ij,ij->i", accel, direction) / magnitude - 1.0
        # What is left of slow offsets (a phone's per-axis bias projected differently as it turns).
        drift_sos = signal.butter(2, DRIFT_CUTOFF_HZ, fs=fs_hz, output="sos")
        drift_pad = min(a_v.size - 1, int(3.0 / DRIFT_CUTOFF_HZ * fs_hz))
        a_v = a_v - signal.sosfiltfilt(drift_sos, a_v, padtype="even", padlen=drift_pad)
        mean_direction = np.median(direction, axis=0)
        mean_direction /= np.linalg.norm(mean_direction)
        change = float(np.degrees(np.arccos(np.clip(direction @ mean_direction, -1.0, 1.0)).max()))
    cutoff = min(EXTREME_CUTOFF_HZ, 0.4 * fs_hz)
    light = signal.sosfiltfilt(signal.butter(4, cutoff, fs=fs_hz, output="sos"), a_v)
    heavy = moving_average(light, round(CROSSING_WINDOW_S * fs_hz))
    return Vertical(fs_hz, t, light, heavy, magnitude, change, cutoff)


def filters_description(v: Vertical) -> dict:
    return {
        "gravity": f"zero-phase Butterworth low-pass, order 2, {GRAVITY_CUTOFF_HZ:g} Hz, of each axis: the gravity "
        "direction tracked through slow orientation changes",
        "extremes": f"zero-phase Butterworth low-pass, order 4, {v.extreme_cutoff_hz:g} Hz (removes 30–60 Hz engine "
        "vibration; the report's light smoothing)",
        "crossings": f"centred {CROSSING_WINDOW_S * 1000:g} ms moving average (the report's heavier smoothing)",
        "resampled_hz": round(v.fs_hz, 3),
    }
