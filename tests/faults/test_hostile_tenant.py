"""The third attacker pass (issue 26), scripted: one organisation attacks with everything at once against
`uvicorn --workers 2` on PostgreSQL — a webhook receiver that trickles its answer, zip bombs, grid bombs,
a flood of stateless PDFs and "send again" on the delivery in flight — while another organisation logs
in, reads its chart and its briefing. Bounded (ATTACK_S), loopback only.

The other organisation keeps every p99 under P99_LIMIT_S and gets no 5xx;
the attacker gets refusals (4xx), never a 5xx either. argon2 is cheap here (as in the slow-receiver test): what is measured is waiting
for the CPU, the pools and the workers, not a login's hashing."""

from __future__ import annotations

import datetime as dt
import multiprocessing
import os
import statistics
import threading
import time
import uuid
from collections import Counter
from collections.abc import Callable

import httpx
import pytest

from tests.conftest import TEST_PASSWORD, exship1_vessel_body
from tests.events.receiver import Receiver
from tests.forecasts.gribgen import grib2_forecast, grid_bomb
from tests.forecasts.makers import WAYPOINTS
from tests.recordings.test_costly_uploads import _zip_bomb

from .conftest import Server

ATTACK_S = 20.0
P99_LIMIT_S = 0.5
"""Issue 26's bar for the other organisation's p99 (login, chart GET, briefing)."""


@pytest.fixture
def attack_env(monkeypatch):
    for name, value in {"SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS": "true", "SAFESPEED_EVENTS_WORKER_POLL_S": "0.05",
                        "SAFESPEED_WEBHOOK_RETRY_BASE_S": "0.05", "SAFESPEED_WEBHOOK_RETRY_MAX_S": "0.2",
                        "SAFESPEED_PASSWORD_HASH_TIME_COST": "1", "SAFESPEED_PASSWORD_HASH_MEMORY_KIB": "1024"}.items():
        monkeypatch.setenv(name, value)


def _organisation_with_admin(database_url: str) -> str:
    from safespeed.accounts.security import configure_password_hashing
    from safespeed.accounts.service import create_organisation, create_user
    from safespeed.db import make_engine, make_session_factory

    configure_password_hashing(1, 1024)
    engine = make_engine(database_url)
    try:
        with make_session_factory(engine)() as db:
            organisation = create_organisation(db, f"Ferry {uuid.uuid4().hex[:6]}", "operator")
            email = f"admin-{uuid.uuid4().hex[:8]}@example.test"
            create_user(db, organisation, email, "org_admin", TEST_PASSWORD)
            db.commit()
    finally:
        engine.dispose()
    return email


def _logged_in(base_url: str, email: str, timeout_s: float = 60.0) -> httpx.Client:
    client = httpx.Client(base_url=base_url, timeout=timeout_s)
    response = client.post("/api/v1/auth/login", json={"email": email, "password": TEST_PASSWORD})
    assert response.status_code == 200, response.text
    client.headers["X-CSRF-Token"] = response.json()["csrf_token"]
    return client


def _estimate_pdf_body(i: int) -> dict:
    """The costliest stateless sheet the limits allow: 24 rows × 8 bands, a new generation time each."""
    return {
        "name": "Flood Maru",
        "generated_at": (dt.datetime(2026, 1, 1, tzinfo=dt.timezone.utc) + dt.timedelta(seconds=i)).isoformat(),
        "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5},
        "seat_rows": [{"label": f"{r + 1}", "position": {"ref": "ss", "value": 8.5 - 0.3 * r}} for r in range(24)],
        "options": {"bands_m": [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]},
    }


def _attack(base: str, cookies: dict, headers: dict, vessel_id: str, route_id: str, deliveries: str, zip_bomb: bytes,
            bomb: bytes, stop, results) -> None:
    """In the attacker's process: every attack at once, each in a loop of its own until `stop`; puts
    "attacking" once they run, then the statuses the attacker got (0: it timed out)."""
    statuses: Counter[int] = Counter()
    lock = threading.Lock()

    def loop(call: Callable[[httpx.Client, int], httpx.Response]) -> None:
        with httpx.Client(base_url=base, timeout=60, cookies=cookies, headers=headers) as client:
            i = 0
            while not stop.is_set():
                try:
                    status = call(client, i).status_code
                except httpx.TimeoutException:
                    status = 0  # counted: the attacker waited, nobody else should have
                with lock:
                    statuses[status] += 1
                i += 1

    attacks = [
        lambda c, i: c.post(f"/api/v1/vessels/{vessel_id}/recordings",
                            files={"file": ("bomb.zip", zip_bomb, "application/zip")}, data={"seat_row": "row 1"}),
        lambda c, i: c.post(f"/api/v1/vessels/{vessel_id}/routes/{route_id}/forecast",
                            files={"file": ("bomb.grib2", bomb, "application/octet-stream")}),
        *[lambda c, i: c.post("/api/v1/estimate/chart.pdf", json=_estimate_pdf_body(i))] * 4,
        *[lambda c, i: next(
            (c.post(f"{deliveries}/{d['id']}/retry") for d in c.get(deliveries).json()["items"]), c.get(deliveries)
        )] * 8,  # "send again" on deliveries in flight: held row locks once pinned the pools
    ]
    threads = [threading.Thread(target=loop, args=(a,), daemon=True) for a in attacks]
    for thread in threads:
        thread.start()
    results.put("attacking")
    for thread in threads:
        thread.join()
    results.put(statuses)


def _p99(seconds: list[float]) -> float:
    return statistics.quantiles(seconds, n=100, method="inclusive")[98]


# Timing on a shared 2-core machine: out of the default suite so that other load on it cannot block a
# landing; `make attack` runs it, on a quiet machine.
@pytest.mark.skipif(os.environ.get("SAFESPEED_ATTACK") != "1", reason="the combined attack: make attack")
def test_one_organisation_attacking_with_everything_does_not_hold_up_another(fresh_database, attack_env, servers):
    receiver = Receiver(trickle=("/slow",))
    attacker_email, victim_email = _organisation_with_admin(fresh_database), _organisation_with_admin(fresh_database)
    server = Server(fresh_database, workers=2)
    servers.append(server)
    server.start(timeout_s=120)
    base = server.base_url

    attacker = _logged_in(base, attacker_email)
    hook = attacker.post("/api/v1/webhooks", json={"url": receiver.url("/slow"), "event_types": ["submission.submitted"]})
    assert hook.status_code == 201, hook.text
    route_body = {"name": "Attack run", "length_km": 29.0, "waypoints": [{"lat": a, "lon": o} for a, o in WAYPOINTS]}
    vessels = [attacker.post("/api/v1/vessels", json=exship1_vessel_body(name=f"Attacker {i}")).json() for i in range(3)]
    route = attacker.post(f"/api/v1/vessels/{vessels[0]['id']}/routes", json=route_body).json()
    for vessel in vessels:  # events for the trickling receiver
        assert attacker.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).status_code == 201

    victim = _logged_in(base, victim_email, timeout_s=10)
    own = victim.post("/api/v1/vessels", json=exship1_vessel_body(name="Victim Maru")).json()
    chart_path, briefing_path = f"/api/v1/vessels/{own['id']}/chart", f"/api/v1/vessels/{own['id']}/briefing?hs=1.0"
    for _ in range(2):  # warm, as the victim's morning would be: both workers have answered once
        assert victim.get(chart_path).status_code == 200 and victim.get(briefing_path).status_code == 200

    zip_bomb = _zip_bomb(250)
    message = grib2_forecast(dt.datetime.now(dt.timezone.utc).replace(minute=0, second=0, microsecond=0)
                             - dt.timedelta(hours=1), [0], {3: lambda la, lo, s: 1.0 + 0 * la},
                             lat_range=(30.0, 32.0), lon_range=(129.5, 131.5), step_deg=1.0)
    bomb = grid_bomb(message, 10_000, 10_000) * 2
    deliveries = f"/api/v1/webhooks/{hook.json()['id']}/deliveries"
    # The attack runs in a process of its own: in the victim's it would take the victim's client's GIL,
    # and what is measured is the server, as a victim elsewhere sees it.
    spawn = multiprocessing.get_context("spawn")
    stop, results = spawn.Event(), spawn.Queue()
    attacker_process = spawn.Process(target=_attack, args=(
        base, dict(attacker.cookies), dict(attacker.headers), vessels[0]["id"], route["id"], deliveries, zip_bomb, bomb,
        stop, results), daemon=True)
    attacker_process.start()
    assert results.get(timeout=60) == "attacking"
    time.sleep(2.0)  # the attack under way: bombs in the parsers, the renderers' queues full

    timings: dict[str, list[float]] = {"login": [], "chart": [], "briefing": []}
    victim_statuses: Counter[int] = Counter()
    deadline = time.monotonic() + ATTACK_S
    while time.monotonic() < deadline:
        for name, call in (
            ("login", lambda: httpx.post(f"{base}/api/v1/auth/login", timeout=10,
                                         json={"email": victim_email, "password": TEST_PASSWORD})),
            ("chart", lambda: victim.get(chart_path)),
            ("briefing", lambda: victim.get(briefing_path)),
        ):
            started = time.monotonic()
            try:
                status = call().status_code
            except httpx.TimeoutException:
                status = 0
            timings[name].append(time.monotonic() - started)
            victim_statuses[status] += 1
    stop.set()
    attacker_statuses: Counter[int] = results.get(timeout=120)
    attacker_process.join(30)
    receiver.close()

    assert set(victim_statuses) == {200}, victim_statuses
    assert all(s < 500 and s != 0 for s in attacker_statuses), attacker_statuses
    assert attacker_statuses[429] + attacker_statuses[422] > 0, attacker_statuses  # the attack was refused
    p99 = {name: round(_p99(seconds), 3) for name, seconds in timings.items()}
    assert all(len(seconds) >= 20 for seconds in timings.values()), {k: len(v) for k, v in timings.items()}
    print(f"p99 {p99}, the attacker got {dict(attacker_statuses)}")
    assert all(value < P99_LIMIT_S for value in p99.values()), (p99, attacker_statuses)
