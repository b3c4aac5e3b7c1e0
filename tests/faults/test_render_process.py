"""The render process of an app process (reports/sheets.py) ends with it, however the app process
ends: after a SIGKILL nothing closes the render queue behind it, and an orphan would stay for good."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from .conftest import Server


def _children(pid: int) -> list[int]:
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            command = (stat.parent / "cmdline").read_bytes()
        except OSError:
            continue
        if int(fields[1]) == pid and b"multiprocessing" in command:
            found.append(int(stat.parent.name))
    return found


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}").exists() and "Z" not in Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]


def test_the_render_process_ends_when_its_app_process_is_killed(fresh_database, servers):
    server = Server(fresh_database, workers=1)
    servers.append(server)
    server.start()
    deadline = time.monotonic() + 60
    renderers: list[int] = []
    while not renderers and time.monotonic() < deadline:  # started at start-up, with the renderer loading
        renderers = _children(server.process.pid)
        time.sleep(0.2)
    assert renderers, "no render process was started"
    os.kill(server.process.pid, signal.SIGKILL)  # the app process only, not its group: a crash
    server.process.wait(timeout=10)
    deadline = time.monotonic() + 60  # it may still be loading the renderer (seconds on a busy machine)
    while any(_alive(pid) for pid in renderers) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = {pid: Path(f"/proc/{pid}/cmdline").read_bytes()[:160] for pid in renderers if _alive(pid)}
    assert not left, f"the render process outlived its app process: {left}"


def test_the_recordings_worker_ends_too_when_its_app_process_is_killed(fresh_database, servers):
    """The recordings worker (recordings/worker.py) is spawned at the first upload; killed with its app
    process, it used to stay for good (seen: idle orphans of killed servers, ppid 1)."""
    import httpx

    from tests.conftest import exship1_vessel_body
    from tests.recordings import synth

    from .conftest import seed_token

    headers = {"Authorization": f"Bearer {seed_token(fresh_database)}"}
    server = Server(fresh_database, workers=1)
    servers.append(server)
    server.start()
    with httpx.Client(base_url=server.base_url, headers=headers, timeout=60) as client:
        vessel = client.post("/api/v1/vessels", json=exship1_vessel_body()).json()
        data = synth.physics_toolbox_csv(synth.crossing(100, 90, seed=3))
        uploaded = client.post(f"/api/v1/vessels/{vessel['id']}/recordings",
                               files={"file": ("crossing.csv", data, "text/csv")}, data={"seat_row": "row 1"})
        assert uploaded.status_code == 201, uploaded.text
    children = _children(server.process.pid)
    assert len(children) >= 2, children  # the renderer and the recordings worker (and spawn's resource tracker)
    os.kill(server.process.pid, signal.SIGKILL)
    server.process.wait(timeout=10)
    deadline = time.monotonic() + 30
    while any(_alive(pid) for pid in children) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = {pid: Path(f"/proc/{pid}/cmdline").read_bytes()[:160] for pid in children if _alive(pid)}
    assert not left, f"a child process outlived its app process: {left}"


def test_a_child_process_that_died_is_started_afresh_for_the_next_piece_of_work():
    """The chart engine's process (the same class runs the renderer and the recordings worker) killed
    meanwhile: the work in its queue fails, the next submission gets a new process at the same priority;
    an exception raised there comes back without breaking it."""
    from concurrent.futures.process import BrokenProcessPool

    import pytest

    from safespeed.method.errors import require
    from safespeed.processes import ChildProcess

    child = ChildProcess(niceness=3)
    try:
        first = child.submit(os.getpid).result(timeout=60)
        assert first != os.getpid() and os.getpriority(os.PRIO_PROCESS, first) >= 3
        doomed = child.submit(time.sleep, 30)
        os.kill(first, signal.SIGKILL)
        with pytest.raises(BrokenProcessPool):
            doomed.result(timeout=60)
        second = child.submit(os.getpid).result(timeout=60)
        assert second not in (first, os.getpid()) and os.getpriority(os.PRIO_PROCESS, second) >= 3
        # An exception that does not survive pickling (InvalidInput's constructor differs from its args)
        # comes back named, and the process stays: read back as it is, it broke the executor.
        with pytest.raises(RuntimeError, match="InvalidInput: lpp_m=nan is invalid"):
            child.submit(require, "lpp_m", float("nan")).result(timeout=60)
        with pytest.raises(ZeroDivisionError):  # one that does, as it is
            child.submit(divmod, 1, 0).result(timeout=60)
        assert child.submit(os.getpid).result(timeout=60) == second
    finally:
        child._executor().shutdown(wait=True, cancel_futures=True)


def test_work_in_flight_whose_process_died_at_once_neither_hangs_nor_is_kept():
    """InFlight (one render per sheet, one engine run per chart, however many ask meanwhile): a future
    that is already done when it is registered (its process died at once) calls back in the caller's
    thread; under the registry's lock that was a deadlock of the event loop's thread."""
    import threading
    from concurrent.futures import Future

    from safespeed.processes import InFlight

    flights, kept = InFlight(), []
    failed: Future = Future()
    failed.set_exception(RuntimeError("the process died"))
    outcome: list = []
    caller = threading.Thread(target=lambda: outcome.append(flights.future("sheet", lambda: failed, kept.append)),
                              daemon=True)
    caller.start()
    caller.join(5)
    assert not caller.is_alive(), "registering a finished future hung"
    assert outcome == [failed] and kept == []
    done: Future = Future()
    assert flights.future("sheet", lambda: done, kept.append) is done  # the failed one was not kept in flight
    assert flights.future("sheet", lambda: Future(), kept.append) is done  # in flight: the same future
    done.set_result(b"%PDF")
    assert kept == [b"%PDF"] and flights.future("sheet", lambda: failed, kept.append) is failed
