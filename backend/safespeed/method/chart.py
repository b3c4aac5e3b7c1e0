"""The bridge chart (SPEC §7): seat rows × wave bands → service / limit speed / below minimum.

A pure layer on the inverse problems; `Chart.as_dict()` is the JSON the CLI and the API return.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Sequence

import numpy as np

from .. import __version__
from .constants import DOWN_MAX1000_PER_MEAN, FN_DATA_MAX, TIED_SEA_T1_PER_SQRT_H, WAVELENGTH_PER_T1_SQ
from .criteria import Criterion
from .envelope import froude_number, hull_flags
from .errors import InvalidInput, require
from .exposure import encounter_frequency_rad_s
from .forward import mean_amplitude_g
from .hull import Hull
from .impact import seat_impacts
from .inverse import MODES, Mode, limit_speed, limit_wave_height

DEFAULT_BANDS_M: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0)
DEFAULT_MIN_SPEED_KN = 5.0
SECOND_TABLE_SS: tuple[float, ...] = (8.0, 7.0, 6.0, 5.0)
SECOND_TABLE_SPEEDS_KN: tuple[float, ...] = (10.0, 15.0, 20.0, 25.0)
LIMIT_HS_FLAG_ABOVE_M = 3.0

Status = Literal["service", "limit", "below_min"]
COLOR: dict[str, str] = {"service": "green", "limit": "orange", "below_min": "yellow"}
OverTopBand = Literal["suspend", "min_speed"]


@dataclass(frozen=True, slots=True)
class SeatRow:
    ss: float
    label: str = ""


@dataclass(frozen=True, slots=True)
class ServiceSpeedImpact:
    """What happens to a passenger in this row who stays at the service speed in this band (SPEC §9,
    a regular-wave estimate): the seat's downward 1/1000 maximum as amplitude, head-sea encounter
    frequency of the band's mean period."""

    accel_g: float
    lift_off: bool
    impact_velocity_mps: float | None
    max_separation_m: float | None
    risk: str

    def as_dict(self) -> dict:
        return {
            "accel_g": self.accel_g,
            "lift_off": self.lift_off,
            "impact_velocity_mps": self.impact_velocity_mps,
            "max_separation_m": self.max_separation_m,
            "risk": self.risk,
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

    def as_dict(self) -> dict:
        return {
            "band_m": self.band_m,
            "status": self.status,
            "speed_kn": None if self.speed_kn is None else round(self.speed_kn, 1),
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

    def as_dict(self) -> dict:
        return {"label": self.seat.label, "ss": self.seat.ss, "cells": [c.as_dict() for c in self.cells]}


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

    def as_dict(self) -> dict:
        return {
            "engine_version": __version__,
            "mode": self.mode,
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
            "rows": [r.as_dict() for r in self.rows],
            "limit_wave": self.limit_wave.as_dict(),
            "flags": self.flags,
        }


def sea_flags(hs_m: float, t1_s: float) -> list[str]:
    flags = []
    if hs_m > 3.0:
        flags.append("hs_m")
    if t1_s > 7.22:
        flags.append("t1_s")
    if WAVELENGTH_PER_T1_SQ * t1_s**2 > 81.0:
        flags.append("wavelength_m")
    return flags


def speed_flags(hull: Hull, speed_kn: float) -> list[str]:
    flags = []
    if speed_kn > 45.0:
        flags.append("speed_kn")
    if float(froude_number(speed_kn, hull.lpp_m)) > FN_DATA_MAX:
        flags.append("froude_extrapolated")
    return flags


def validate_bands(bands_m: Sequence[float]) -> list[float]:
    bands = require("bands_m", list(bands_m), gt=0.0)
    if bands.ndim != 1 or bands.size == 0:
        raise InvalidInput("bands_m", list(bands_m), "one or more wave heights > 0 m, ascending")
    if np.any(np.diff(bands) <= 0):
        raise InvalidInput("bands_m", list(bands_m), "strictly ascending wave heights")
    return [float(b) for b in bands]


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
) -> Chart:
    """The chart for `seats` (front to back). band_t1_s gives a mean period per band (route data);
    without it each band is the tied sea at its upper edge. seat_impact adds, per cell, the lift-off
    and impact of a passenger who stays at the service speed (SPEC §9)."""
    if mode not in MODES:
        raise InvalidInput("mode", mode, "exact or jci2014")
    if not seats:
        raise InvalidInput("seat_rows", [], "at least one seat row")
    service = float(require("service_speed_kn", service_speed_kn, gt=0.0))
    minimum = float(require("min_speed_kn", min_speed_kn, ge=0.0))
    if minimum > service:
        raise InvalidInput("min_speed_kn", minimum, f"<= service speed {service:g} kn")
    bands = validate_bands(bands_m)
    seat_ss = require("seat_ss", [s.ss for s in seats], ge=0.0, le=10.0)
    if band_t1_s is not None:
        t1_bands = require("band_t1_s", list(band_t1_s), gt=0.0)
        if t1_bands.shape != (len(bands),):
            raise InvalidInput("band_t1_s", list(band_t1_s), f"one period per band ({len(bands)})")
    else:
        t1_bands = None

    limits = limit_speed(
        hull,
        seat_ss[:, None],
        np.asarray(bands)[None, :],
        service,
        criterion=criterion,
        t1_s=None if t1_bands is None else t1_bands[None, :],
        mitigation=mitigation,
        mode=mode,
    )
    base_flags = hull_flags(hull)
    periods = TIED_SEA_T1_PER_SQRT_H * np.sqrt(np.asarray(bands)) if t1_bands is None else t1_bands
    band_periods = [float(p) for p in periods]
    impacts = (
        _service_speed_impacts(hull, seat_ss, np.asarray(bands), periods, t1_bands, service, mitigation)
        if seat_impact
        else None
    )

    rows = []
    for i, seat in enumerate(seats):
        cells: list[Cell] = []
        previous: Cell | None = None
        for j, band in enumerate(bands):
            raw = float(limits.speed_kn[i, j])
            speed = None if np.isnan(raw) else raw
            if previous is not None and previous.speed_kn is not None:
                # The method's curve decays for long waves: a higher band never allows more speed.
                speed = previous.speed_kn if speed is None else min(speed, previous.speed_kn)
            if speed is None:
                status: Status = "service"
            elif speed < minimum or (previous is not None and previous.status == "below_min"):
                status = "below_min"
            else:
                status = "limit"
            evaluated_to = service if speed is None else max(speed, float(limits.bracket_top_kn[i, j]))
            flags = base_flags + sea_flags(band, band_periods[j]) + speed_flags(hull, evaluated_to)
            encounters = (
                None
                if criterion.route_length_km is None
                else float(criterion.encounters(np.asarray(service if speed is None else speed), np.asarray(band),
                                                None if t1_bands is None else t1_bands[j]))
            )
            cell = Cell(band, status, speed, flags, None if impacts is None else impacts[i][j], encounters)
            cells.append(cell)
            previous = cell
        rows.append(Row(seat, cells))

    table = limit_wave_table(hull, criterion=criterion, mitigation=mitigation, mode=mode)
    all_flags = sorted({f for row in rows for c in row.cells for f in c.flags} | {
        f for row in table.flags for cell in row for f in cell
    })
    return Chart(
        hull, service, minimum, bands, mode, criterion, mitigation, over_top_band, rows, table, all_flags
    )


def _service_speed_impacts(
    hull: Hull,
    seat_ss: np.ndarray,
    bands: np.ndarray,
    periods: np.ndarray,
    t1_bands: np.ndarray | None,
    service: float,
    mitigation: bool,
) -> list[list[ServiceSpeedImpact]]:
    accel = DOWN_MAX1000_PER_MEAN * mean_amplitude_g(
        hull, "down", seat_ss[:, None], service, bands[None, :],
        None if t1_bands is None else t1_bands[None, :], mitigation=mitigation,
    )
    result = seat_impacts(accel, encounter_frequency_rad_s(periods, service)[None, :])
    risk = result.risk

    def maybe(x: float) -> float | None:
        return None if np.isnan(x) else float(x)

    return [
        [
            ServiceSpeedImpact(
                float(accel[i, j]),
                bool(result.lift_off[i, j]),
                maybe(result.impact_velocity_mps[i, j]),
                maybe(result.max_separation_m[i, j]),
                str(risk[i, j]),
            )
            for j in range(accel.shape[1])
        ]
        for i in range(accel.shape[0])
    ]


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
    ss_a = np.asarray(list(ss), dtype=float)
    speeds = np.asarray(list(speeds_kn), dtype=float)
    heights = limit_wave_height(
        hull, ss_a[None, :], speeds[:, None], criterion=criterion, mitigation=mitigation, mode=mode
    )
    base = hull_flags(hull)
    values: list[list[float | None]] = []
    flags: list[list[list[str]]] = []
    for i, speed in enumerate(speeds):
        row_values: list[float | None] = []
        row_flags: list[list[str]] = []
        for j in range(len(ss_a)):
            h = float(heights[i, j])
            value = None if np.isnan(h) else h
            cell_flags = base + speed_flags(hull, float(speed))
            if value is not None:
                cell_flags += sea_flags(value, float(TIED_SEA_T1_PER_SQRT_H * np.sqrt(value)))
                if value > LIMIT_HS_FLAG_ABOVE_M:
                    cell_flags.append("limit_hs_above_3m")
            row_values.append(value)
            row_flags.append(cell_flags)
        values.append(row_values)
        flags.append(row_flags)
    return LimitWaveTable([float(s) for s in speeds], [float(s) for s in ss_a], values, flags)
