"""Recording benchmarks for `make bench` (scripts/bench.py imports `run`); run alone it prints the same lines.

- A one-hour, 100 Hz, three-axis phyphox zip with a location track (generated as the tests generate
  theirs), parsed and analysed in this process.
- A 50 MB upload against the real server (uvicorn, one process: the embedded default, where a blocked
  event loop would show) on a private PostgreSQL database (SQLite if unreachable), while a second client
  asks for the vessel list every 50 ms (the upload is sent by curl, another process): how long the upload takes, and how long the list takes meanwhile
  against the same list when the server is idle. Latencies depend on the shared machine's load (printed)."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the tests' recording generator

from bench import HULL  # noqa: E402
from bench_http import SECRET_KEY, _database, _free_port, _seed, _server, _uvicorn, _vessel  # noqa: E402

from safespeed.analysis import Conditions, parse_recording  # noqa: E402
from safespeed.analysis.analyse import analyse  # noqa: E402
from tests.recordings import synth  # noqa: E402

UPLOAD_BYTES = 50_000_000
POLL_S = 0.05


def analyse_one_hour() -> tuple[str, float, str]:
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
    return (f"recording 1 h × 100 Hz × 3 axes ({len(data) / 2**20:.0f} MiB zip), parse + analyse", times[1], "≤ 5 s")


def _list_latencies(client: httpx.Client, keep_going) -> list[float]:
    latencies = []
    while keep_going():
        start = time.perf_counter()
        assert client.get("/api/v1/vessels").status_code == 200
        latencies.append(time.perf_counter() - start)
        time.sleep(POLL_S)
    return latencies


def upload_while_listing() -> list[tuple[str, float, str]]:
    data = synth.long_phyphox_csv(UPLOAD_BYTES)
    with _database() as (url, backend):
        token = _seed(url)
        port = _free_port()
        env = {"SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": SECRET_KEY}
        with _server(_uvicorn("safespeed.app:create_app", port, 1, "--factory"), env, "/readyz", port) as (base, _cpu):
            headers = {"Authorization": f"Bearer {token}"}
            vessel_id = _vessel(base, headers, "Upload Maru")
            with httpx.Client(base_url=base, headers=headers, timeout=60) as poller:
                idle_until = time.monotonic() + 3
                idle = _list_latencies(poller, lambda: time.monotonic() < idle_until)
                # The upload from another process (curl), so that the poller's latencies are the server's
                # and not this process's GIL while it encodes 50 MB.
                with tempfile.TemporaryDirectory() as directory:
                    path = Path(directory) / "long.csv"
                    path.write_bytes(data)
                    start = time.perf_counter()
                    upload = subprocess.Popen(
                        ["curl", "-sS", "-o", "/dev/null", "-w", "%{http_code}", "-H", f"Authorization: Bearer {token}",
                         "-F", f"file=@{path};type=text/csv", "-F", "seat_row=row 1", "-F", "speed_kn=24", "-F", "hs_m=1.0",
                         f"{base}/api/v1/vessels/{vessel_id}/recordings"], stdout=subprocess.PIPE, text=True)
                    during = _list_latencies(poller, lambda: upload.poll() is None)
                    status = upload.communicate(timeout=300)[0]
                    seconds = time.perf_counter() - start
            assert status == "201", status
    load = os.getloadavg()[0]
    size = f"{len(data) / 1e6:.0f} MB"
    return [
        (f"upload of a {size} phyphox CSV → 201, one server process ({backend}, load {load:.1f})", seconds, "—"),
        (f"  GET /vessels during the upload, median of {len(during)}", statistics.median(during), "≈ idle"),
        ("  GET /vessels during the upload, slowest", max(during), "≤ 1 s: not blocked"),
        (f"  GET /vessels with the server idle, median of {len(idle)}", statistics.median(idle), "—"),
        ("  GET /vessels with the server idle, slowest", max(idle), "—"),
    ]


def run() -> list[tuple[str, float, str]]:
    return [analyse_one_hour(), *upload_while_listing()]


if __name__ == "__main__":
    for name, seconds, target in run():
        print(f"{name}  {seconds * 1000:9.1f} ms  {target}")
