"""HTTP load benchmark for `make bench` (scripts/bench.py imports `run`); run alone it prints a table.

wrk on loopback against a real `uvicorn safespeed.app:create_app` with several workers, on a private
PostgreSQL database (created on the server the tests use, 127.0.0.1:5432, and dropped afterwards;
SQLite if that server is unreachable), authenticated with a bearer token like a safety-management
system. Endpoints: POST /api/v1/estimate/chart (the live editor and SMS), GET /api/v1/vessels/{id}/chart
and, for throughput, the PDF sheet. Each is warmed first, so the per-process chart caches are hot:
that is the steady state the targets are about (a cold chart costs one engine run, see bench.py), and
the state in which the fast lane (safespeed/fast_lane.py) answers the two chart endpoints.

Environment: BENCH_HTTP_WORKERS (default 2, one per core here), BENCH_HTTP_SECONDS (default 10),
BENCH_HTTP_CONNECTIONS (default 16)."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import httpx
from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

REPOSITORY = Path(__file__).resolve().parents[1]
WORKERS = int(os.environ.get("BENCH_HTTP_WORKERS", "2"))
SECONDS = int(os.environ.get("BENCH_HTTP_SECONDS", "10"))
CONNECTIONS = int(os.environ.get("BENCH_HTTP_CONNECTIONS", "16"))
POSTGRES_ADMIN_URL = os.environ.get("SAFESPEED_TEST_POSTGRES_URL") or "postgresql+psycopg://postgres@127.0.0.1:5432/test"
SECRET_KEY = "bench-secret-key-that-is-long-enough-0123456789"
TARGET_RPS, TARGET_P99_S = 1000.0, 0.050

VESSEL = {
    "name": "Exship One",
    "registration_number": "123-4567",
    "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0},
    "seat_rows": [{"label": f"row {i + 1}", "seats": 6, "position": {"ref": "ss", "value": ss}}
                  for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))],
}
ESTIMATE = {"particulars": VESSEL["particulars"], "seat_rows": VESSEL["seat_rows"]}


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@contextmanager
def _database() -> Iterator[tuple[str, str]]:
    """(url, description) of a new, migrated database, dropped afterwards."""
    from safespeed.db import migrate
    from safespeed.settings import Settings

    name = f"safespeed_bench_{uuid.uuid4().hex[:10]}"
    admin = create_engine(POSTGRES_ADMIN_URL, isolation_level="AUTOCOMMIT", connect_args={"connect_timeout": 3})
    try:
        with admin.connect() as connection:
            connection.execute(text(f'CREATE DATABASE "{name}"'))
    except Exception:  # noqa: BLE001 - no PostgreSQL here: say so and measure on SQLite
        admin.dispose()
        directory = tempfile.mkdtemp(prefix="safespeed-bench-")
        url = f"sqlite:///{directory}/bench.db"
        migrate(Settings(environment="test", secret_key=SECRET_KEY, database_url=url))
        try:
            yield url, "SQLite (PostgreSQL unreachable)"
        finally:
            shutil.rmtree(directory, ignore_errors=True)
        return
    url = make_url(POSTGRES_ADMIN_URL).set(database=name).render_as_string(hide_password=False)
    try:
        migrate(Settings(environment="test", secret_key=SECRET_KEY, database_url=url))
        yield url, "PostgreSQL"
    finally:
        with admin.connect() as connection:
            connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


def _seed(url: str) -> str:
    from safespeed.accounts.service import create_organisation, create_token
    from safespeed.db import make_engine, make_session_factory

    engine = make_engine(url)
    with make_session_factory(engine)() as db:
        org = create_organisation(db, "Bench Ferry", "operator")
        _, secret = create_token(db, None, org, "bench", "editor")
        db.commit()
    engine.dispose()
    return secret


@contextmanager
def _server(url: str, workers: int) -> Iterator[str]:
    port = _free_port()
    env = {**os.environ, "SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": SECRET_KEY}
    command = [sys.executable, "-m", "uvicorn", "safespeed.app:create_app", "--factory", "--host", "127.0.0.1",
               "--port", str(port), "--workers", str(workers), "--log-level", "warning", "--no-access-log"]
    log = tempfile.TemporaryFile()
    process = subprocess.Popen(command, cwd=REPOSITORY, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                if httpx.get(f"{base}/readyz", timeout=1).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if process.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                raise RuntimeError(f"uvicorn did not start:\n{log.read().decode(errors='replace')}")
            time.sleep(0.2)
        yield base, lambda: _group_cpu_seconds(process.pid)
    finally:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def _group_cpu_seconds(group: int) -> float:
    """CPU time (user + system) of every process in the server's process group, from /proc."""
    ticks = os.sysconf("SC_CLK_TCK")
    total = 0
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue  # the process ended meanwhile
        if int(fields[2]) == group:  # field 5, pgrp (fields here start at field 3, state)
            total += int(fields[11]) + int(fields[12])  # utime, stime
    return total / ticks


_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "m": 60.0}


def _seconds(value: str) -> float:
    number, unit = re.fullmatch(r"([\d.]+)(us|ms|s|m)", value).groups()
    return float(number) * _UNITS[unit]


def _wrk(url: str, token: str, seconds: int, connections: int, body: dict | None = None) -> dict[str, float]:
    """requests/s, p50, p99 (seconds) and errors (socket errors + non-2xx) of one wrk run."""
    with tempfile.NamedTemporaryFile("w", suffix=".lua", delete=False) as script:
        script.write(f'wrk.headers["Authorization"] = "Bearer {token}"\n')
        if body is not None:
            script.write('wrk.method = "POST"\nwrk.headers["Content-Type"] = "application/json"\n')
            script.write(f"wrk.body = {json.dumps(json.dumps(body))}\n")
    try:
        out = subprocess.run(["wrk", "-t", "2", "-c", str(connections), "-d", f"{seconds}s", "--timeout", "30s", "--latency", "-s", script.name, url],
                             capture_output=True, text=True, check=True, timeout=seconds + 60).stdout
    finally:
        os.unlink(script.name)
    rps = float(re.search(r"Requests/sec:\s+([\d.]+)", out).group(1))
    p50 = _seconds(re.search(r"^\s+50%\s+(\S+)", out, re.M).group(1))
    p99 = _seconds(re.search(r"^\s+99%\s+(\S+)", out, re.M).group(1))
    errors = 0
    socket_errors = re.search(r"Socket errors: connect (\d+), read (\d+), write (\d+), timeout (\d+)", out)
    if socket_errors:
        errors += sum(int(n) for n in socket_errors.groups())
    non_2xx = re.search(r"Non-2xx or 3xx responses: (\d+)", out)
    if non_2xx:
        errors += int(non_2xx.group(1))
    return {"rps": rps, "p50": p50, "p99": p99, "errors": errors}


def measure() -> tuple[str, list[tuple[str, dict[str, float]]]]:
    if shutil.which("wrk") is None:
        raise RuntimeError("wrk is not installed (scripts/install-system-deps.sh installs it)")
    with _database() as (url, backend):
        token = _seed(url)
        with _server(url, WORKERS) as (base, server_cpu):
            headers = {"Authorization": f"Bearer {token}"}
            vessel = httpx.post(f"{base}/api/v1/vessels", json=VESSEL, headers=headers, timeout=30).json()
            chart_url = f"{base}/api/v1/vessels/{vessel['id']}/chart"
            pdf_url = f"{chart_url}.pdf?lang=ja"
            # Warm every worker's caches (connections land on workers unevenly, so ask a few times).
            for _ in range(4 * WORKERS):
                assert httpx.get(chart_url, headers=headers, timeout=30).status_code == 200
                assert httpx.post(f"{base}/api/v1/estimate/chart", json=ESTIMATE, headers=headers, timeout=30).status_code == 200
            pdf = httpx.get(pdf_url, headers=headers, timeout=60)
            assert pdf.status_code == 200 and pdf.content.startswith(b"%PDF"), pdf.text[:200]
            def timed_wrk(*args) -> dict[str, float]:
                # The server's own CPU per request says what the load costs, however busy the machine.
                before = server_cpu()
                result = _wrk(*args)
                requests = result["rps"] * SECONDS
                result["cpu_ms"] = (server_cpu() - before) / requests * 1000 if requests else float("nan")
                return result

            results = [
                ("POST /api/v1/estimate/chart", timed_wrk(f"{base}/api/v1/estimate/chart", token, SECONDS, CONNECTIONS, ESTIMATE)),
                ("GET /api/v1/vessels/{id}/chart", timed_wrk(chart_url, token, SECONDS, CONNECTIONS)),
                ("GET /api/v1/vessels/{id}/chart.pdf", timed_wrk(pdf_url, token, SECONDS, max(2, WORKERS * 2))),
            ]
    return f"{backend}, {WORKERS} uvicorn workers, wrk {CONNECTIONS} connections, {SECONDS} s each", results


def run() -> list[tuple[str, float, str]]:
    """Rows for bench.py: latencies in seconds; rates end in '(req/s)' and counts in '(count)'."""
    _, results = measure()
    rows: list[tuple[str, float, str]] = []
    for endpoint, r in results:
        chart = "chart.pdf" not in endpoint
        name = f"{endpoint}, {WORKERS} workers"
        rows += [
            (f"HTTP {name} (req/s)", r["rps"], f"≥ {TARGET_RPS:.0f}" if chart else "reported"),
            (f"HTTP {name} p50", r["p50"], "—"),
            (f"HTTP {name} p99", r["p99"], f"< {TARGET_P99_S * 1000:.0f} ms" if chart else "—"),
            (f"HTTP {name} errors (count)", float(r["errors"]), "0"),
            (f"HTTP {name} server CPU per request", r["cpu_ms"] / 1000, "—"),
        ]
    return rows


def main() -> None:
    setup, results = measure()
    print(f"HTTP load on loopback: {setup}; load average before: {os.getloadavg()[0]:.1f}")
    print(f"{'endpoint':38} {'req/s':>9} {'p50 ms':>8} {'p99 ms':>8} {'errors':>7} {'CPU ms/req':>10}  target")
    for name, r in results:
        target = "reported" if "chart.pdf" in name else f"≥ {TARGET_RPS:.0f} req/s, p99 < {TARGET_P99_S * 1000:.0f} ms, 0 errors"
        print(f"{name:38} {r['rps']:9.1f} {r['p50'] * 1000:8.2f} {r['p99'] * 1000:8.2f} {r['errors']:7d} {r['cpu_ms']:10.2f}  {target}")
    print(f"load average after: {os.getloadavg()[0]:.1f} (the machine's {os.cpu_count()} cores are shared with wrk and anything else running)")


if __name__ == "__main__":
    main()
