"""Sheets rendered per request are shared out between organisations: one organisation's burst of
stateless PDFs waits in the app for its turn instead of filling the render process's queue ahead of
everybody else (a real uvicorn worker: one event loop, one render process)."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import httpx

from .conftest import Server, seed_token

BURST = 8


def _body(i: int) -> dict:
    return {
        "name": f"Burst Maru {i}",
        "lang": "ja",
        "generated_at": f"2026-12-01T00:{i:02d}:00Z",  # a sheet of its own each: no kept copy to serve
        "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5},
        "seat_rows": [{"label": f"{r + 1}", "position": {"ref": "ss", "value": ss}} for r, ss in enumerate((7.6, 7.2, 6.8))],
    }


def test_one_organisations_burst_of_sheets_does_not_hold_up_anothers(fresh_database, servers):
    server = Server(fresh_database, workers=1)
    servers.append(server)
    server.start(timeout_s=120)
    tokens = {"a": seed_token(fresh_database), "b": seed_token(fresh_database)}
    finished: list[str] = []
    lock = threading.Lock()

    def ask(who: str, i: int) -> int:
        with httpx.Client(timeout=120, headers={"Authorization": f"Bearer {tokens[who]}"}) as client:
            status = client.post(f"{server.base_url}/api/v1/estimate/chart.pdf", json=_body(i)).status_code
        with lock:
            finished.append(who)
        return status

    assert ask("a", 59) == 200  # the chart computed and kept: the burst below costs renders only
    finished.clear()
    with ThreadPoolExecutor(max_workers=BURST + 1) as pool:
        burst = [pool.submit(ask, "a", i) for i in range(BURST)]
        time.sleep(0.5)  # organisation a's burst has reached the server
        with lock:
            done_before = len(finished)  # a's renders over before b asks (more of them on a quiet machine)
        other = pool.submit(ask, "b", 0)
        statuses = [f.result(timeout=120) for f in [*burst, other]]
    assert set(statuses) == {200}, statuses
    # b waits for a's renders already in the renderer's queue (its share, and one being handed over), not
    # for the rest of a's burst; which the test can tell only while enough of the burst is still waiting.
    share = 2  # reports.sheets.RENDERS_IN_FLIGHT_PER_ORGANISATION, the behaviour under test
    assert BURST - done_before >= share + 3, (done_before, finished)
    assert finished.index("b") <= done_before + share + 1, (done_before, finished)
