"""The bridge chart (docs/method.md, "The chart"): seat rows × wave bands → service / limit speed / below minimum.

A pure layer on the inverse problems; `Chart.as_dict()` is the JSON the CLI and the API return.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from safespeed.engine_identity import ENGINE_VERSION

from .constants import (
    DOWN_MAX1000_PER_MEAN,
    FN_DATA_MAX,
    G_MPS2,
    IMPACT_MITIGATION_FACTOR,
    KN_TO_MPS,
    TIED_SEA_T1_PER_SQRT_H,
    WAVELENGTH_PER_T1_SQ,
)
from .criteria import Criterion
from .envelope import LIMITS, hull_flags, steep_sea
from .errors import InvalidInput, require
from .exposure import encounter_frequency_rad_s
from .forward import mean_amplitude_g, require_unbroken_sea, tied_sea_period_s
from .hull import Hull, Hulls
from .impact import MODEL_RANGE_FLAG, seat_impacts
from .inverse import MODES, SPEED_REL_TOLERANCE, Mode, limit_speed, limit_wave_height

DEFAULT_BANDS_M: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0)
DEFAULT_MIN_SPEED_KN = 5.0
SECOND_TABLE_SS: tuple[float, ...] = (8.0, 7.0, 6.0, 5.0)
SECOND_TABLE_SPEEDS_KN: tuple[float, ...] = (10.0, 15.0, 20.0, 25.0)
LIMIT_HS_FLAG_ABOVE_M = 3.0

Status = Literal["service", "limit", "below_min"]
COLOR: dict[str, str] = {"service": "green", "limit": "orange", "below_min": "yellow"}
OverTopBand = Literal["suspend", "min_speed"]
YellowRule = Literal["close", "min_speed"]
YELLOW_RULES: tuple[YellowRule, ...] = ("close", "min_speed")
"""What a yellow (below_min) cell means, one rule per organisation: close, the row is closed (no passenger
sits there; the default, the protective one); min_speed, the row is sailed at the minimum speed or less
(JCI's own sheet: 黄：10ノット以下で航行すべき範囲)."""
DEFAULT_YELLOW_RULE: YellowRule = "close"


def shown_speed_kn(speed_kn: float, mode: Mode) -> float:
    """A limit speed as every output prints it, to 0.1 kn. Exact mode rounds down: a limit shown above
    itself would let the master sail faster than the method allows. JCI-2014 mode rounds to the nearest,
    as the publication prints."""
    if mode == "jci2014":
        return round(speed_kn, 1)
    # The margin keeps a limit that is a whole digit in binary (14.3 as 14.299999999999999) at that digit.
    return math.floor(speed_kn * 10.0 + 1e-9) / 10.0


@dataclass(frozen=True, slots=True)
class SeatRow:
    ss: float
    label: str = ""


@dataclass(frozen=True, slots=True)
class ServiceSpeedImpact:
    """What happens to a passenger in this row who stays at the service speed in this band
    (docs/method.md, "Voyage exposure and seat impact"; a regular-wave estimate): the seat's downward
    1/1000 maximum as amplitude, head-sea encounter frequency of the band's mean period."""

    accel_g: float
    lift_off: bool
    impact_velocity_mps: float | None
    """None without lift-off, and beyond the model's range (flag impact_model_range)."""
    max_separation_m: float | None
    risk: str
    flags: list[str] = field(default_factory=list)
    """Every envelope flag of what this used (hull, the band's sea, the service speed), and the model's range."""

    def as_dict(self) -> dict:
        return {
            "accel_g": self.accel_g,
            "lift_off": self.lift_off,
            "impact_velocity_mps": self.impact_velocity_mps,
            "max_separation_m": self.max_separation_m,
            "risk": self.risk,
            "flags": self.flags,
        }


@dataclass(frozen=True, slots=True)
class Cell:
    band_m: float
    status: Status
    speed_kn: float | None
    """Exact limit speed (capped); None for "service"."""
    flags: list[str]
    impact: ServiceSpeedImpact | None = None
    """None when the chart was built without seat impact."""
    encounters: float | None = None
    """With a route criterion: waves met on the route at the cell's speed (or the service speed)."""
    worst_hs_m: float | None = None
    """The wave height in the band at which the cell's limit is reached (exact mode: the band's worst)."""

    def as_dict(self, mode: Mode) -> dict:
        return {
            "band_m": self.band_m,
            "worst_hs_m": self.worst_hs_m,
            "status": self.status,
            "speed_kn": None if self.speed_kn is None else shown_speed_kn(self.speed_kn, mode),
            "speed_exact_kn": self.speed_kn,
            "color": COLOR[self.status],
            "flags": self.flags,
            "impact": None if self.impact is None else self.impact.as_dict(),
            "encounters": self.encounters,
        }


@dataclass(frozen=True, slots=True)
class Row:
    seat: SeatRow
    cells: list[Cell]

    def as_dict(self, mode: Mode) -> dict:
        return {"label": self.seat.label, "ss": self.seat.ss, "cells": [c.as_dict(mode) for c in self.cells]}


@dataclass(frozen=True, slots=True)
class LimitWaveTable:
    speeds_kn: list[float]
    ss: list[float]
    limit_hs_m: list[list[float | None]]
    """Row per speed, column per station; None where no root up to the search maximum."""
    flags: list[list[list[str]]]

    def as_dict(self) -> dict:
        return {"speeds_kn": self.speeds_kn, "ss": self.ss, "limit_hs_m": self.limit_hs_m, "flags": self.flags}


@dataclass(frozen=True, slots=True)
class Chart:
    hull: Hull
    service_speed_kn: float
    min_speed_kn: float
    bands_m: list[float]
    mode: Mode
    criterion: Criterion
    mitigation: bool
    over_top_band: OverTopBand
    rows: list[Row]
    limit_wave: LimitWaveTable
    flags: list[str] = field(default_factory=list)
    band_rule: str = "band_worst"
    """band_worst: the lowest limit over each band (exact mode); upper_edge: at the band's edge (JCI 2014)."""

    def as_dict(self) -> dict:
        return {
            "engine_version": ENGINE_VERSION,
            "mode": self.mode,
            "band_rule": self.band_rule,
            "criterion": self.criterion.as_dict(),
            "mitigation": self.mitigation,
            "hull": {
                "lpp_m": self.hull.lpp_m,
                "beam_m": self.hull.beam_m,
                "deadrise_deg": self.hull.deadrise_deg,
                "lpp_over_b": self.hull.lpp_over_b,
            },
            "service_speed_kn": self.service_speed_kn,
            "min_speed_kn": self.min_speed_kn,
            "bands_m": self.bands_m,
            "over_top_band": {
                "above_m": self.bands_m[-1],
                "status": "below_min",
                "color": COLOR["below_min"],
                "advice": self.over_top_band,
            },
            "rows": [r.as_dict(self.mode) for r in self.rows],
            "limit_wave": self.limit_wave.as_dict(),
            "flags": self.flags,
        }


# Plain floats, not numpy scalars: these run once per chart cell, tens of thousands of times in a batch.
_FN_PER_KN_ROOT_M = KN_TO_MPS / math.sqrt(G_MPS2)


def sea_flags(hs_m: float, t1_s: float) -> list[str]:
    flags = []
    if hs_m > LIMITS["hs_m"].high:  # type: ignore[operator]  # these limits have an upper bound
        flags.append("hs_m")
    if t1_s > LIMITS["t1_s"].high:  # type: ignore[operator]  # these limits have an upper bound
        flags.append("t1_s")
    if WAVELENGTH_PER_T1_SQ * t1_s * t1_s > LIMITS["wavelength_m"].high:  # type: ignore[operator]  # these limits have an upper bound
        flags.append("wavelength_m")
    if steep_sea(hs_m, t1_s):
        flags.append("steep_sea")
    return flags


def speed_flags(hull: Hull, speed_kn: float) -> list[str]:
    flags = []
    if speed_kn > LIMITS["speed_kn"].high:  # type: ignore[operator]  # these limits have an upper bound
        flags.append("speed_kn")
    if speed_kn * _FN_PER_KN_ROOT_M / math.sqrt(hull.lpp_m) > FN_DATA_MAX:
        flags.append("froude_extrapolated")
    return flags


def validate_bands(bands_m: Sequence[float]) -> list[float]:
    bands = require("bands_m", list(bands_m), gt=0.0)
    if bands.ndim != 1 or bands.size == 0:
        raise InvalidInput("bands_m", list(bands_m), "one or more wave heights > 0 m, ascending")
    if np.any(np.diff(bands) <= 0):
        raise InvalidInput("bands_m", list(bands_m), "strictly ascending wave heights")
    return [float(b) for b in bands]


@dataclass(frozen=True, slots=True)
class ChartRequest:
    """One vessel's chart inputs, validated. band_t1_s gives a mean period per band (route data);
    without it each band is the tied sea at its upper edge."""

    hull: Hull
    seats: Sequence[SeatRow]
    service_speed_kn: float
    min_speed_kn: float = DEFAULT_MIN_SPEED_KN
    bands_m: Sequence[float] = DEFAULT_BANDS_M
    band_t1_s: Sequence[float] | None = None

    def __post_init__(self) -> None:
        if not self.seats:
            raise InvalidInput("seat_rows", [], "at least one seat row")
        service = float(require("service_speed_kn", self.service_speed_kn, gt=0.0))
        minimum = float(require("min_speed_kn", self.min_speed_kn, ge=0.0))
        if minimum > service:
            raise InvalidInput("min_speed_kn", minimum, f"<= service speed {service:g} kn")
        bands = validate_bands(self.bands_m)
        require("seat_ss", [s.ss for s in self.seats], ge=0.0, le=10.0)
        if self.band_t1_s is not None:
            periods = require("band_t1_s", list(self.band_t1_s), gt=0.0)
            if periods.shape != (len(bands),):
                raise InvalidInput("band_t1_s", list(self.band_t1_s), f"one period per band ({len(bands)})")
            require_unbroken_sea(bands, periods, "band_t1_s")  # type: ignore[arg-type]  # any array-like; the band's highest sea is its steepest
            object.__setattr__(self, "band_t1_s", [float(t) for t in periods])
        object.__setattr__(self, "service_speed_kn", service)
        object.__setattr__(self, "min_speed_kn", minimum)
        object.__setattr__(self, "bands_m", bands)
        object.__setattr__(self, "seats", list(self.seats))

    @property
    def band_periods_s(self) -> list[float]:
        if self.band_t1_s is not None:
            return list(self.band_t1_s)
        return [float(TIED_SEA_T1_PER_SQRT_H * np.sqrt(b)) for b in self.bands_m]


def build_chart(
    hull: Hull,
    seats: Sequence[SeatRow],
    service_speed_kn: float,
    *,
    min_speed_kn: float = DEFAULT_MIN_SPEED_KN,
    bands_m: Sequence[float] = DEFAULT_BANDS_M,
    mode: Mode = "exact",
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    band_t1_s: Sequence[float] | None = None,
    over_top_band: OverTopBand = "suspend",
    seat_impact: bool = True,
    band_rule: BandRule | None = None,
) -> Chart:
    """The chart for `seats` (front to back). seat_impact adds, per cell, the lift-off and impact of a
    passenger who stays at the service speed (docs/method.md, "Voyage exposure and seat impact")."""
    request = ChartRequest(hull, seats, service_speed_kn, min_speed_kn, bands_m, band_t1_s)
    return build_charts(
        [request],
        mode=mode,
        criterion=criterion,
        mitigation=mitigation,
        over_top_band=over_top_band,
        seat_impact=seat_impact,
        band_rule=band_rule,
    )[0]


# Cells solved per vectorised pass in the batch path: bounds the (cells × scan points) temporaries.
BATCH_CELLS = 16384


def build_charts(
    requests: Sequence[ChartRequest],
    *,
    mode: Mode = "exact",
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    over_top_band: OverTopBand = "suspend",
    seat_impact: bool = True,
    band_rule: BandRule | None = None,
) -> list[Chart]:
    """Many vessels' charts at once (e.g. re-issuing a fleet after an engine update): every cell of every
    vessel goes through the same vectorised solves, so the cost per chart is a fraction of build_chart's."""
    if mode not in MODES:
        raise InvalidInput("mode", mode, "exact or jci2014")
    if mode == "jci2014" and criterion.route_length_km is not None:
        raise InvalidInput("mode", mode, "exact with a route (JCI-2014 mode reproduces the fixed 1/1000 charts)")
    rule = band_rule_for(mode) if band_rule is None else band_rule
    if rule not in ("band_worst", "upper_edge") or (mode == "jci2014" and rule != "upper_edge"):
        raise InvalidInput("band_rule", rule, "band_worst or upper_edge in exact mode, upper_edge in JCI-2014 mode")
    solved: list[dict] = [{} for _ in requests]
    for tied in (True, False):
        group = [k for k, r in enumerate(requests) if (r.band_t1_s is None) == tied]
        if group:
            _solve_cells(requests, group, tied, solved, mode, rule, criterion, mitigation, seat_impact)
    tables = _limit_wave_tables([r.hull for r in requests], criterion=criterion, mitigation=mitigation, mode=mode)
    return [
        _assemble(r, solved[k], tables[k], mode, criterion, mitigation, over_top_band, rule)
        for k, r in enumerate(requests)
    ]


def _solve_cells(requests, group, tied, solved, mode, rule, criterion, mitigation, seat_impact) -> None:
    """Solves every cell of the requests in `group` (all tied seas, or all with band periods)."""
    layouts: dict[tuple[int, int, int], list[int]] = {}
    for k in group:
        shape = (len(requests[k].seats), len(requests[k].bands_m), band_sample_count(requests[k].bands_m))
        layouts.setdefault(shape, []).append(k)
    for members in layouts.values():
        step = max(BATCH_CELLS // (len(requests[members[0]].seats) * len(requests[members[0]].bands_m)), 1)
        for lo in range(0, len(members), step):
            _solve_layout(
                [requests[k] for k in members[lo : lo + step]],
                members[lo : lo + step],
                tied,
                solved,
                mode,
                rule,
                criterion,
                mitigation,
                seat_impact,
            )


# R1: in exact mode a cell is the lowest limit speed over its band (previous edge, edge]. The limit is
# sampled at BAND_SAMPLES heights per band (and the previous edge, the infimum of the open end) in one
# vectorised pass, then refined once at the vertex of the parabola through the lowest sample and its
# neighbours. BAND_TOLERANCE_KN is what a dense sampling of the band must not undercut (a test proves it).
BAND_SAMPLES = 4
BAND_SAMPLE_SPACING_M = 0.125  # wider bands get more samples (the default 0.5 m bands: BAND_SAMPLES)
BAND_TOLERANCE_KN = 0.05
BandRule = Literal["band_worst", "upper_edge"]


def band_rule_for(mode: Mode) -> BandRule:
    """jci2014 keeps the published procedure (the value at the band's upper edge)."""
    return "upper_edge" if mode == "jci2014" else "band_worst"


def band_sample_count(bands) -> int:
    """Samples per band for these band edges (a batch groups vessels alike, so each is solved as alone)."""
    bands = np.asarray(bands, dtype=float)
    widths = np.diff(np.concatenate([np.zeros(bands.shape[:-1] + (1,)), bands], axis=-1), axis=-1)
    return max(BAND_SAMPLES, int(np.ceil(float(np.max(widths)) / BAND_SAMPLE_SPACING_M - 1e-9)))


def band_sample_heights(bands: np.ndarray) -> np.ndarray:
    """Heights (..., band, sample) in each band (previous edge, edge]: even steps up to the edge, at least
    BAND_SAMPLES and no wider than BAND_SAMPLE_SPACING_M in the widest band. The previous edge itself (the
    infimum of the open end) is the band before's last sample."""
    lower = np.concatenate([np.zeros(bands.shape[:-1] + (1,)), bands[..., :-1]], axis=-1)
    count = band_sample_count(bands)
    steps = np.arange(1, count + 1) / count
    return lower[..., None] + (bands - lower)[..., None] * steps


def _with_previous_edge(a: np.ndarray, first: float) -> np.ndarray:
    """Prepends to each band's samples the band before's last one (`first` for the first band)."""
    previous = np.concatenate([np.full(a.shape[:-2] + (1, 1), first), a[..., :-1, -1:]], axis=-2)
    return np.concatenate([previous, a], axis=-1)


def _band_worst(solve, heights: np.ndarray):
    """Lowest limit over each band: `solve(hs, rel_tolerance)` gives (speed, bracket_top) for heights
    broadcast to the cells; returns speed, bracket top and the wave height of the lowest limit, per cell."""
    # The samples only choose where the band's lowest limit is (the scan's brackets, interpolated); the two
    # candidates (the lowest sample and the parabola's vertex) are then solved to full precision.
    speed, top = solve(heights, None)
    shape = speed.shape
    rank = _with_previous_edge(np.where(np.isnan(speed), np.inf, speed), np.inf)
    top = _with_previous_edge(top, np.nan)
    heights = _with_previous_edge(np.broadcast_to(heights, shape), 0.0)
    k = np.argmin(rank, axis=-1)
    pick = lambda a, i: np.take_along_axis(a, i[..., None], -1)[..., 0]  # noqa: E731
    best, best_top, best_h = pick(rank, k), pick(top, k), pick(heights, k)
    # Parabolic vertex through the lowest sample and its neighbours (the nearest three at either end),
    # kept within the samples either side of the lowest.
    last = rank.shape[-1] - 1
    c = np.clip(k, 1, last - 1)
    h0, h1, h2 = pick(heights, c - 1), pick(heights, c), pick(heights, c + 1)
    u0, u1, u2 = pick(rank, c - 1), pick(rank, c), pick(rank, c + 1)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        num = (h1 - h0) ** 2 * (u1 - u2) - (h1 - h2) ** 2 * (u1 - u0)
        den = (h1 - h0) * (u1 - u2) - (h1 - h2) * (u1 - u0)
        vertex = h1 - 0.5 * num / den
    low, high = pick(heights, np.maximum(k - 1, 0)), pick(heights, np.minimum(k + 1, last))
    usable = np.isfinite(u0) & np.isfinite(u1) & np.isfinite(u2) & np.isfinite(vertex) & (den != 0) & (low > 0)
    vertex = np.where(usable, np.clip(vertex, low, high), h1)
    candidates = np.stack([np.where(best_h > 0, best_h, h1), vertex], axis=-1)
    c_speed, c_top = solve(candidates, SPEED_REL_TOLERANCE)
    c_rank = np.where(np.isnan(c_speed), np.inf, c_speed)
    j = np.argmin(c_rank, axis=-1)
    best, best_top, best_h = pick(c_rank, j), pick(c_top, j), pick(candidates, j)
    return np.where(np.isinf(best), np.nan, best), best_top, best_h


def _solve_layout(batch, indices, tied, solved, mode, rule, criterion, mitigation, seat_impact) -> None:
    """Vessels with the same number of rows and bands as arrays (vessel, row, band): the speed-dependent
    part of the method is evaluated once per vessel and broadcast over its cells."""
    hulls = Hulls.of([r.hull for r in batch])[:, None, None]
    service = np.array([r.service_speed_kn for r in batch])[:, None, None]
    ss = np.array([[seat.ss for seat in r.seats] for r in batch])[:, :, None]
    hs = np.array([r.bands_m for r in batch])[:, None, :]
    periods = np.array([r.band_periods_s for r in batch])[:, None, :]
    t1 = None if tied else periods
    # Over a route, slower means more waves met: below the minimum speed the expected maximum grows
    # without bound (a drifting craft), so the search for where it is reached starts at the minimum.
    voyage = criterion.route_length_km is not None
    start = np.array([r.min_speed_kn for r in batch])[:, None, None] if voyage else 0.0
    cell = (..., None)  # one more axis: the heights sampled in each band
    if rule == "upper_edge":
        limits = limit_speed(
            hulls, ss, hs, service, criterion=criterion, t1_s=t1, mitigation=mitigation, mode=mode, search_from_kn=start
        )
        speed, bracket_top = limits.speed_kn, limits.bracket_top_kn
        worst_hs = np.broadcast_to(hs, speed.shape)
        samples = hs[cell]
    else:

        def solve(heights: np.ndarray, rel_tolerance: float | None):
            limits = limit_speed(
                hulls[cell],
                ss[cell],
                heights,
                service[cell],
                criterion=criterion,
                t1_s=None if t1 is None else t1[cell],
                mitigation=mitigation,
                mode=mode,
                search_from_kn=start if np.ndim(start) == 0 else start[cell],  # type: ignore[index]  # start is an array unless 0-d
                rel_tolerance=rel_tolerance,
            )
            return limits.speed_kn, limits.bracket_top_kn

        samples = band_sample_heights(np.array([r.bands_m for r in batch]))[:, None, :, :]
        if t1 is not None and not mitigation:
            # The report's rule without mitigation drops ×0.9 at H = 0.9·H_tied: the band's worst sea can
            # be just below that switch, which no smooth sampling finds.
            switch = IMPACT_MITIGATION_FACTOR * (periods / TIED_SEA_T1_PER_SQRT_H) ** 2 * (1.0 - 1e-9)
            switch = np.clip(switch[..., None], samples[..., :1], samples[..., -1:])
            samples = np.sort(np.concatenate([samples, switch], axis=-1), axis=-1)
        speed, bracket_top, worst_hs = _band_worst(solve, samples)
    impact = None
    if seat_impact:
        # A passenger staying at the service speed: the sampled sea of the band that accelerates the seat
        # most, with that sea's own period.
        accel = DOWN_MAX1000_PER_MEAN * mean_amplitude_g(
            hulls[cell],  # type: ignore[arg-type]  # broadcasts over hulls
            "down",
            ss[cell],
            service[cell],
            samples,
            None if t1 is None else t1[cell],
            mitigation=mitigation,
        )
        worst = np.argmax(accel, axis=-1)[..., None]
        accel = np.take_along_axis(accel, worst, -1)[..., 0]
        if t1 is None:
            impact_periods = tied_sea_period_s(
                np.take_along_axis(np.broadcast_to(samples, np.shape(worst)[:-1] + samples.shape[-1:]), worst, -1)[
                    ..., 0
                ]
            )
        else:
            impact_periods = periods
        impacts = seat_impacts(accel, encounter_frequency_rad_s(impact_periods, service))
        accel = np.broadcast_to(accel, impacts.lift_off.shape)
        impact = (
            accel,
            impacts.lift_off,
            impacts.impact_velocity_mps,
            impacts.max_separation_m,
            impacts.risk,
            impacts.in_model_range,
        )
    for n, k in enumerate(indices):
        solved[k] = {
            "speed": speed[n],
            "bracket_top": bracket_top[n],
            "worst_hs": np.broadcast_to(worst_hs, speed.shape)[n],
            "impact": None if impact is None else tuple(part[n] for part in impact),
        }


def _maybe(x: float) -> float | None:
    return None if math.isnan(x) else x


def _assemble(
    r: ChartRequest,
    solved: dict,
    table: LimitWaveTable,
    mode: Mode,
    criterion: Criterion,
    mitigation: bool,
    over_top_band: OverTopBand,
    band_rule: str,
) -> Chart:
    hull, service, minimum, bands = r.hull, r.service_speed_kn, r.min_speed_kn, r.bands_m
    base_flags = hull_flags(hull)
    band_periods = r.band_periods_s
    band_flags = [base_flags + sea_flags(band, period) for band, period in zip(bands, band_periods)]
    at_service = speed_flags(hull, service)  # the seat impact is the service speed's
    voyage = criterion.route_length_km is not None

    def below_minimum(speed: float) -> bool:
        # Over a route the search starts at the minimum: reached there means at or below it.
        return speed < minimum or (voyage and speed <= minimum)

    # Python lists: element access on numpy arrays costs ~10× more, and this runs per cell.
    limit_speeds, bracket_tops = solved["speed"].tolist(), solved["bracket_top"].tolist()
    worst_heights = solved["worst_hs"].tolist()
    impact = None if solved["impact"] is None else [part.tolist() for part in solved["impact"]]
    rows = []
    for i, seat in enumerate(r.seats):
        cells: list[Cell] = []
        previous: Cell | None = None
        for j, band in enumerate(bands):
            speed = _maybe(limit_speeds[i][j])
            worst_hs = None if speed is None else worst_heights[i][j]
            if previous is not None and previous.speed_kn is not None:
                # The method's curve decays for long waves: a higher band never allows more speed.
                if speed is None or previous.speed_kn < speed:
                    speed, worst_hs = previous.speed_kn, previous.worst_hs_m
            if speed is None:
                status: Status = "service"
            elif below_minimum(speed) or (previous is not None and previous.status == "below_min"):
                status = "below_min"
            else:
                status = "limit"
            evaluated_to = service if speed is None else max(speed, bracket_tops[i][j])
            flags = band_flags[j] + speed_flags(hull, evaluated_to)
            encounters = (
                None
                if criterion.route_length_km is None
                else float(
                    criterion.encounters(
                        np.asarray(service if speed is None else speed),
                        np.asarray(band),
                        None if r.band_t1_s is None else np.asarray(r.band_t1_s[j]),
                    )
                )
            )
            cell_impact = (
                None
                if impact is None
                else ServiceSpeedImpact(
                    impact[0][i][j],
                    impact[1][i][j],
                    _maybe(impact[2][i][j]),
                    _maybe(impact[3][i][j]),
                    impact[4][i][j],
                    band_flags[j] + at_service + ([] if impact[5][i][j] else [MODEL_RANGE_FLAG]),
                )
            )
            cell = Cell(band, status, speed, flags, cell_impact, encounters, worst_hs)
            cells.append(cell)
            previous = cell
        rows.append(Row(seat, cells))
    all_flags = sorted(
        {f for row in rows for c in row.cells for f in c.flags + (c.impact.flags if c.impact else [])}
        | {f for row in table.flags for cell in row for f in cell}
    )
    return Chart(
        hull,
        service,
        minimum,
        bands,  # type: ignore[arg-type]  # the validated bands as given
        mode,
        criterion,
        mitigation,
        over_top_band,
        rows,
        table,
        all_flags,
        band_rule,
    )


def limit_wave_table(
    hull: Hull,
    ss: Sequence[float] = SECOND_TABLE_SS,
    speeds_kn: Sequence[float] = SECOND_TABLE_SPEEDS_KN,
    *,
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    mode: Mode = "exact",
) -> LimitWaveTable:
    """Second chart table (普及用資料): H1/3 at which the criterion is reached, per speed × station."""
    return _limit_wave_tables([hull], ss, speeds_kn, criterion=criterion, mitigation=mitigation, mode=mode)[0]


def _limit_wave_tables(
    hulls: Sequence[Hull],
    ss: Sequence[float] = SECOND_TABLE_SS,
    speeds_kn: Sequence[float] = SECOND_TABLE_SPEEDS_KN,
    *,
    criterion: Criterion,
    mitigation: bool,
    mode: Mode,
) -> list[LimitWaveTable]:
    ss_a = np.asarray(list(ss), dtype=float)
    speeds = np.asarray(list(speeds_kn), dtype=float)
    per_hull = len(speeds) * len(ss_a)
    heights = np.empty((len(hulls), len(speeds), len(ss_a)))
    step = max(BATCH_CELLS // per_hull, 1)
    for lo in range(0, len(hulls), step):
        part = Hulls.of(list(hulls[lo : lo + step]))
        heights[lo : lo + step] = limit_wave_height(
            part[:, None, None],
            ss_a[None, None, :],
            speeds[None, :, None],
            criterion=criterion,
            mitigation=mitigation,
            mode=mode,
        )
    heights_list = heights.tolist()
    tables = []
    for k, hull in enumerate(hulls):
        base = hull_flags(hull)
        values: list[list[float | None]] = []
        flags: list[list[list[str]]] = []
        for i, speed in enumerate(speeds):
            row_values: list[float | None] = []
            row_flags: list[list[str]] = []
            for j in range(len(ss_a)):
                value = _maybe(heights_list[k][i][j])
                cell_flags = base + speed_flags(hull, float(speed))
                if value is not None:
                    cell_flags += sea_flags(value, float(TIED_SEA_T1_PER_SQRT_H * np.sqrt(value)))
                    if value > LIMIT_HS_FLAG_ABOVE_M:
                        cell_flags.append("limit_hs_above_3m")
                row_values.append(value)
                row_flags.append(cell_flags)
            values.append(row_values)
            flags.append(row_flags)
        tables.append(LimitWaveTable([float(s) for s in speeds], [float(s) for s in ss_a], values, flags))
    return tables
