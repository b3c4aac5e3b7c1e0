"""The morning briefing: today's forecast → per seat row the highest speed under the criterion, the rows
to close at a chosen crossing speed, and what slowing down instead costs on the route."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .chart import DEFAULT_BANDS_M, DEFAULT_MIN_SPEED_KN, SeatRow, Status, sea_flags, speed_flags
from .constants import KN_TO_MPS
from .criteria import Criterion
from .envelope import hull_flags
from .errors import InvalidInput, require
from .forward import tied_sea_period_s
from .hull import Hull
from .inverse import Mode, limit_speed


@dataclass(frozen=True, slots=True)
class BriefingRow:
    seat: SeatRow
    max_speed_kn: float
    """Highest speed keeping this row under the criterion (the service speed if it never is reached)."""
    status: Status
    close_at_crossing: bool
    flags: list[str]


@dataclass(frozen=True, slots=True)
class SpeedOption:
    closed_rows: list[str]
    """Front rows left empty (labels), so that the rest stay under the criterion at speed_kn."""
    speed_kn: float
    passage_min: float | None
    delay_min: float | None


@dataclass(frozen=True, slots=True)
class Briefing:
    hs_m: float
    t1_s: float
    tied_sea: bool
    crossing_speed_kn: float
    route_length_km: float | None
    rows: list[BriefingRow]
    options: list[SpeedOption]
    flags: list[str]

    def as_dict(self) -> dict:
        return {
            "sea": {"hs_m": self.hs_m, "t1_s": self.t1_s, "tied": self.tied_sea},
            "crossing_speed_kn": self.crossing_speed_kn,
            "route_length_km": self.route_length_km,
            "rows": [
                {
                    "label": r.seat.label,
                    "ss": r.seat.ss,
                    "max_speed_kn": round(r.max_speed_kn, 1),
                    "max_speed_exact_kn": r.max_speed_kn,
                    "status": r.status,
                    "close_at_crossing": r.close_at_crossing,
                    "flags": r.flags,
                }
                for r in self.rows
            ],
            "options": [
                {
                    "closed_rows": o.closed_rows,
                    "speed_kn": round(o.speed_kn, 1),
                    "passage_min": o.passage_min,
                    "delay_min": o.delay_min,
                }
                for o in self.options
            ],
            "flags": self.flags,
        }


def _passage_min(route_length_km: float | None, speed_kn: float) -> float | None:
    if route_length_km is None or speed_kn <= 0:
        return None
    return route_length_km * 1000.0 / (speed_kn * KN_TO_MPS) / 60.0


def build_briefing(
    hull: Hull,
    seats: Sequence[SeatRow],
    service_speed_kn: float,
    hs_m: float,
    *,
    t1_s: float | None = None,
    crossing_speed_kn: float | None = None,
    route_length_km: float | None = None,
    min_speed_kn: float = DEFAULT_MIN_SPEED_KN,
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    mode: Mode = "exact",
    chart_bands_m: Sequence[float] = DEFAULT_BANDS_M,
) -> Briefing:
    if not seats:
        raise InvalidInput("seat_rows", [], "at least one seat row")
    service = float(require("service_speed_kn", service_speed_kn, gt=0.0))
    crossing = service if crossing_speed_kn is None else float(
        require("crossing_speed_kn", crossing_speed_kn, gt=0.0, le=service)
    )
    hs = float(require("hs_m", hs_m, gt=0.0))
    route = None if route_length_km is None else float(require("route_length_km", route_length_km, gt=0.0))
    minimum = float(require("min_speed_kn", min_speed_kn, ge=0.0))
    period = float(tied_sea_period_s(hs)) if t1_s is None else float(require("t1_s", t1_s, gt=0.0))

    seat_ss = np.array([s.ss for s in seats], dtype=float)
    # In a tied sea a higher sea is also a longer one, and past ~2 m the method's acceleration decays,
    # so the raw limit speed can rise again with H. The chart caps each band at the band before it;
    # the briefing does the same over the chart's bands below today's H, so it never allows more
    # speed than the bridge chart does for that sea.
    heights = [h for h in chart_bands_m if h < hs] + [hs] if t1_s is None else [hs]
    raw = limit_speed(
        hull, seat_ss[:, None], np.asarray(heights)[None, :], service, criterion=criterion, t1_s=t1_s,
        mitigation=mitigation, mode=mode,
    ).speed_kn
    limits = np.where(np.all(np.isnan(raw), axis=1), np.nan, np.nanmin(np.where(np.isnan(raw), np.inf, raw), axis=1))
    base = hull_flags(hull) + sea_flags(hs, period)
    rows = []
    for seat, limit in zip(seats, limits):
        max_speed = service if np.isnan(limit) else float(limit)
        status: Status = "service" if np.isnan(limit) else ("below_min" if max_speed < minimum else "limit")
        rows.append(BriefingRow(seat, max_speed, status, max_speed < crossing, base + speed_flags(hull, max_speed)))

    # Closing the k front rows: the rest must stay under the criterion, so the speed is the lowest of their
    # limits (never above the crossing speed); an option needing less than the minimum speed is no option.
    options = []
    for k in range(len(rows)):
        speed = min([crossing] + [r.max_speed_kn for r in rows[k:]])
        if speed < minimum:
            continue
        passage = _passage_min(route, speed)
        at_crossing = _passage_min(route, crossing)
        options.append(
            SpeedOption(
                [r.seat.label for r in rows[:k]],
                speed,
                passage,
                None if passage is None else passage - at_crossing,
            )
        )
        if speed >= crossing:
            break
    flags = sorted({f for r in rows for f in r.flags})
    return Briefing(hs, period, t1_s is None, crossing, route, rows, options, flags)
