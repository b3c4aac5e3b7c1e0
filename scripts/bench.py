"""`make bench`: prints timings of the engine (and of the other parts as they register here).

Numbers, not a pass/fail test: the targets are printed beside them for a reader to compare.
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from safespeed.method import ChartRequest, Hull, SeatRow, build_charts, vertical_acceleration

# The engine before the vectorised rewrite (issue 28), kept as the baseline the engine rows are timed
# against in the same run: tests/method/reference_engine/, which the product does not import.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.method import reference_engine as baseline

HULL = Hull(20.0, 4.0, 12.5)  # validation vessel exship1
SEATS_12 = [SeatRow(7.8 - 0.2 * i, str(i + 1)) for i in range(12)]
BANDS_5 = (0.5, 1.0, 1.5, 2.0, 2.5)

# Other benchmark modules (PDF, HTTP load) expose `run() -> list[tuple[str, float, str]]`.
EXTRA_BENCHMARKS = ("bench_pdf", "bench_http", "bench_events", "bench_recordings")


def timed(func: Callable[[], object], repeat: int, number: int) -> float:
    """Median seconds per call over `repeat` batches of `number` calls, after a warm-up call."""
    func()
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            func()
        samples.append((time.perf_counter() - start) / number)
    return statistics.median(samples)


def reissue_fleet_cpu_s(n_vessels: int = 10_000, engine=None) -> float:
    """CPU seconds to re-issue a fleet's charts (six rows × four bands, with seat impact) in one batch."""
    rng = np.random.default_rng(2026)
    requests = []
    hull, request, seat = (
        (Hull, ChartRequest, SeatRow) if engine is None else (engine.Hull, engine.ChartRequest, engine.SeatRow)
    )
    for _ in range(n_vessels):
        lpp = rng.uniform(13, 25)
        seats = [seat(float(ss)) for ss in np.sort(rng.uniform(4, 8, 6))[::-1]]
        requests.append(request(hull(lpp, lpp / rng.uniform(3, 6), rng.uniform(10, 30)), seats, rng.uniform(20, 45)))
    start = time.process_time()
    (build_charts if engine is None else engine.build_charts)(requests)
    return time.process_time() - start


def _chart(engine, **options) -> Callable[[], object]:
    hull = engine.Hull(20.0, 4.0, 12.5)
    seats = [engine.SeatRow(seat.ss, seat.label) for seat in SEATS_12]
    return lambda: engine.build_chart(hull, seats, 34.5, bands_m=BANDS_5, **options)


def engine_benchmarks() -> list[tuple]:
    """Rows (name, seconds, target[, baseline seconds]): the engine's, beside the baseline's in this run."""
    speeds = np.linspace(0.0, 45.0, 100)[:, None, None]
    stations = np.linspace(0.0, 10.0, 101)[None, :, None]
    heights = np.linspace(0.05, 3.0, 50)[None, None, :]
    import safespeed.method as engine

    def side_by_side(options: dict, repeat: int = 7, number: int = 50) -> tuple[float, float]:
        return timed(_chart(engine, **options), repeat, number), timed(
            _chart(baseline, **options), repeat, max(number // 5, 1)
        )

    exact, exact_base = side_by_side({"seat_impact": False})
    impact, impact_base = side_by_side({})
    jci, jci_base = side_by_side({"mode": "jci2014", "seat_impact": False})
    return [
        ("forward, one evaluation", timed(lambda: vertical_acceleration(HULL, 7.6, 25.0, 1.0), 7, 2000), "—"),
        (
            "exact chart, 12 rows × 5 bands (+ second table)",
            exact,
            f"≤ 1 ms (≥ 10× baseline: {exact_base / exact:.1f}×)",
            exact_base,
        ),
        ("  the same with per-cell seat impact", impact, f"— ({impact_base / impact:.1f}×)", impact_base),
        ("jci2014 chart, 12 rows × 5 bands (+ second table)", jci, f"≤ 1 ms ({jci_base / jci:.1f}×)", jci_base),
        (
            "grid 100 speeds × 101 stations × 50 heights",
            timed(lambda: vertical_acceleration(HULL, stations, speeds, heights), 5, 5),
            "≤ 50 ms",
        ),
        (
            "re-issue 10,000 vessels' charts, CPU time (batch)",
            reissue_fleet_cpu_s(),
            "≤ 3 s",
            reissue_fleet_cpu_s(engine=baseline),
        ),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--engine", action="store_true", help="only the engine's rows (no PDF, HTTP, events)")
    rows = engine_benchmarks()
    if not parser.parse_args().engine:
        for name in EXTRA_BENCHMARKS:
            rows.extend(importlib.import_module(name).run())
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark'.ljust(width)}  {'median':>12}  {'baseline':>12}  target")
    for name, seconds, target, *base in rows:
        # Rows are seconds unless their name says it is a rate or a count (bench_http).
        if name.endswith("(req/s)"):
            shown = f"{seconds:9.1f} /s "
        elif name.endswith("(count)"):
            shown = f"{seconds:9.0f}    "
        else:
            shown = f"{seconds * 1000:9.3f} ms"
        baseline_shown = f"{base[0] * 1000:9.3f} ms" if base else " " * 12
        print(f"{name.ljust(width)}  {shown}  {baseline_shown}  {target}")


if __name__ == "__main__":
    main()
