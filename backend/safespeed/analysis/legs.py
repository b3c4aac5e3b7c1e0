"""Steady-speed legs from the speed data: the method predicts for one speed, so the statistics are
taken per stretch of the crossing at (nearly) constant speed.

The speed is put on a 1 s grid and median-filtered over SMOOTH_S (GPS speed jumps by a knot or two
from fix to fix). A leg runs while the smoothed speed stays within max(SPEED_TOLERANCE_KN, 5 %) of the
leg's running mean; stretches shorter than MIN_LEG_S (accelerating, slowing, turning) are left out."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

SMOOTH_S = 15
SPEED_TOLERANCE_KN = 1.0
SPEED_TOLERANCE_FRACTION = 0.05
MIN_LEG_S = 120.0


@dataclass(frozen=True)
class Leg:
    start_s: float
    end_s: float
    speed_kn: float | None
    speed_spread_kn: float | None
    """standard deviation of the smoothed speed over the leg"""

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


def steady_legs(speed_t_s: np.ndarray, speed_kn: np.ndarray, start_s: float, end_s: float) -> list[Leg]:
    lo, hi = max(start_s, float(speed_t_s[0])), min(end_s, float(speed_t_s[-1]))
    if hi - lo < MIN_LEG_S:
        return []
    grid = np.arange(np.ceil(lo), np.floor(hi) + 1.0)
    v = signal.medfilt(np.interp(grid, speed_t_s, speed_kn), SMOOTH_S)
    legs: list[Leg] = []
    begin, total = 0, 0.0
    for i, value in enumerate(v):
        count = i - begin
        if count:
            mean = total / count
            if abs(value - mean) > max(SPEED_TOLERANCE_KN, SPEED_TOLERANCE_FRACTION * mean):
                legs.append(_leg(grid, v, begin, i))
                begin, total = i, 0.0
        total += value
    legs.append(_leg(grid, v, begin, v.size))
    return [leg for leg in legs if leg.duration_s >= MIN_LEG_S]


def _leg(grid: np.ndarray, v: np.ndarray, begin: int, end: int) -> Leg:
    part = v[begin:end]
    return Leg(float(grid[begin]), float(grid[end - 1]), float(part.mean()), float(part.std()))
