"""A batch of charts in a few array passes (docs/method.md, "The chart"): the band worst case's samples,
its candidates' exact limit speeds and the limit-wave table, over vessels × rows × bands × samples ×
speeds at once.

The procedure is inverse.py's (limit_speed, limit_wave_height) and chart.py's band worst case, step for
step: the same grids, brackets and tolerances. What differs is where the work goes. Inputs are already
validated (ChartRequest), the scans broadcast the vessel's speed polynomials over its cells, and the
root refinements of the limit speeds (in speed) and of the limit-wave table (in wave height) run as one
set of Illinois iterations: every iteration is one evaluation of the forward method for all of them.
"""

from __future__ import annotations

import numpy as np

from .criteria import Criterion
from .hull import Hulls
from .inverse import (
    HS_SCAN_STEP_M,
    HS_SEARCH_MAX_M,
    SCREEN_SCAN_STEPS,
    SPEED_REL_TOLERANCE,
    SPEED_SCAN_STEP_KN,
    Mode,
    _speed_named,
    speed_range_for,
)
from .peaks import Peaks
from .roots import X_TOLERANCE, first_crossing_bracket, pick_last, refine_root

_SCREEN_FRACTIONS = np.linspace(0.0, 1.0, SCREEN_SCAN_STEPS + 1)
_HS_GRID = np.arange(HS_SCAN_STEP_M, HS_SEARCH_MAX_M + 1e-9, HS_SCAN_STEP_M)
_CALM_SEA_M = 1e-12  # H = 0 is a calm sea; the forward method itself needs H > 0


class _Bracket:
    """The first crossing of the threshold on a scan (last axis) and the bracket around it."""

    def __init__(self, values: np.ndarray, threshold: float) -> None:
        self.idx, self.found = first_crossing_bracket(values, threshold)
        self.prev = np.maximum(self.idx - 1, 0)
        n = values.shape[-1]
        base = np.arange(0, values.size, n).reshape(self.idx.shape)
        flat = values.reshape(-1)
        self.f_low = flat[base + self.prev] - threshold
        self.f_high = flat[base + self.idx] - threshold


def _with_previous_edge(a: np.ndarray, first: float) -> np.ndarray:
    """Prepends to each band's samples the band before's last one (`first` for the first band)."""
    previous = np.concatenate([np.full(a.shape[:-2] + (1, 1), first), a[..., :-1, -1:]], axis=-2)
    return np.concatenate([previous, a], axis=-1)


def _candidates(speed: np.ndarray, heights: np.ndarray) -> np.ndarray:
    """Where in each band to solve exactly: the lowest sample (with the previous edge) and the vertex of
    the parabola through it and its neighbours (chart.py's rule R1; the two candidates on a last axis)."""
    rank = _with_previous_edge(np.where(np.isnan(speed), np.inf, speed), np.inf)
    heights = _with_previous_edge(np.broadcast_to(heights, speed.shape), 0.0)
    k = np.argmin(rank, axis=-1)
    last = rank.shape[-1] - 1
    # Every pick is from arrays of one shape: one flat offset per cell, then plain indexing.
    base = np.arange(0, rank.size, last + 1).reshape(k.shape)
    flat_rank, flat_heights = rank.reshape(-1), heights.reshape(-1)
    at_k = base + k
    best_h = flat_heights[at_k]
    c = base + np.clip(k, 1, last - 1)
    h0, h1, h2 = flat_heights[c - 1], flat_heights[c], flat_heights[c + 1]
    u0, u1, u2 = flat_rank[c - 1], flat_rank[c], flat_rank[c + 1]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        num = (h1 - h0) ** 2 * (u1 - u2) - (h1 - h2) ** 2 * (u1 - u0)
        den = (h1 - h0) * (u1 - u2) - (h1 - h2) * (u1 - u0)
        vertex = h1 - 0.5 * num / den
    low, high = flat_heights[np.maximum(at_k - 1, base)], flat_heights[np.minimum(at_k + 1, base + last)]
    usable = np.isfinite(u0 + u1 + u2 + vertex) & (den != 0) & (low > 0)
    vertex = np.where(usable, np.clip(vertex, low, high), h1)
    return np.stack([np.where(best_h > 0, best_h, h1), vertex], axis=-1)


def _flat(a: np.ndarray | float, shape: tuple[int, ...]) -> np.ndarray:
    return np.broadcast_to(np.asarray(a, dtype=float), shape).reshape(-1)


def solve_band_worst(
    hulls: Hulls,
    ss: np.ndarray,
    samples: np.ndarray,
    service: np.ndarray,
    start: np.ndarray | float,
    t1: np.ndarray | None,
    *,
    criterion: Criterion,
    mitigation: bool,
    mode: Mode,
    table_ss: np.ndarray | None = None,
    table_speeds: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
    """Band worst case of vessels (V, 1, 1) × rows ss (V, R, 1) × bands, sampled at `samples` (V, ·, B, S);
    service, start (V, 1, 1) or scalars; t1 (V, 1, B) or None (tied sea). Returns the lowest limit speed
    per cell (NaN for none), its bracket top and its wave height, and (given table_ss (1, 1, J) and
    table_speeds (1, I, 1)) the limit-wave tables (V, I, J)."""
    threshold: float = criterion.threshold_g  # type: ignore[assignment]  # a built criterion has its threshold
    speed_range = speed_range_for(mode)
    cell = (..., None)
    start_a = np.asarray(start, dtype=float)
    start_c = start_a[cell] if start_a.ndim else start_a
    t1_c = None if t1 is None else t1[cell]
    span = service - start_a

    # Screening (limit_speed with rel_tolerance None): a fixed grid per cell, the bracket interpolated.
    hull_c = hulls[cell]
    on_grid = Peaks(hull_c[cell], criterion, mitigation, speed_range)
    screen_speeds = start_c[..., None] + (span[cell])[..., None] * _SCREEN_FRACTIONS
    with _speed_named("service_speed_kn"):
        values = on_grid.peak(
            on_grid.speed(screen_speeds),
            on_grid.sea(samples[..., None], None if t1_c is None else t1_c[..., None]),
            on_grid.ratios(ss[cell][..., None]),
        )
    scan = _Bracket(values, threshold)
    low = start_c + span[cell] * _SCREEN_FRACTIONS[scan.prev]
    high = start_c + span[cell] * _SCREEN_FRACTIONS[scan.idx]
    with np.errstate(divide="ignore", invalid="ignore"):
        refined = low - scan.f_low * (high - low) / (scan.f_high - scan.f_low)
    screened = np.where(scan.found, np.where(scan.idx == 0, start_c, refined), np.nan)

    # The candidates solved exactly (limit_speed with SPEED_REL_TOLERANCE): a 1-kn scan, then Illinois.
    candidates = _candidates(screened, samples)
    steps = max(int(np.ceil(float(np.max(span)) / SPEED_SCAN_STEP_KN)), 1)
    fractions = np.linspace(0.0, 1.0, steps + 1)
    exact_speeds = start_c[..., None] + (span[cell])[..., None] * fractions
    candidate_t1 = None if t1_c is None else t1_c[..., None]
    with _speed_named("service_speed_kn"):
        values = on_grid.peak(
            on_grid.speed(exact_speeds),
            on_grid.sea(candidates[..., None], candidate_t1),
            on_grid.ratios(ss[cell][..., None]),
        )
    exact = _Bracket(values, threshold)
    shape = exact.idx.shape
    exact_low = start_c + span[cell] * fractions[exact.prev]
    exact_high = start_c + span[cell] * fractions[exact.idx]
    exact_active = exact.found & (exact.idx > 0)

    # Per problem (flattened, vessel by vessel): which vessel's hull.
    n_vessels = hulls.lpp_m.size
    cell_vessel = np.repeat(np.arange(n_vessels), exact.idx.size // n_vessels)
    fields = [np.asarray(getattr(hulls, name), dtype=float).reshape(-1) for name in ("lpp_m", "beam_m", "deadrise_deg")]
    cell_hull = Hulls(*(f[cell_vessel] for f in fields))
    cell_ss = _flat(ss[cell], shape)
    cell_h = candidates.reshape(-1)
    n_cells = cell_h.size
    tables = None
    with_tables = table_ss is not None and table_speeds is not None
    t_ss = np.zeros((1, 1, 0)) if table_ss is None else table_ss
    t_speeds = np.zeros((1, 0, 1)) if table_speeds is None else table_speeds
    if with_tables:
        # The limit-wave table (limit_wave_height): a 0.1-m scan of tied seas per (vessel, speed, station).
        on_table = Peaks(hulls[cell], criterion, mitigation, speed_range)
        values = on_table.peak(
            on_table.speed(t_speeds[..., None]), on_table.sea(_HS_GRID, None), on_table.ratios(t_ss[..., None])
        )
        table = _Bracket(values, threshold)
        table_shape = table.idx.shape
        table_low = np.where(table.idx == 0, 0.0, _HS_GRID[table.prev])
        table_f_low = np.where(table.idx == 0, -threshold, table.f_low)
        table_high = _HS_GRID[table.idx]

    if t1 is None and with_tables:
        # One set of iterations for both: speed is the unknown of the cells, wave height of the table's.
        vessel = np.concatenate([cell_vessel, np.repeat(np.arange(n_vessels), table.idx.size // n_vessels)])
        points = Hulls(*(f[vessel] for f in fields))
        on_points = Peaks(points, criterion, mitigation, speed_range)
        ratios = on_points.ratios(np.concatenate([cell_ss, _flat(t_ss, table_shape)]))
        fixed_speed = np.concatenate([np.zeros(n_cells), _flat(t_speeds, table_shape)])
        fixed_h = np.concatenate([cell_h, np.zeros(fixed_speed.size - n_cells)])
        is_speed = np.arange(fixed_speed.size) < n_cells

        def excess(c: np.ndarray) -> np.ndarray:
            speeds = np.where(is_speed, c, fixed_speed)
            heights = np.where(is_speed, fixed_h, np.maximum(c, _CALM_SEA_M))
            return on_points.peak(on_points.speed(speeds), on_points.sea(heights, None), ratios) - threshold

        x_tol = np.where(is_speed, SPEED_REL_TOLERANCE, X_TOLERANCE)
        with _speed_named("service_speed_kn"):
            roots = refine_root(
                excess,
                np.concatenate([exact_low.reshape(-1), table_low.reshape(-1)]),
                np.concatenate([exact_high.reshape(-1), table_high.reshape(-1)]),
                np.concatenate([np.minimum(exact.f_low, -0.0).reshape(-1), table_f_low.reshape(-1)]),
                np.concatenate([exact.f_high.reshape(-1), table.f_high.reshape(-1)]),
                np.concatenate([exact_active.reshape(-1), table.found.reshape(-1)]),
                x_tol=x_tol,
            )
        cell_roots = roots[:n_cells].reshape(shape)
        tables = np.where(table.found, roots[n_cells:].reshape(table_shape), np.nan)
    else:
        on_cells = Peaks(cell_hull, criterion, mitigation, speed_range)
        cell_sea = on_cells.sea(cell_h, None if candidate_t1 is None else _flat(candidate_t1[..., 0], shape))
        cell_ratios = on_cells.ratios(cell_ss)

        def speed_excess(c: np.ndarray) -> np.ndarray:
            return on_cells.peak(on_cells.speed(c), cell_sea, cell_ratios) - threshold

        with _speed_named("service_speed_kn"):
            cell_roots = refine_root(
                speed_excess,
                exact_low.reshape(-1),
                exact_high.reshape(-1),
                np.minimum(exact.f_low, -0.0).reshape(-1),
                exact.f_high.reshape(-1),
                exact_active.reshape(-1),
                x_tol=SPEED_REL_TOLERANCE,
            ).reshape(shape)
        if with_tables:
            on_table_cells = Peaks(hulls, criterion, mitigation, speed_range)
            table_speed, table_ratios = on_table_cells.speed(t_speeds), on_table_cells.ratios(t_ss)

            def height_excess(h: np.ndarray) -> np.ndarray:
                sea = on_table_cells.sea(np.maximum(h, _CALM_SEA_M), None)
                return on_table_cells.peak(table_speed, sea, table_ratios) - threshold

            tables = np.where(
                table.found,
                refine_root(height_excess, table_low, table_high, table_f_low, table.f_high, table.found),
                np.nan,
            )

    speed = np.where(exact.found, np.where(exact.idx == 0, start_c, cell_roots), np.nan)
    top = np.where(exact.found, speed, service[cell])
    rank = np.where(np.isnan(speed), np.inf, speed)
    j = np.argmin(rank, axis=-1)
    best = pick_last(rank, j)
    return np.where(np.isinf(best), np.nan, best), pick_last(top, j), pick_last(candidates, j), tables
