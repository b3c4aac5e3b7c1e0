"""Limit speed and limit wave height (SPEC §6): where the criterion is first reached.

Exact mode brackets the first crossing on a scan and refines it to machine precision, vectorised over
all cells at once (a scalar brentq per cell would cost ~30× more in Python overhead). JCI-2014 mode
reproduces the published charts: a 5-kn grid with linear interpolation and the raw polynomials.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .criteria import Criterion
from .errors import require
from .forward import SpeedRange, validate_station
from .hull import Hull
from .roots import first_crossing_bracket, refine_root

Mode = Literal["exact", "jci2014"]
MODES: tuple[str, ...] = ("exact", "jci2014")

SPEED_SCAN_STEP_KN = 0.5
HS_SCAN_STEP_M = 0.05
HS_SEARCH_MAX_M = 5.0
JCI_GRID_STEP_KN = 5.0


def speed_range_for(mode: Mode) -> SpeedRange:
    return "raw" if mode == "jci2014" else "extended"


@dataclass(frozen=True, slots=True)
class SpeedLimits:
    speed_kn: np.ndarray
    """Lowest speed reaching the criterion, NaN where none up to the service speed."""
    bracket_top_kn: np.ndarray
    """Highest speed evaluated to find it (for the Fn > 1.36 flag)."""


def limit_speed(
    hull: Hull,
    ss: np.ndarray | float,
    hs_m: np.ndarray | float,
    service_speed_kn: float,
    *,
    criterion: Criterion = Criterion(),
    t1_s: np.ndarray | float | None = None,
    mitigation: bool = True,
    mode: Mode = "exact",
) -> SpeedLimits:
    """Limit speed per (ss, H), broadcast over both; tied sea unless t1_s is given."""
    ss_a = validate_station(ss)
    hs = require("hs_m", hs_m, gt=0.0)
    service = float(require("service_speed_kn", service_speed_kn, gt=0.0))
    t1 = None if t1_s is None else require("t1_s", t1_s, gt=0.0)
    shape = np.broadcast_shapes(ss_a.shape, hs.shape, () if t1 is None else t1.shape)
    ss_a, hs = np.broadcast_to(ss_a, shape), np.broadcast_to(hs, shape)
    t1 = None if t1 is None else np.broadcast_to(t1, shape)
    speed_range = speed_range_for(mode)

    def peak(speeds: np.ndarray, cell: tuple = (...,)) -> np.ndarray:
        def per_cell(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else a[cell]

        return criterion.peak_g(
            hull, per_cell(ss_a), speeds, per_cell(hs), per_cell(t1), mitigation, speed_range
        )

    grid_cell = (..., None)  # broadcast each cell against the speed grid on a new last axis
    if mode == "jci2014":
        grid = np.arange(0.0, np.ceil(service / JCI_GRID_STEP_KN) * JCI_GRID_STEP_KN + 1e-9, JCI_GRID_STEP_KN)
        values = peak(grid, grid_cell)
        idx, found = first_crossing_bracket(values, criterion.threshold_g)
        prev = np.maximum(idx - 1, 0)
        v0 = np.take_along_axis(values, prev[..., None], -1)[..., 0]
        v1 = np.take_along_axis(values, idx[..., None], -1)[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            crossing = grid[prev] + (criterion.threshold_g - v0) / (v1 - v0) * JCI_GRID_STEP_KN
        speed = np.where(idx == 0, 0.0, crossing)
        speed = np.where(found & (speed <= service), speed, np.nan)
        return SpeedLimits(speed, np.where(found, grid[idx], service))

    steps = max(int(np.ceil(service / SPEED_SCAN_STEP_KN)), 1)
    grid = np.linspace(0.0, service, steps + 1)
    values = peak(grid, grid_cell)
    idx, found = first_crossing_bracket(values, criterion.threshold_g)
    prev = np.maximum(idx - 1, 0)
    f_low = np.take_along_axis(values, prev[..., None], -1)[..., 0] - criterion.threshold_g
    f_high = np.take_along_axis(values, idx[..., None], -1)[..., 0] - criterion.threshold_g

    def excess(speeds: np.ndarray) -> np.ndarray:
        return peak(speeds) - criterion.threshold_g

    refined = refine_root(excess, grid[prev], grid[idx], np.minimum(f_low, -0.0), f_high, found & (idx > 0))
    speed = np.where(found, np.where(idx == 0, 0.0, refined), np.nan)
    return SpeedLimits(speed, np.where(found, speed, service))


def limit_wave_height(
    hull: Hull,
    ss: np.ndarray | float,
    speed_kn: np.ndarray | float,
    *,
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    mode: Mode = "exact",
    max_hs_m: float = HS_SEARCH_MAX_M,
) -> np.ndarray:
    """Lowest tied-sea H1/3 [m] reaching the criterion per (ss, U), NaN where none up to max_hs_m."""
    ss_a = validate_station(ss)
    speed = require("speed_kn", speed_kn, ge=0.0)
    shape = np.broadcast_shapes(ss_a.shape, speed.shape)
    ss_a, speed = np.broadcast_to(ss_a, shape), np.broadcast_to(speed, shape)
    speed_range = speed_range_for(mode)
    grid = np.arange(HS_SCAN_STEP_M, max_hs_m + 1e-9, HS_SCAN_STEP_M)
    values = criterion.peak_g(hull, ss_a[..., None], speed[..., None], grid, None, mitigation, speed_range)
    idx, found = first_crossing_bracket(values, criterion.threshold_g)
    prev = np.maximum(idx - 1, 0)
    low = np.where(idx == 0, 0.0, grid[prev])
    f_low = np.where(
        idx == 0, -criterion.threshold_g, np.take_along_axis(values, prev[..., None], -1)[..., 0] - criterion.threshold_g
    )
    f_high = np.take_along_axis(values, idx[..., None], -1)[..., 0] - criterion.threshold_g

    def excess(hs: np.ndarray) -> np.ndarray:
        # H = 0 is a calm sea (no acceleration); the forward method itself needs H > 0.
        safe = np.maximum(hs, 1e-12)
        return criterion.peak_g(hull, ss_a, speed, safe, None, mitigation, speed_range) - criterion.threshold_g

    return np.where(found, refine_root(excess, low, grid[idx], f_low, f_high, found), np.nan)
