"""`make bench`: prints timings of the engine (and of the other parts as they register here).

Numbers, not a pass/fail test: the targets are printed beside them for a reader to compare.
"""

from __future__ import annotations

import importlib
import statistics
import time
from typing import Callable

import numpy as np

from safespeed.method import ChartRequest, Hull, SeatRow, build_chart, build_charts, vertical_acceleration

HULL = Hull(20.0, 4.0, 12.5)  # validation vessel exship1
SEATS_12 = [SeatRow(7.8 - 0.2 * i, str(i + 1)) for i in range(12)]
BANDS_5 = (0.5, 1.0, 1.5, 2.0, 2.5)

# Other benchmark modules (PDF, HTTP load) expose `run() -> list[tuple[str, float, str]]`.
EXTRA_BENCHMARKS = ("bench_pdf", "bench_http", "bench_events")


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


def reissue_fleet_cpu_s(n_vessels: int = 10_000) -> float:
    """CPU seconds to re-issue a fleet's charts (six rows × four bands, with seat impact) in one batch."""
    rng = np.random.default_rng(2026)
    requests = []
    for _ in range(n_vessels):
        lpp = rng.uniform(13, 25)
        seats = [SeatRow(float(ss)) for ss in np.sort(rng.uniform(4, 8, 6))[::-1]]
        requests.append(ChartRequest(Hull(lpp, lpp / rng.uniform(3, 6), rng.uniform(10, 30)), seats, rng.uniform(20, 45)))
    start = time.process_time()
    build_charts(requests)
    return time.process_time() - start


def engine_benchmarks() -> list[tuple[str, float, str]]:
    speeds = np.linspace(0.0, 45.0, 100)[:, None, None]
    stations = np.linspace(0.0, 10.0, 101)[None, :, None]
    heights = np.linspace(0.05, 3.0, 50)[None, None, :]
    return [
        ("forward, one evaluation", timed(lambda: vertical_acceleration(HULL, 7.6, 25.0, 1.0), 7, 2000), "—"),
        (
            "exact chart, 12 rows × 5 bands (+ second table)",
            timed(lambda: build_chart(HULL, SEATS_12, 34.5, bands_m=BANDS_5, seat_impact=False), 7, 50),
            "≤ 5 ms",
        ),
        (
            "  the same with per-cell seat impact",
            timed(lambda: build_chart(HULL, SEATS_12, 34.5, bands_m=BANDS_5), 7, 50),
            "—",
        ),
        (
            "jci2014 chart, 12 rows × 5 bands (+ second table)",
            timed(lambda: build_chart(HULL, SEATS_12, 34.5, bands_m=BANDS_5, mode="jci2014", seat_impact=False), 7, 50),
            "—",
        ),
        (
            "grid 100 speeds × 101 stations × 50 heights",
            timed(lambda: vertical_acceleration(HULL, stations, speeds, heights), 5, 5),
            "≤ 50 ms",
        ),
        ("re-issue 10,000 vessels' charts, CPU time (batch)", reissue_fleet_cpu_s(), "≤ 10 s"),
    ]


def main() -> None:
    rows = engine_benchmarks()
    for name in EXTRA_BENCHMARKS:
        rows.extend(importlib.import_module(name).run())
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark'.ljust(width)}  {'median':>12}  target")
    for name, seconds, target in rows:
        # Rows are seconds unless their name says it is a rate or a count (bench_http).
        if name.endswith("(req/s)"):
            shown = f"{seconds:9.1f} /s "
        elif name.endswith("(count)"):
            shown = f"{seconds:9.0f}    "
        else:
            shown = f"{seconds * 1000:9.3f} ms"
        print(f"{name.ljust(width)}  {shown}  {target}")


if __name__ == "__main__":
    main()
