"""Recording benchmark for `make bench` (scripts/bench.py imports `run`): a one-hour, 100 Hz, three-axis
phyphox CSV with a location track (generated as the tests generate theirs), parsed and analysed.
Run alone it prints the same lines."""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the tests' recording generator

from bench import HULL  # noqa: E402

from safespeed.analysis import Conditions, parse_recording  # noqa: E402
from safespeed.analysis.analyse import analyse  # noqa: E402
from tests.recordings import synth  # noqa: E402


def run() -> list[tuple[str, float, str]]:
    s = synth.crossing(100, 3600, tilt_deg=40, turn_deg=30, noise_g=0.01, vibration=((45.0, 0.2),),
                       speed_steps=((1200.0, 18.0), (2400.0, 26.0), (3600.0, 30.0)))
    data = synth.phyphox_zip(s)
    conditions = Conditions(HULL, 7.6, hs_m=1.0)
    times = []
    for _ in range(3):
        start = time.perf_counter()
        analyse(parse_recording(data, "crossing.zip"), conditions)
        times.append(time.perf_counter() - start)
    times.sort()
    return [(f"recording 1 h × 100 Hz × 3 axes ({len(data) / 2**20:.0f} MiB zip), parse + analyse", times[1], "≤ 5 s")]


if __name__ == "__main__":
    for name, seconds, target in run():
        print(f"{name}  {seconds * 1000:9.1f} ms  {target}")
