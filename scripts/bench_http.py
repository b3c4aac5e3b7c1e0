"""HTTP load benchmark for `make bench` (scripts/bench.py imports `run`); run alone it prints a table.

wrk on loopback against real uvicorn servers, authenticated with a bearer token like a
safety-management system, measured in one run and printed side by side:
- the framework floor: a bare FastAPI `async def` route with a fixed small body (bench_floor.py);
- the two chart endpoints (GET /api/v1/vessels/{id}/chart, POST /api/v1/estimate/chart) on
  PostgreSQL (a private database on the server the tests use, dropped afterwards), warm caches;
- the same while 32 further connections download the PDFs of 32 different vessels (cold at first:
  the burst includes their renders);
- the cached PDF (200 from the cache, and 304) and a cold render (first download of a new vessel);
- the embedded default: `safespeed serve` with its defaults on SQLite, the chart GET.
Server CPU per request is read from /proc for the server's process group, so it says what a request
costs however busy the shared machine is; latencies do not (the load average is printed).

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
PDF_CLIENTS, PDF_VESSELS = 32, 32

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
def _server(command: list[str], env: dict[str, str], ready_path: str, port: int) -> Iterator[tuple[str, object]]:
    """A server started by `command` in its own process group; yields its base URL and a function
    giving the group's CPU seconds so far."""
    log = tempfile.TemporaryFile()
    process = subprocess.Popen(command, cwd=REPOSITORY, env={**os.environ, **env}, stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                if httpx.get(f"{base}{ready_path}", timeout=1).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if process.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                raise RuntimeError(f"the server did not start:\n{log.read().decode(errors='replace')}")
            time.sleep(0.2)
        yield base, lambda: _group_cpu_seconds(process.pid)
    finally:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def _safespeed() -> str:
    return str(Path(sys.executable).with_name("safespeed"))


def _uvicorn(app: str, port: int, workers: int, *extra: str) -> list[str]:
    """The floor's uvicorn, as `safespeed serve` runs the application's: no access log, and no proxy
    headers of uvicorn's own (the application reads X-Forwarded-* itself)."""
    return [sys.executable, "-m", "uvicorn", app, "--host", "127.0.0.1", "--port", str(port), "--workers", str(workers),
            "--log-level", "warning", "--no-access-log", "--no-proxy-headers", *extra]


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


def _wrk_script(token: str | None, body: dict | None = None, paths: list[str] | None = None,
                headers: dict[str, str] | None = None) -> str:
    lines = [f'wrk.headers["Authorization"] = "Bearer {token}"'] if token else []
    lines += [f"wrk.headers[{json.dumps(k)}] = {json.dumps(v)}" for k, v in (headers or {}).items()]
    if body is not None:
        lines += ['wrk.method = "POST"', 'wrk.headers["Content-Type"] = "application/json"', f"wrk.body = {json.dumps(json.dumps(body))}"]
    if paths:
        lines += ["paths = {" + ", ".join(json.dumps(p) for p in paths) + "}", "counter = 0",
                  "request = function() counter = counter + 1; return wrk.format(nil, paths[counter % #paths + 1]) end"]
    with tempfile.NamedTemporaryFile("w", suffix=".lua", delete=False) as script:
        script.write("\n".join(lines) + "\n")
    return script.name


def _wrk_start(url: str, script: str, seconds: int, connections: int) -> subprocess.Popen:
    return subprocess.Popen(["wrk", "-t", "2", "-c", str(connections), "-d", f"{seconds}s", "--timeout", "30s", "--latency",
                             "-s", script, url], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wrk_result(process: subprocess.Popen, script: str) -> dict[str, float]:
    """requests/s, p50, p99 (seconds) and errors (socket errors + non-2xx/3xx) of one wrk run."""
    out, err = process.communicate(timeout=SECONDS + 120)
    os.unlink(script)
    if process.returncode != 0:
        raise RuntimeError(f"wrk failed: {err}")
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


def _timed_wrk(server_cpu, url: str, script: str, connections: int) -> dict[str, float]:
    """One wrk run, with the server's CPU per request over it."""
    before = server_cpu()
    result = _wrk_result(_wrk_start(url, script, SECONDS, connections), script)
    requests = result["rps"] * SECONDS
    result["cpu_ms"] = (server_cpu() - before) / requests * 1000 if requests else float("nan")
    return result


def _warm(url: str, script: str) -> None:
    """Two seconds of the same load, not measured: every worker's connections, pools and lazy imports
    are made before the measured run (warm caches), as in a process that has been serving a while."""
    _wrk_result(_wrk_start(url, script, 2, CONNECTIONS), script)


def _vessel(base: str, headers: dict[str, str], name: str) -> str:
    response = httpx.post(f"{base}/api/v1/vessels", json={**VESSEL, "name": name}, headers=headers, timeout=60)
    assert response.status_code == 201, response.text
    return response.json()["id"]


def _floor() -> dict[str, float]:
    port = _free_port()
    command = _uvicorn("bench_floor:app", port, WORKERS, "--app-dir", str(REPOSITORY / "scripts"))
    with _server(command, {}, "/floor", port) as (base, server_cpu):
        _warm(f"{base}/floor", _wrk_script(None))
        return _timed_wrk(server_cpu, f"{base}/floor", _wrk_script(None), CONNECTIONS)


def _postgres_rows(url: str, backend: str) -> list[tuple[str, dict[str, float]]]:
    token = _seed(url)
    port = _free_port()
    env = {"SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": SECRET_KEY}
    command = [_safespeed(), "serve", "--no-migrate", "--workers", str(WORKERS), "--port", str(port)]
    with _server(command, env, "/readyz", port) as (base, server_cpu):
        headers = {"Authorization": f"Bearer {token}"}
        chart_path = f"/api/v1/vessels/{_vessel(base, headers, 'Exship One')}/chart"
        pdf_paths = [f"/api/v1/vessels/{_vessel(base, headers, f'Exship {i}')}/chart.pdf" for i in range(PDF_VESSELS)]
        for _ in range(4 * WORKERS):  # warm every worker (connections land on workers unevenly)
            assert httpx.get(f"{base}{chart_path}", headers=headers, timeout=30).status_code == 200
            assert httpx.post(f"{base}/api/v1/estimate/chart", json=ESTIMATE, headers=headers, timeout=30).status_code == 200
        # A new vessel's first download (chart computed, sheet rendered), measured while the renderers are
        # idle: after the PDF bursts below their queues hold tens of renders for minutes. On one kept-alive
        # connection, as a browser's: httpx.get() makes a client per call, whose SSL context alone costs
        # this client about 30 ms.
        cold_s = []
        with httpx.Client(base_url=base, headers=headers, timeout=60) as client:
            for i in range(5):
                path = f"/api/v1/vessels/{_vessel(base, headers, f'Cold {i}')}/chart.pdf"
                started = time.perf_counter()
                assert client.get(path).status_code == 200
                cold_s.append(time.perf_counter() - started)
        cold_s.sort()
        cold = {"rps": float("nan"), "p50": cold_s[2], "p99": cold_s[-1], "errors": 0, "cpu_ms": float("nan")}
        chart, estimate = f"{base}{chart_path}", f"{base}/api/v1/estimate/chart"
        _warm(chart, _wrk_script(token))
        _warm(estimate, _wrk_script(token, ESTIMATE))
        rows = [
            (f"GET /vessels/{{id}}/chart ({backend})", _timed_wrk(server_cpu, chart, _wrk_script(token), CONNECTIONS)),
            (f"POST /estimate/chart ({backend})", _timed_wrk(server_cpu, estimate, _wrk_script(token, ESTIMATE), CONNECTIONS)),
        ]
        # The same two while 32 connections download the PDFs of 32 vessels (never downloaded before).
        for name, target, script in (("GET /vessels/{id}/chart", chart, lambda: _wrk_script(token)),
                                     ("POST /estimate/chart", estimate, lambda: _wrk_script(token, ESTIMATE))):
            pdf_script = _wrk_script(token, paths=pdf_paths if name.startswith("GET") else list(reversed(pdf_paths)))
            pdfs = _wrk_start(base + pdf_paths[0], pdf_script, SECONDS, PDF_CLIENTS)
            measured = _timed_wrk(server_cpu, target, script(), CONNECTIONS)
            downloads = {**_wrk_result(pdfs, pdf_script), "cpu_ms": float("nan")}  # the server's CPU is shared by both
            rows.append((f"{name}, {PDF_CLIENTS} PDF clients", measured))
            rows.append((f"  the PDF downloads meanwhile", downloads))
        # Cached PDFs: 200 from the cache, and 304 for a client that has it. The renders the burst
        # queued finish first (each worker renders each sheet once).
        for _ in range(2 * WORKERS):
            pdf = httpx.get(base + pdf_paths[0], headers=headers, timeout=600)
        rows.append(("GET chart.pdf, cached, 200", _timed_wrk(server_cpu, base + pdf_paths[0], _wrk_script(token), CONNECTIONS)))
        not_modified = _wrk_script(token, headers={"If-None-Match": pdf.headers["etag"]})
        rows.append(("GET chart.pdf, cached, 304", _timed_wrk(server_cpu, base + pdf_paths[0], not_modified, CONNECTIONS)))
        rows.append(("GET chart.pdf, cold (median of 5)", cold))
    return rows


def _embedded_default() -> dict[str, float]:
    """`safespeed serve` as `make run` gives it: its defaults (SQLite, one worker), a bearer token."""
    directory = tempfile.mkdtemp(prefix="safespeed-bench-embedded-")
    try:
        url = f"sqlite:///{directory}/safespeed.db"
        port = _free_port()
        env = {"SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test", "SAFESPEED_SECRET_KEY": SECRET_KEY}
        command = [_safespeed(), "serve", "--port", str(port)]
        with _server(command, env, "/readyz", port) as (base, server_cpu):
            token = _seed(url)
            headers = {"Authorization": f"Bearer {token}"}
            chart = f"{base}/api/v1/vessels/{_vessel(base, headers, 'Embedded')}/chart"
            for _ in range(4):
                assert httpx.get(chart, headers=headers, timeout=30).status_code == 200
            _warm(chart, _wrk_script(token))
            return _timed_wrk(server_cpu, chart, _wrk_script(token), CONNECTIONS)
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def measure() -> tuple[str, list[tuple[str, dict[str, float]]]]:
    if shutil.which("wrk") is None:
        raise RuntimeError("wrk is not installed (scripts/install-system-deps.sh installs it)")
    load_before = os.getloadavg()[0]
    rows = [("bare FastAPI async route (floor)", _floor())]
    with _database() as (url, backend):
        rows += _postgres_rows(url, backend)
    rows.append(("GET /vessels/{id}/chart, `safespeed serve` defaults (SQLite, 1 worker)", _embedded_default()))
    setup = (f"{WORKERS} uvicorn workers (the embedded default: 1), wrk {CONNECTIONS} connections, {SECONDS} s each; "
             f"load average {load_before:.1f} before, {os.getloadavg()[0]:.1f} after on {os.cpu_count()} shared cores")
    return setup, rows


TARGETS = {
    "GET /vessels/{id}/chart (PostgreSQL)": "CPU ≤ 3× floor, p99 < 25 ms, 0 errors",
    "POST /estimate/chart (PostgreSQL)": "CPU ≤ 3× floor, p99 < 25 ms, 0 errors",
    "GET /vessels/{id}/chart, 32 PDF clients": "p99 < 50 ms",
    "POST /estimate/chart, 32 PDF clients": "p99 < 50 ms",
    "GET chart.pdf, cached, 200": "≥ 100 req/s",
    "GET chart.pdf, cached, 304": "≥ 100 req/s",
    "GET chart.pdf, cold (median of 5)": "≤ 0.3 s",
    "GET /vessels/{id}/chart, `safespeed serve` defaults (SQLite, 1 worker)": "p99 < 50 ms, 0 errors",
}


def run() -> list[tuple[str, float, str]]:
    """Rows for bench.py: latencies in seconds; rates end in '(req/s)' and counts in '(count)'."""
    _, results = measure()
    rows: list[tuple[str, float, str]] = []
    for name, r in results:
        target = TARGETS.get(name, "—")
        rows += [
            (f"HTTP {name} (req/s)", r["rps"], target),
            (f"HTTP {name} p50", r["p50"], "—"),
            (f"HTTP {name} p99", r["p99"], "—"),
            (f"HTTP {name} errors (count)", float(r["errors"]), "0"),
            (f"HTTP {name} server CPU per request", r["cpu_ms"] / 1000, "—"),
        ]
    return rows


def main() -> None:
    setup, results = measure()
    floor_cpu = results[0][1]["cpu_ms"]
    print(f"HTTP load on loopback: {setup}")
    print(f"{'endpoint':72} {'req/s':>8} {'p50 ms':>8} {'p99 ms':>8} {'errors':>6} {'CPU ms/req':>10} {'× floor':>7}  target")
    for name, r in results:
        ratio = r["cpu_ms"] / floor_cpu if floor_cpu else float("nan")
        print(f"{name:72} {r['rps']:8.1f} {r['p50'] * 1000:8.2f} {r['p99'] * 1000:8.2f} {r['errors']:6d} "
              f"{r['cpu_ms']:10.3f} {ratio:7.2f}  {TARGETS.get(name, '')}")


if __name__ == "__main__":
    main()
