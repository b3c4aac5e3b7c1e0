"""A 50 MB upload does not block other requests: the real server (uvicorn, one process) on a private
PostgreSQL database, one client uploading while another keeps asking for the vessel list.
Bounded: one upload, polls every 50 ms until it is answered (at most 120 s)."""

from __future__ import annotations

import os
import secrets
import subprocess
import sys
import threading
import time

import httpx
import pytest

from tests.browser.conftest import _cli, _free_port
from tests.conftest import private_postgres_database

from . import synth

PASSWORD = "upload-test-" + secrets.token_hex(6)


@pytest.fixture(scope="module")
def live_server(tmp_path_factory):
    with private_postgres_database() as url:
        port = _free_port()
        env = {**os.environ, "SAFESPEED_DATABASE_URL": url, "SAFESPEED_ENVIRONMENT": "test",
               "SAFESPEED_SECRET_KEY": secrets.token_hex(32), "SAFESPEED_SESSION_COOKIE_SECURE": "false",
               "SAFESPEED_DEMO_PASSWORD": PASSWORD}
        _cli(env, "migrate")
        _cli(env, "seed-demo")
        log = tmp_path_factory.mktemp("upload") / "server.log"
        with log.open("w") as out:
            proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "safespeed.app:create_app", "--factory",
                                     "--host", "127.0.0.1", "--port", str(port)], env=env, stdout=out, stderr=subprocess.STDOUT)
        base = f"http://127.0.0.1:{port}"
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    if httpx.get(f"{base}/readyz", timeout=2).status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                assert proc.poll() is None and time.monotonic() < deadline, log.read_text()
                time.sleep(0.2)
            yield base
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()


def _login(base: str) -> httpx.Client:
    client = httpx.Client(base_url=base, timeout=120)
    response = client.post("/api/v1/auth/login", json={"email": "operator@demo.example", "password": PASSWORD})
    assert response.status_code == 200, response.text
    client.headers["X-CSRF-Token"] = response.json()["csrf_token"]
    return client


def test_a_50_mb_upload_does_not_block_other_requests(live_server):
    data = synth.long_phyphox_csv(50_000_000)
    assert len(data) >= 50_000_000
    uploader, poller = _login(live_server), _login(live_server)
    vessel_id = poller.get("/api/v1/vessels").json()["items"][0]["id"]
    result: dict = {}

    def upload() -> None:
        start = time.perf_counter()
        result["response"] = uploader.post(f"/api/v1/vessels/{vessel_id}/recordings",
                                           files={"file": ("long.csv", data, "text/csv")},
                                           data={"seat_row": "1", "speed_kn": "24", "hs_m": "1.0"})
        result["seconds"] = time.perf_counter() - start

    thread = threading.Thread(target=upload)
    thread.start()
    latencies = []
    deadline = time.monotonic() + 120
    while thread.is_alive() and time.monotonic() < deadline:
        start = time.perf_counter()
        assert poller.get("/api/v1/vessels").status_code == 200
        latencies.append(time.perf_counter() - start)
        time.sleep(0.05)
    thread.join(timeout=5)
    response = result["response"]
    assert response.status_code == 201, response.text[:500]
    assert response.json()["duration_s"] > 3000
    # The upload took seconds; the list was answered all along. 2 s: this machine's two cores are shared
    # (load ~15 when measured), where a list answers in 0.1–0.5 s; with the analysis in a thread of the
    # server process instead, the GIL-holding CSV reader stalled the loop for ~4 s.
    assert result["seconds"] > 2.0 and len(latencies) >= 10
    assert max(latencies) < 2.0, f"slowest {max(latencies):.2f} s while the upload took {result['seconds']:.1f} s"
    latencies.sort()
    print(f"upload {result['seconds']:.1f} s; {len(latencies)} list requests meanwhile, median "
          f"{latencies[len(latencies) // 2] * 1000:.0f} ms, slowest {latencies[-1] * 1000:.0f} ms")
    uploader.close()
    poller.close()
