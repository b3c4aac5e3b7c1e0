"""Limit speed and limit wave height (docs/method.md, "Limits"): where the criterion is first reached.

Exact mode brackets the first crossing on a scan and refines it to machine precision, vectorised over
all cells at once (a scalar brentq per cell would cost ~30× more in Python overhead). JCI-2014 mode
reproduces the published charts: a 5-kn grid with linear interpolation and the raw polynomials.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .criteria import Criterion
from .errors import InvalidInput, require
from .forward import SpeedRange, require_unbroken_sea, validate_station
from .hull import Hull, Hulls, hull_shape, index_hull
from .peaks import Peaks
from .roots import first_crossing_bracket, pick_last, refine_root

Mode = Literal["exact", "jci2014"]
MODES: tuple[str, ...] = ("exact", "jci2014")

SPEED_SCAN_STEP_KN = 1.0
HS_SCAN_STEP_M = 0.1
HS_SEARCH_MAX_M = 5.0
JCI_GRID_STEP_KN = 5.0
# Relative to the speed (≈ 2e-8 kn at 20 kn): the criterion is met to ~1e-9 G, and the batch path needs
# far fewer iterations than at 1e-12, where some cells fall back to bisection.
SPEED_REL_TOLERANCE = 1e-9
SCREEN_SCAN_STEPS = 48  # ≤ 1 kn up to 48 kn service speed


def speed_range_for(mode: Mode) -> SpeedRange:
    return "raw" if mode == "jci2014" else "extended"


@dataclass(frozen=True, slots=True)
class SpeedLimits:
    speed_kn: np.ndarray
    """Lowest speed reaching the criterion, NaN where none up to the service speed."""
    bracket_top_kn: np.ndarray
    """Highest speed evaluated to find it (for the Fn > 1.36 flag)."""


@contextmanager
def _speed_named(parameter: str):
    """The forward method names `speed_kn`; here the speeds searched are bounded by `parameter`."""
    try:
        yield
    except InvalidInput as exc:
        if exc.parameter != "speed_kn":
            raise
        raise InvalidInput(parameter, exc.value, exc.allowed) from None


def limit_speed(
    hull: Hull | Hulls,
    ss: np.ndarray | float,
    hs_m: np.ndarray | float,
    service_speed_kn: np.ndarray | float,
    *,
    criterion: Criterion = Criterion(),
    t1_s: np.ndarray | float | None = None,
    mitigation: bool = True,
    mode: Mode = "exact",
    search_from_kn: np.ndarray | float = 0.0,
    rel_tolerance: float | None = SPEED_REL_TOLERANCE,
) -> SpeedLimits:
    """Limit speed per (ss, H), broadcast over both (and over the hulls and service speeds when those
    are arrays); tied sea unless t1_s is given. The search runs from search_from_kn (default 0) up to
    the service speed; a criterion already reached at its start gives search_from_kn. rel_tolerance None
    screens: the scan's bracket interpolated linearly, not refined (a chart choosing where in a band to
    solve exactly)."""
    with _speed_named("service_speed_kn"):
        return _limit_speed(
            hull, ss, hs_m, service_speed_kn, criterion, t1_s, mitigation, mode, search_from_kn, rel_tolerance
        )


def _limit_speed(
    hull, ss, hs_m, service_speed_kn, criterion, t1_s, mitigation, mode, search_from_kn, rel_tolerance
) -> SpeedLimits:
    ss_a = validate_station(ss)
    hs = require("hs_m", hs_m, gt=0.0)
    service = require("service_speed_kn", service_speed_kn, gt=0.0)
    t1 = None if t1_s is None else require("t1_s", t1_s, gt=0.0)
    if t1 is not None:
        require_unbroken_sea(hs, t1)
    # Inputs keep their own shapes and broadcast only in the arithmetic: a fleet laid out as
    # (vessel, row, band) evaluates the speed polynomials once per vessel, not once per cell.
    shape = np.broadcast_shapes(ss_a.shape, hs.shape, service.shape, hull_shape(hull), () if t1 is None else t1.shape)
    speed_range = speed_range_for(mode)

    # The scans add a last axis (the speeds) to every cell; the refinements evaluate the cells themselves.
    on_grid = Peaks(index_hull(hull, (..., None)), criterion, mitigation, speed_range)
    grid_ratios = on_grid.ratios(ss_a[..., None])
    grid_sea = on_grid.sea(hs[..., None], None if t1 is None else t1[..., None])

    def peak(speeds: np.ndarray) -> np.ndarray:
        return on_grid.peak(on_grid.speed(speeds), grid_sea, grid_ratios)

    start = require("search_from_kn", search_from_kn, ge=0.0)
    if np.any(start >= service):
        raise InvalidInput("search_from_kn", float(np.max(start)), "below the service speed")
    if mode == "jci2014" and np.any(start > 0.0):
        raise InvalidInput("search_from_kn", float(np.max(start)), "0 in JCI-2014 mode (its grid starts at 0 kn)")
    pick = pick_last
    if mode == "jci2014":
        top = np.ceil(service / JCI_GRID_STEP_KN) * JCI_GRID_STEP_KN  # first grid speed at or past service
        grid = np.arange(0.0, float(np.max(top)) + 1e-9, JCI_GRID_STEP_KN)
        values = np.where(grid <= top[..., None] + 1e-9, peak(grid), -np.inf)
        idx, found = first_crossing_bracket(values, criterion.threshold_g)
        prev = np.maximum(idx - 1, 0)
        v0, v1 = pick(values, prev), pick(values, idx)
        with np.errstate(divide="ignore", invalid="ignore"):
            crossing = grid[prev] + (criterion.threshold_g - v0) / (v1 - v0) * JCI_GRID_STEP_KN
        speed = np.where(idx == 0, 0.0, crossing)
        speed = np.where(found & (speed <= service), speed, np.nan)
        return SpeedLimits(speed, np.where(found, grid[idx], np.broadcast_to(service, shape)))

    steps = max(int(np.ceil(float(np.max(service - start)) / SPEED_SCAN_STEP_KN)), 1)
    if rel_tolerance is None:
        # Screening: a fixed grid per cell, so that a vessel screens alike alone and in a fleet's batch.
        steps = SCREEN_SCAN_STEPS
    grid = start[..., None] + (service - start)[..., None] * np.linspace(0.0, 1.0, steps + 1)
    values = peak(grid)
    grid = np.broadcast_to(grid, values.shape)
    idx, found = first_crossing_bracket(values, criterion.threshold_g)
    prev = np.maximum(idx - 1, 0)
    f_low = pick(values, prev) - criterion.threshold_g
    f_high = pick(values, idx) - criterion.threshold_g

    if rel_tolerance is None:
        low, high = pick(grid, prev), pick(grid, idx)
        with np.errstate(divide="ignore", invalid="ignore"):
            refined = low - f_low * (high - low) / (f_high - f_low)
    else:
        on_cells = Peaks(hull, criterion, mitigation, speed_range)
        cell_ratios = on_cells.ratios(ss_a)
        cell_sea = on_cells.sea(hs, t1)

        def excess(speeds: np.ndarray) -> np.ndarray:
            return on_cells.peak(on_cells.speed(speeds), cell_sea, cell_ratios) - criterion.threshold_g

        refined = refine_root(
            excess,
            pick(grid, prev),
            pick(grid, idx),
            np.minimum(f_low, -0.0),
            f_high,
            found & (idx > 0),
            x_tol=rel_tolerance,
        )
    speed = np.where(found, np.where(idx == 0, np.broadcast_to(start, shape), refined), np.nan)
    return SpeedLimits(speed, np.where(found, speed, np.broadcast_to(service, shape)))


def limit_wave_height(
    hull: Hull | Hulls,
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
    speed_range = speed_range_for(mode)
    grid = np.arange(HS_SCAN_STEP_M, max_hs_m + 1e-9, HS_SCAN_STEP_M)
    on_grid = Peaks(index_hull(hull, (..., None)), criterion, mitigation, speed_range)
    values = on_grid.peak(on_grid.speed(speed[..., None]), on_grid.sea(grid, None), on_grid.ratios(ss_a[..., None]))
    idx, found = first_crossing_bracket(values, criterion.threshold_g)  # type: ignore[arg-type]  # a built criterion has its threshold
    prev = np.maximum(idx - 1, 0)
    low = np.where(idx == 0, 0.0, grid[prev])
    f_low = np.where(
        idx == 0,
        -criterion.threshold_g,  # type: ignore[operator]  # a built criterion has its threshold
        pick_last(values, prev) - criterion.threshold_g,
    )
    f_high = pick_last(values, idx) - criterion.threshold_g

    on_cells = Peaks(hull, criterion, mitigation, speed_range)
    cell_speed, cell_ratios = on_cells.speed(speed), on_cells.ratios(ss_a)

    def excess(hs: np.ndarray) -> np.ndarray:
        # H = 0 is a calm sea (no acceleration); the forward method itself needs H > 0.
        safe = np.maximum(hs, 1e-12)
        return on_cells.peak(cell_speed, on_cells.sea(safe, None), cell_ratios) - criterion.threshold_g

    return np.where(found, refine_root(excess, low, grid[idx], f_low, f_high, found), np.nan)
