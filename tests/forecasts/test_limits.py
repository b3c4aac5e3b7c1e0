"""Forecast files that cost more than they are worth, replayed over HTTP (issue 26, items 2 and 10): a GRIB2
grid bomb (179 bytes a message declaring 10000×10000 points at 0 bits per value: 1.6 GB decoded in the app
process before), 5,200 tiny messages (3.6 s of CPU and 108 days of steps before), and the caps beside them.
Every file is parsed in the parser's child process (forecasts.service.PARSER) within its limits; a refusal
is 422 problem+json at `file` naming the cap, and nothing is stored. A real, noisy 281×281 GRIB2 still goes
through (issue 25: its binary body was scanned as JSON and refused as "nested too deeply")."""

from __future__ import annotations

import datetime as dt
import json
import re
import resource

import numpy as np

from safespeed.forecasts import service
from safespeed.forecasts.formats import MAX_GRIB_MESSAGES, MAX_GRID_POINTS, MAX_GRID_VALUES, MAX_STEPS
from safespeed.processes import ChildProcess, Limits

from .gribgen import grib2_forecast, grid_bomb
from .makers import now_hour
from .test_api import _route, _upload

TINY = {"lat_range": (30.0, 32.0), "lon_range": (129.5, 131.5), "step_deg": 1.0}
"""A 3×3 grid around the route."""


def _status_kb(pid: int | str, key: str) -> int:
    return int(re.search(rf"^{key}:\s+(\d+) kB", open(f"/proc/{pid}/status").read(), re.MULTILINE).group(1))


def _cpu_s(pid: int) -> float:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / 100  # utime + stime, in clock ticks of 1/100 s


def _refused(response, code: str) -> dict:
    assert response.status_code == 422, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    error = response.json()["errors"][0]
    assert (error["field"], error["code"]) == ("file", code), error
    return error


def _nothing_stored(client, vessel, route) -> None:
    assert client.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast").status_code == 404


def _one_message(parameter: int) -> bytes:
    return grib2_forecast(now_hour() - dt.timedelta(hours=1), [0], {parameter: lambda la, lo, s: 1.0 + 0 * la}, **TINY)


def test_a_grid_bomb_is_refused_before_it_is_decoded(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    bomb = grid_bomb(_one_message(3), 10_000, 10_000) + grid_bomb(_one_message(25), 10_000, 10_000)
    assert len(bomb) == 358
    _upload(operator, vessel["id"], route["id"], _one_message(3), "warm.grib2")  # the parser's process started
    (child,) = service.PARSER.pids()
    open("/proc/self/clear_refs", "w").write("5")  # the peak RSS (VmHWM) from here on
    before_kb = _status_kb("self", "VmRSS")
    cpu_before = _cpu_s(child)
    response = _upload(operator, vessel["id"], route["id"], bomb, "bomb.grib2")
    error = _refused(response, "forecast_grib_grid_too_large")
    assert error["params"] == {"message": 1, "points": 100_000_000, "max_points": MAX_GRID_POINTS}
    assert f"at most {MAX_GRID_POINTS} grid points per field" == error["allowed"]
    assert _status_kb("self", "VmHWM") - before_kb < 8 * 1024  # the app process: a few MB at most
    assert service.PARSER.pids() == [child]  # refused by the parser, not by its limits
    assert _status_kb(child, "VmHWM") < 512 * 1024
    assert _cpu_s(child) - cpu_before < 0.5
    _nothing_stored(operator, vessel, route)


def test_grid_bombs_within_the_field_cap_are_refused_by_the_cap_on_all_values(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    side = int(MAX_GRID_POINTS**0.5)  # 1000×1000 per message: each field within its cap
    count = MAX_GRID_VALUES // side**2 + 1
    bombs = b"".join(grid_bomb(_one_message(3), side, side) for _ in range(count))
    error = _refused(
        _upload(operator, vessel["id"], route["id"], bombs, "bombs.grib2"), "forecast_grib_too_many_values"
    )
    assert error["params"] == {"max_values": MAX_GRID_VALUES}
    _nothing_stored(operator, vessel, route)


def test_many_tiny_messages_are_refused_before_they_are_decoded(factory):
    """5,200 messages (2,600 hourly steps of H1/3 and T1 on a 3×3 grid, 0.9 MB): 3.6 s of CPU and 108 days of
    steps stored before."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    data = grib2_forecast(
        now_hour() - dt.timedelta(hours=1),
        list(range(2600)),
        {3: lambda la, lo, s: 1.0 + 0 * la, 25: lambda la, lo, s: 5.0 + 0 * la},
        **TINY,
    )
    assert len(data) < 1_000_000
    _upload(operator, vessel["id"], route["id"], _one_message(3), "warm.grib2")
    (child,) = service.PARSER.pids()
    cpu_before = _cpu_s(child)
    error = _refused(
        _upload(operator, vessel["id"], route["id"], data, "many.grib2"), "forecast_grib_too_many_messages"
    )
    assert error["params"] == {"max_messages": MAX_GRIB_MESSAGES} and str(MAX_GRIB_MESSAGES) in error["allowed"]
    assert _cpu_s(child) - cpu_before < 0.5
    _nothing_stored(operator, vessel, route)


def test_steps_of_the_wave_height_are_capped(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    fields = {3: lambda la, lo, s: 1.0 + 0 * la, 25: lambda la, lo, s: 5.0 + 0 * la}
    reference = now_hour() - dt.timedelta(hours=1)
    error = _refused(
        _upload(
            operator,
            vessel["id"],
            route["id"],
            grib2_forecast(reference, list(range(MAX_STEPS + 1)), fields, **TINY),
            "long.grib2",
        ),
        "forecast_grib_too_many_steps",
    )
    assert error["params"] == {"steps": MAX_STEPS + 1, "max_steps": MAX_STEPS}
    _nothing_stored(operator, vessel, route)
    stored = _upload(
        operator,
        vessel["id"],
        route["id"],
        grib2_forecast(reference, list(range(MAX_STEPS)), fields, **TINY),
        "five_days.grib2",
    )
    assert stored.status_code == 201, stored.text
    assert dt.datetime.fromisoformat(stored.json()["valid_until"]) - reference == dt.timedelta(hours=MAX_STEPS - 1)


def test_a_noisy_281_by_281_grib2_goes_through_the_api(factory):
    """Issue 25: binary GRIB2 bodies of noisy values were scanned as JSON (their bytes hold brackets) and refused
    400 "nested too deeply". Four fields on a 281×281 grid at 0.01°, values with noise, 0.6 MB."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    rng = np.random.default_rng(25)
    data = grib2_forecast(
        now_hour() - dt.timedelta(hours=1),
        [0, 3],
        {
            3: lambda la, lo, s: 1.5 + rng.uniform(-0.5, 0.5, la.shape),
            25: lambda la, lo, s: 5.0 + rng.uniform(-1.0, 1.0, la.shape),
        },
        lat_range=(29.9, 32.7),
        lon_range=(129.4, 132.2),
        step_deg=0.01,
    )
    assert len(data) < 1_000_000 and data.count(b"[") > 1000
    response = _upload(operator, vessel["id"], route["id"], data, "ww3.grib2")
    assert response.status_code == 201, response.text
    assert response.json()["format"] == "gpv_grib2"


def test_a_json_forecast_nested_too_deeply_is_a_refusal(factory):
    """The forecast body is no longer scanned as JSON: the parser refuses a bracket bomb itself."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    bomb = b"[" * 200_000 + b"]" * 200_000
    response = _upload(operator, vessel["id"], route["id"], bomb, "deep.json", issued_at=now_hour().isoformat())
    _refused(response, "forecast_json_invalid")
    _nothing_stored(operator, vessel, route)


def _wasteful_json() -> bytes:
    """A valid Open-Meteo answer that takes the parser some MB (its lists of times and values)."""
    hours = 25_000
    start = now_hour()
    return json.dumps(
        {
            "latitude": 30.9,
            "longitude": 130.1,
            "utc_offset_seconds": 0,
            "hourly": {
                "time": [(start + dt.timedelta(hours=k)).strftime("%Y-%m-%dT%H:%M") for k in range(hours)],
                "wave_height": [1.0] * hours,
                "wave_period": [5.0] * hours,
            },
        }
    ).encode()


def test_a_parse_beyond_the_parsers_limits_is_a_refusal_and_the_process_is_replaced(factory, monkeypatch):
    """The limits themselves, with a parser of 4 MiB: the file's parse runs out of memory in the child (which
    the caps of formats make impossible with the real limits), 422 naming the limits, and the parser works
    again afterwards."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    small = ChildProcess(niceness=5, ready=service._ready_parser, limits=Limits(memory_bytes=4 * 2**20, cpu_s=10))
    monkeypatch.setattr(service, "PARSER", small)
    try:
        response = _upload(
            operator, vessel["id"], route["id"], _wasteful_json(), "big.json", issued_at=now_hour().isoformat()
        )
        error = _refused(response, "forecast_file_too_costly")
        assert error["params"] == {"max_memory_mib": 4, "max_cpu_s": 10}
        _nothing_stored(operator, vessel, route)
        csv = f"time,H1/3,T1\n{now_hour().isoformat()},1,5\n{(now_hour() + dt.timedelta(hours=1)).isoformat()},1,5\n"
        stored = _upload(operator, vessel["id"], route["id"], csv.encode(), "f.csv", issued_at=now_hour().isoformat())
        assert stored.status_code == 201, stored.text
    finally:
        small._executor().shutdown(wait=True, cancel_futures=True)


def test_the_parsers_process_has_the_limits():
    """Its address space is held to what it has once loaded plus PARSE_LIMITS.memory_bytes."""
    service.PARSER.call(str, 1)
    soft, hard = service.PARSER.call(resource.getrlimit, resource.RLIMIT_AS)
    (child,) = service.PARSER.pids()
    loaded = _status_kb(child, "VmSize") * 1024
    # Counted from what the process had when the limit was set: it has grown (or given back) a little since.
    assert soft == hard and 0 < soft - loaded <= service.PARSE_LIMITS.memory_bytes + 32 * 2**20
    assert service.PARSER.call(resource.getrlimit, resource.RLIMIT_CORE) == (0, 0)


def test_an_organisation_with_forecast_files_waiting_is_told_to_come_back(factory):
    """Each organisation's files take turns in the parser: with one being read and two waiting, another is
    429 (Retry-After); another organisation's goes through meanwhile."""
    import threading
    import time
    import uuid

    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    organisation = uuid.UUID(operator.get("/api/v1/me").json()["organisation"]["id"])
    release, inside = threading.Event(), threading.Event()

    def hold() -> None:
        with service.TURNS.turn(organisation):
            inside.set()
            release.wait(60)

    holders = [threading.Thread(target=hold) for _ in range(service.WAITING_PER_ORGANISATION + 1)]
    csv = f"# issued_at: {now_hour().isoformat()}\ntime,H1/3,T1\n{now_hour().isoformat()},1,5\n"
    csv += f"{(now_hour() + dt.timedelta(hours=1)).isoformat()},1,5\n"
    try:
        for holder in holders:
            holder.start()
        assert inside.wait(10)
        time.sleep(0.2)
        response = _upload(operator, vessel["id"], route["id"], csv.encode(), "f.csv")
        assert response.status_code == 429, response.text
        assert response.headers["retry-after"] == str(service.BUSY_RETRY_AFTER_S)
        assert response.headers["content-type"].startswith("application/problem+json")
        _nothing_stored(operator, vessel, route)
        other = factory.operator()
        other_vessel = factory.vessel(other)
        other_route = _route(other, other_vessel["id"])
        assert _upload(other, other_vessel["id"], other_route["id"], csv.encode(), "f.csv").status_code == 201
    finally:
        release.set()
        for holder in holders:
            holder.join(timeout=10)
    assert _upload(operator, vessel["id"], route["id"], csv.encode(), "f.csv").status_code == 201
