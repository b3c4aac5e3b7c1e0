"""The morning briefing: today's forecast → per seat row the highest speed under the criterion, the rows
to close at a chosen crossing speed, and what slowing down instead costs on the route.

The chart is the ceiling (docs/method.md, R2): a row's speed is the lower of the limit computed for
today's sea and the cell of the band holding today's H1/3 in the bounding chart (the vessel's approved
chart, else its current default chart, else — stateless callers — the chart of the same inputs).
Above the chart's top band every row is suspended and there is nothing to sail.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from .chart import (
    DEFAULT_BANDS_M,
    DEFAULT_MIN_SPEED_KN,
    DEFAULT_YELLOW_RULE,
    YELLOW_RULES,
    OverTopBand,
    SeatRow,
    YellowRule,
    build_chart,
    sea_flags,
    shown_speed_kn,
    speed_flags,
)
from .constants import KN_TO_MPS
from .criteria import Criterion
from .envelope import hull_flags
from .errors import InvalidInput, require
from .forward import tied_sea_period_s
from .hull import Hull
from .inverse import Mode, limit_speed

RowStatus = Literal["service", "limit", "below_min", "suspend"]
Verdict = Literal["sail", "close_rows", "suspend"]
SuspendReason = Literal["above_top_band", "no_open_row"]
CeilingSource = Literal["approved", "default", "computed"]
# A chart's row bounds a briefing row at the same station: ss agree to well below a seat's width.
SAME_SEAT_SS_TOL = 1e-9


@dataclass(frozen=True, slots=True)
class CeilingCell:
    status: str
    """The chart's cell status: service, limit or below_min."""
    speed_kn: float | None
    """The cell's exact speed; None for service."""
    flags: list[str]


@dataclass(frozen=True, slots=True)
class ChartCeiling:
    """A bridge chart a briefing may never exceed, with what identifies it."""

    bands_m: list[float]
    rows: list[tuple[float, list[CeilingCell]]]
    """(ss, cells per band) per seat row of the chart."""
    over_top_band: OverTopBand
    source: CeilingSource
    digest: str | None = None
    revision: int | None = None
    approval_number: str | None = None
    mode: Mode = "exact"

    @classmethod
    def from_chart(
        cls,
        chart: Mapping[str, Any],
        source: CeilingSource,
        *,
        digest: str | None = None,
        revision: int | None = None,
        approval_number: str | None = None,
    ) -> ChartCeiling:
        """From a chart's JSON (Chart.as_dict(), a stored chart's result)."""
        rows = [
            (float(r["ss"]), [CeilingCell(c["status"], c["speed_exact_kn"], list(c["flags"])) for c in r["cells"]])
            for r in chart["rows"]
        ]
        return cls(
            [float(b) for b in chart["bands_m"]],
            rows,
            chart["over_top_band"]["advice"],
            source,
            digest,
            revision,
            approval_number,
            chart.get("mode", "exact"),
        )

    def band_index(self, hs_m: float) -> int | None:
        """The band (previous edge, edge] holding hs_m; None above the top band."""
        for j, edge in enumerate(self.bands_m):
            if hs_m <= edge:
                return j
        return None

    def cells_for(self, ss: float) -> list[CeilingCell] | None:
        for row_ss, cells in self.rows:
            if math.isclose(row_ss, ss, rel_tol=0.0, abs_tol=SAME_SEAT_SS_TOL):
                return cells
        return None

    def as_dict(self, hs_m: float) -> dict:
        j = self.band_index(hs_m)
        return {
            "source": self.source,
            "approved": self.approval_number is not None,
            "approval_number": self.approval_number,
            "digest": self.digest,
            "revision": self.revision,
            "mode": self.mode,
            "bands_m": self.bands_m,
            "band_m": None if j is None else self.bands_m[j],
            "above_top_band": j is None,
            "over_top_band": self.over_top_band,
        }


@dataclass(frozen=True, slots=True)
class BriefingRow:
    seat: SeatRow
    max_speed_kn: float | None
    """Highest speed keeping this row under the criterion and within the chart (the service speed if
    neither limits it); None when suspended."""
    computed_speed_kn: float | None
    """The limit for today's sea alone (None: not reached up to the service speed)."""
    chart_cells: list[CeilingCell | None]
    """Per bounding chart, the cell of today's band (None above its top band or no such seat)."""
    status: RowStatus
    close_at_crossing: bool
    flags: list[str]


@dataclass(frozen=True, slots=True)
class SpeedOption:
    closed_rows: list[str]
    """Front rows left empty (labels), so that the rest stay under the criterion at speed_kn."""
    speed_kn: float
    passage_min: float | None
    delay_min: float | None
    opens_yellow_rows: bool = False
    """A yellow (below_min) row stays open, sailed at the minimum speed or less: an option of the
    min_speed rule only."""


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
    verdict: Verdict
    suspend_reason: SuspendReason | None
    ceilings: list[ChartCeiling] = field(default_factory=list)
    mode: Mode = "exact"
    yellow_rule: YellowRule = DEFAULT_YELLOW_RULE

    def as_dict(self) -> dict:
        return {
            "sea": {"hs_m": self.hs_m, "t1_s": self.t1_s, "tied": self.tied_sea},
            "crossing_speed_kn": self.crossing_speed_kn,
            "route_length_km": self.route_length_km,
            "verdict": self.verdict,
            "suspend_reason": self.suspend_reason,
            "yellow_rule": self.yellow_rule,
            "bounding_chart": self.ceilings[0].as_dict(self.hs_m),
            "bounding_charts": [c.as_dict(self.hs_m) for c in self.ceilings],
            "rows": [
                {
                    "label": r.seat.label,
                    "ss": r.seat.ss,
                    "max_speed_kn": None if r.max_speed_kn is None else shown_speed_kn(r.max_speed_kn, self.mode),
                    "max_speed_exact_kn": r.max_speed_kn,
                    "computed_speed_kn": r.computed_speed_kn,
                    "chart_cell": _cell_dict(r.chart_cells[0], self.ceilings[0], self.hs_m),
                    "status": r.status,
                    "close_at_crossing": r.close_at_crossing,
                    "flags": r.flags,
                }
                for r in self.rows
            ],
            "options": [
                {
                    "closed_rows": o.closed_rows,
                    "speed_kn": shown_speed_kn(o.speed_kn, self.mode),
                    "passage_min": o.passage_min,
                    "delay_min": o.delay_min,
                    "opens_yellow_rows": o.opens_yellow_rows,
                }
                for o in self.options
            ],
            "flags": self.flags,
        }


def _cell_dict(cell: CeilingCell | None, ceiling: ChartCeiling, hs_m: float) -> dict | None:
    j = ceiling.band_index(hs_m)
    if cell is None or j is None:
        return None
    return {
        "band_m": ceiling.bands_m[j],
        "status": cell.status,
        "speed_kn": None if cell.speed_kn is None else shown_speed_kn(cell.speed_kn, ceiling.mode),
        "speed_exact_kn": cell.speed_kn,
    }


def _passage_min(route_length_km: float | None, speed_kn: float) -> float | None:
    if route_length_km is None or speed_kn <= 0:
        return None
    return route_length_km * 1000.0 / (speed_kn * KN_TO_MPS) / 60.0


def computed_ceiling(
    hull: Hull,
    seats: Sequence[SeatRow],
    service_speed_kn: float,
    *,
    min_speed_kn: float = DEFAULT_MIN_SPEED_KN,
    criterion: Criterion = Criterion(),
    mitigation: bool = True,
    mode: Mode = "exact",
    bands_m: Sequence[float] = DEFAULT_BANDS_M,
) -> ChartCeiling:
    """The chart of the same inputs as the ceiling, for callers without a stored chart (CLI, estimate API)."""
    chart = build_chart(
        hull,
        seats,
        service_speed_kn,
        min_speed_kn=min_speed_kn,
        bands_m=bands_m,
        mode=mode,
        criterion=criterion,
        mitigation=mitigation,
        seat_impact=False,
    )
    return ChartCeiling.from_chart(chart.as_dict(), "computed")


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
    ceilings: Sequence[ChartCeiling] | None = None,
    yellow_rule: YellowRule = DEFAULT_YELLOW_RULE,
) -> Briefing:
    """ceilings: the charts bounding the briefing, the first naming it (approved, else default); None
    builds the chart of these same inputs. Every row of the first must be a seat of `seats`.
    yellow_rule: what a yellow (below_min) row means, the organisation's choice (chart.YELLOW_RULES);
    the options of the other rule that this one does not give are listed after its own, marked."""
    if not seats:
        raise InvalidInput("seat_rows", [], "at least one seat row")
    if yellow_rule not in YELLOW_RULES:
        raise InvalidInput("yellow_rule", yellow_rule, " or ".join(YELLOW_RULES))
    service = float(require("service_speed_kn", service_speed_kn, gt=0.0))
    crossing = (
        service
        if crossing_speed_kn is None
        else float(require("crossing_speed_kn", crossing_speed_kn, gt=0.0, le=service))
    )
    hs = float(require("hs_m", hs_m, gt=0.0))
    route = None if route_length_km is None else float(require("route_length_km", route_length_km, gt=0.0))
    minimum = float(require("min_speed_kn", min_speed_kn, ge=0.0))
    period = float(tied_sea_period_s(hs)) if t1_s is None else float(require("t1_s", t1_s, gt=0.0))
    if ceilings is None:
        ceilings = [
            computed_ceiling(
                hull, seats, service, min_speed_kn=minimum, criterion=criterion, mitigation=mitigation, mode=mode
            )
        ]
    if not ceilings:
        raise InvalidInput("ceilings", [], "at least one bounding chart")
    ceilings = list(ceilings)
    if any(ceilings[0].cells_for(s.ss) is None for s in seats):
        raise InvalidInput("ceilings", ceilings[0].digest, "a first bounding chart with every seat row")

    seat_ss = np.array([s.ss for s in seats], dtype=float)
    computed = limit_speed(
        hull,
        seat_ss,
        hs,
        service,
        criterion=criterion,
        t1_s=t1_s,
        mitigation=mitigation,
        mode=mode,
    ).speed_kn
    above_top = any(c.band_index(hs) is None for c in ceilings)
    # What the chart says above its top band: every row suspended, or (over_top_band "min_speed") at
    # most the minimum speed, which no row can sail at either.
    over_status: RowStatus = (
        "suspend" if any(c.band_index(hs) is None and c.over_top_band == "suspend" for c in ceilings) else "below_min"
    )
    base = hull_flags(hull) + sea_flags(hs, period)
    rows = []
    for seat, raw in zip(seats, computed.tolist()):
        today = None if math.isnan(raw) else float(raw)
        cells = []
        for c in ceilings:
            j = c.band_index(hs)
            found = c.cells_for(seat.ss)
            cells.append(None if j is None or found is None else found[j])
        flags = list(base)
        for cell in cells:
            flags += [f for f in (cell.flags if cell is not None else []) if f not in flags]
        if above_top:
            # The chart's advice above its top band ("min_speed") is a yellow column like any other.
            at = minimum if over_status == "below_min" and yellow_rule == "min_speed" else None
            rows.append(BriefingRow(seat, at, today, cells, over_status, True, flags))
            continue
        speed = service if today is None else today
        limited = today is not None
        below = False
        for cell in cells:
            if cell is None or cell.status == "service":
                continue
            limited = True
            below = below or cell.status == "below_min"
            if cell.speed_kn is not None:
                speed = min(speed, float(cell.speed_kn))
        status: RowStatus = "below_min" if below or speed < minimum else ("limit" if limited else "service")
        if status == "below_min" and yellow_rule == "min_speed":
            speed = minimum
        flags += [f for f in speed_flags(hull, speed) if f not in flags]
        closed = status == "below_min" and yellow_rule == "close"
        rows.append(BriefingRow(seat, speed, today, cells, status, closed or speed < crossing, flags))

    def sail_speed(row: BriefingRow, rule: YellowRule) -> float | None:
        """The highest speed the row may be used at under `rule`; None: it cannot be used."""
        if row.status == "below_min":
            return minimum if rule == "min_speed" else None
        return None if row.status == "suspend" else row.max_speed_kn

    def options_of(rule: YellowRule) -> list[SpeedOption]:
        # Closing the k front rows: every open row must be usable under the rule and stay under the
        # criterion, so the speed is the lowest of theirs (never above the crossing speed); an option
        # needing less than the minimum speed is no option.
        found: list[SpeedOption] = []
        for k in range(len(rows)):
            usable = [sail_speed(r, rule) for r in rows[k:]]
            speeds = [v for v in usable if v is not None]
            if len(speeds) < len(usable):
                continue
            speed = min([crossing, *speeds])
            # Closing a row that buys no speed is no option (the fewer rows closed, the better).
            if speed < minimum or speed <= 0.0 or (found and speed <= found[-1].speed_kn):
                continue
            # The master sails the speed as printed: the passage is timed at it.
            passage = _passage_min(route, shown_speed_kn(speed, mode))
            at_crossing = _passage_min(route, crossing)
            found.append(
                SpeedOption(
                    [r.seat.label for r in rows[:k]],
                    speed,
                    passage,
                    None if passage is None else passage - at_crossing,  # type: ignore[operator]  # known passage, known crossing
                    any(r.status == "below_min" for r in rows[k:]),
                )
            )
            if speed >= crossing:
                break
        return found

    options = options_of(yellow_rule)
    # The other rule, always shown: under "close", the first option that keeps yellow rows open at the
    # minimum speed ("all rows open at ≤ 5 kn"); under "min_speed" its own list already holds the
    # options that close them.
    other = [o for o in options_of("min_speed") if o.opens_yellow_rows] if yellow_rule == "close" else []
    if not options:
        verdict: Verdict = "suspend"
        reason: SuspendReason | None = "above_top_band" if above_top else "no_open_row"
    else:
        verdict = "close_rows" if any(r.close_at_crossing for r in rows) else "sail"
        reason = None
    all_flags = sorted({f for r in rows for f in r.flags})
    return Briefing(
        hs,
        period,
        t1_s is None,
        crossing,
        route,
        rows,
        options + other[:1],
        all_flags,
        verdict,
        reason,
        ceilings,
        mode,
        yellow_rule,
    )
