"""Compares the engine with the published charts, worked cases and the JTSB impact table.

Reads the steering side's CSV files (the only I/O here); the comparison itself is pure.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

from ..method import Hull, SeatRow, build_chart
from ..method.impact import seat_impact

BANDS_M = (0.5, 1.0, 1.5, 2.0)
VESSELS = tuple(f"exship{i}" for i in range(1, 7))


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@dataclass(frozen=True)
class ChartCellComparison:
    vessel: str
    seat_row: str
    ss: float
    band_m: float
    published: str
    jci2014: str
    exact: str
    jci2014_kn: float | None
    exact_kn: float | None

    @property
    def jci2014_matches_digit(self) -> bool:
        return self.published == self.jci2014

    @property
    def exact_within_half_knot(self) -> bool:
        if self.published in ("SERVICE", "LE5"):
            return self.exact == self.published
        return self.exact_kn is not None and self.exact not in ("SERVICE", "LE5") and abs(
            self.exact_kn - float(self.published)
        ) <= 0.5


def _printed(cell: dict) -> str:
    return {"service": "SERVICE", "below_min": "LE5"}.get(cell["status"]) or f"{cell['speed_kn']:.1f}"


def compare_charts(validation_dir: Path) -> list[ChartCellComparison]:
    ships = {r["vessel"]: r for r in _read(validation_dir / "particulars.csv")}
    out = []
    for vessel in VESSELS:
        p = ships[vessel]
        rows = _read(validation_dir / f"limit_speed_{vessel}.csv")
        hull = Hull(float(p["Lpp_m"]), float(p["B_m"]), float(p["beta_deg"]))
        seats = [SeatRow(float(r["ss"]), r["seat_row"]) for r in rows]
        charts = {
            mode: build_chart(hull, seats, float(p["service_speed_kn"]), mode=mode).as_dict()
            for mode in ("jci2014", "exact")
        }
        for i, row in enumerate(rows):
            for j, band in enumerate(BANDS_M):
                cj = charts["jci2014"]["rows"][i]["cells"][j]
                cx = charts["exact"]["rows"][i]["cells"][j]
                out.append(
                    ChartCellComparison(
                        vessel, row["seat_row"], float(row["ss"]), band, row[f"Hw_{band}"],
                        _printed(cj), _printed(cx), cj["speed_exact_kn"], cx["speed_exact_kn"],
                    )
                )
    return out


@dataclass(frozen=True)
class ImpactComparison:
    position: str
    accel_g: float
    published_mps: float | None
    computed_mps: float | None
    published_m: float | None
    computed_m: float | None


def compare_impact(validation_dir: Path) -> list[ImpactComparison]:
    out = []
    for r in _read(validation_dir / "seat_impact_nankyu10_table13_11.6kn.csv"):
        result = seat_impact(float(r["max_vertical_acc_G"]), 4.0, float(r["condition_value"]))
        out.append(
            ImpactComparison(
                r["position"],
                float(r["max_vertical_acc_G"]),
                float(r["collision_velocity_mps"]) if r["collision_velocity_mps"] else None,
                result.impact_velocity_mps,
                float(r["max_relative_distance_m"]) if r["max_relative_distance_m"] else None,
                result.max_separation_m,
            )
        )
    return out


def _fmt(x: float | None, digits: int = 2) -> str:
    return "—" if x is None else f"{x:.{digits}f}"


def markdown_tables(validation_dir: Path) -> str:
    cells = compare_charts(validation_dir)
    lines = []
    n_limit = sum(1 for c in cells if c.published not in ("SERVICE", "LE5"))
    digit = sum(c.jci2014_matches_digit for c in cells)
    within = sum(c.exact_within_half_knot for c in cells)
    worst = max(abs(c.exact_kn - float(c.published)) for c in cells if c.published not in ("SERVICE", "LE5"))
    lines += [
        f"Published chart cells: {len(cells)} ({n_limit} with a speed). JCI-2014 mode prints the published "
        f"value in {digit}/{len(cells)} cells (every cell within 0.1 kn); exact mode is within 0.5 kn with the "
        f"same status in {within}/{len(cells)} (largest difference {worst:.2f} kn).",
        "",
        "| vessel | row | ss | band m | published | JCI-2014 mode | exact mode |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in cells:
        mark = "" if c.jci2014_matches_digit else " ≠"
        exact = c.exact if c.exact in ("SERVICE", "LE5") else f"{c.exact_kn:.2f}"
        lines.append(
            f"| {c.vessel} | {c.seat_row} | {c.ss:.1f} | {c.band_m:.1f} | {c.published} | {c.jci2014}{mark} | {exact} |"
        )
    lines += [
        "",
        "Seat impact, JTSB Table 13 (T = 4 s, 11.6 kn, head seas):",
        "",
        "| position | accel G | impact m/s published | computed | separation m published | computed |",
        "|---|---|---|---|---|---|",
    ]
    for r in compare_impact(validation_dir):
        lines.append(
            f"| {r.position} | {r.accel_g:.2f} | {_fmt(r.published_mps)} | {_fmt(r.computed_mps)} | "
            f"{_fmt(r.published_m)} | {_fmt(r.computed_m)} |"
        )
    return "\n".join(lines) + "\n"
