"""Recordings that cost more than they are worth, replayed (issue 26, item 3): a zip bomb (0.7 MB inflating
to 250 MiB: 1.8 GB and 8 s of CPU before), a zip of 200,000 members (20 MB: 3.7 s to list before), one
organisation's uploads starving another's in the one shared worker, and an organisation storing without end.
Refusals are 422 problem+json at `file` naming the cap; nothing is stored."""

from __future__ import annotations

import io
import re
import struct
import threading
import time
import uuid
import zipfile

import pytest

from safespeed.analysis import Conditions
from safespeed.analysis.parse import MAX_FILE_BYTES, MAX_SAMPLES, MAX_UNCOMPRESSED_BYTES, MAX_ZIP_MEMBERS, RecordingError
from safespeed.recordings import worker

from . import synth
from .test_api import CSV, _counts, _upload

PHYPHOX_HEADER = b'"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)","Acceleration z (m/s^2)"\n'


def _zip_bomb(mib: int) -> bytes:
    """A phyphox-like zip whose one CSV inflates to `mib` MiB of the same row (written as it streams)."""
    buf = io.BytesIO()
    chunk = b"0.000000,0.000000,9.806650,0.000000\n" * (2**20 // 36)
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as archive:
        with archive.open("Accelerometer.csv", "w") as member:
            member.write(PHYPHOX_HEADER)
            for _ in range(mib):
                member.write(chunk)
    return buf.getvalue()


def _many_members(count: int) -> bytes:
    """A zip of `count` empty stored members (written field by field: zipfile takes seconds for 200,000)."""
    local, central, offset = [], [], 0
    for i in range(count):
        name = f"m/{i:06d}.csv".encode()
        head = struct.pack("<4s5H3L2H", b"PK\x03\x04", 20, 0, 0, 0, 0, 0, 0, 0, len(name), 0) + name
        central.append(
            struct.pack("<4s6H3L5H2L", b"PK\x01\x02", 20, 20, 0, 0, 0, 0, 0, 0, 0, len(name), 0, 0, 0, 0, 0, offset)
            + name
        )
        local.append(head)
        offset += len(head)
    directory = b"".join(central)
    stated = min(count, 0xFFFF)
    end = struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, stated, stated, len(directory), offset, 0)
    return b"".join(local) + directory + end


def _worker_cpu_s() -> float:
    worker.WORKER.call(str, 1)
    (pid,) = worker.WORKER.pids()
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / 100


def _refused(response, code: str) -> dict:
    assert response.status_code == 422, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    error = response.json()["errors"][0]
    assert (error["field"], error["code"]) == ("file", code), error
    return error


def test_a_zip_bomb_is_refused_before_it_is_inflated(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    bomb = _zip_bomb(250)
    assert len(bomb) < 1_000_000
    before, cpu = _counts(db), _worker_cpu_s()
    error = _refused(_upload(operator, vessel["id"], bomb, "bomb.zip"), "file_zip_too_large")
    assert error["params"] == {"max_bytes": MAX_UNCOMPRESSED_BYTES} and MAX_UNCOMPRESSED_BYTES == 64 * 2**20
    assert _worker_cpu_s() - cpu < 0.5
    assert _counts(db) == before


def test_a_zip_of_200000_members_is_refused_before_it_is_listed(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    before, cpu = _counts(db), _worker_cpu_s()
    error = _refused(_upload(operator, vessel["id"], _many_members(200_000), "many.zip"), "file_zip_too_many_members")
    assert error["params"] == {"max_members": MAX_ZIP_MEMBERS}
    assert f"at most {MAX_ZIP_MEMBERS} files" in error["allowed"]
    assert _worker_cpu_s() - cpu < 0.5
    assert _counts(db) == before


def test_a_zip_whose_end_record_understates_its_members_is_refused_too(factory, db):
    """The end record's count is the zip's word; zipfile lists whatever the directory holds: 101 members."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    data = _many_members(MAX_ZIP_MEMBERS + 1)
    end = data.rfind(b"PK\x05\x06")
    lying = data[: end + 8] + struct.pack("<2H", 1, 1) + data[end + 12 :]
    _refused(_upload(operator, vessel["id"], lying, "lying.zip"), "file_zip_too_many_members")
    _refused(
        _upload(operator, vessel["id"], _many_members(MAX_ZIP_MEMBERS), "hundred.zip"), "file_zip_no_accelerometer"
    )


def test_the_workers_process_has_the_limits():
    import resource

    soft, hard = worker.WORKER.call(resource.getrlimit, resource.RLIMIT_AS)
    (pid,) = worker.WORKER.pids()
    loaded = int(re.search(r"VmSize:\s+(\d+)", open(f"/proc/{pid}/status").read()).group(1)) * 1024
    # Counted from what the process had when the limit was set: it has grown (or given back) a little since.
    assert soft == hard and 0 < soft - loaded <= worker.LIMITS.memory_bytes + 32 * 2**20


@pytest.mark.parametrize("shape", synth.DENSE_SHAPES)
def test_the_largest_file_of_each_shape_is_analysed_within_the_workers_memory(shape):
    """The most samples the limits let through (MAX_SAMPLES, or as many as 64 MiB hold), in the densest
    text a logger writes: analysed within LIMITS (480 MiB, under 512 MB), in the worker itself. Before,
    such files took 700-790 MiB and 640 MiB was the limit."""
    assert worker.LIMITS.memory_bytes <= 512 * 10**6
    data, name = synth.densest(shape, MAX_SAMPLES, MAX_FILE_BYTES)
    assert len(data) <= MAX_FILE_BYTES
    analysed = worker.analyse_in_worker(data, name, Conditions(None, 5.0, speed_kn=20.0), uuid.uuid4())
    described = analysed.results["recording"]
    assert described["samples"] >= 2_400_000 and described["sample_rate_hz"] == 100.0
    assert analysed.results["legs"]


def test_one_sample_more_than_the_analysis_takes_is_refused_by_its_count():
    data, name = synth.densest("generic_xyz", MAX_SAMPLES + 1, MAX_FILE_BYTES)
    with pytest.raises(RecordingError) as refused:
        worker.analyse_in_worker(data, name, Conditions(None, 5.0, speed_kn=20.0), uuid.uuid4())
    assert (refused.value.code, refused.value.params) == (
        "file_too_many_samples",
        {"samples": MAX_SAMPLES + 1, "max_samples": MAX_SAMPLES},
    )


def _analyse(organisation: uuid.UUID, data: bytes, finished: list, name: str) -> None:
    worker.analyse_in_worker(data, f"{name}.csv", Conditions(None, 5.0, speed_kn=20.0), organisation)
    finished.append(name)


def test_one_organisations_uploads_wait_in_their_own_queue():
    """Three uploads of organisation A, then one of B while A's first is analysed: B's is the next to be
    analysed, not the fourth (one shared worker took them in arrival order: 0.1 s became 35 s)."""
    slow = synth.long_phyphox_csv(12_000_000)
    a, b = uuid.uuid4(), uuid.uuid4()
    _worker_cpu_s()  # the worker started
    finished: list[str] = []
    threads = [threading.Thread(target=_analyse, args=(a, slow, finished, f"a{n}")) for n in range(3)]
    for thread in threads:
        thread.start()
        time.sleep(0.05)
    time.sleep(0.3)  # a0 is in the worker, a1 and a2 wait
    threads.append(threading.Thread(target=_analyse, args=(b, CSV, finished, "b")))
    threads[-1].start()
    for thread in threads:
        thread.join(timeout=120)
    assert finished == ["a0", "b", "a1", "a2"]


def test_an_organisation_with_uploads_waiting_is_told_to_come_back(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    organisation = uuid.UUID(operator.get("/api/v1/me").json()["organisation"]["id"])
    release = threading.Event()
    inside = threading.Event()

    def hold() -> None:
        with worker.TURNS.turn(organisation):
            inside.set()
            release.wait(60)

    holders = [threading.Thread(target=hold) for _ in range(worker.WAITING_PER_ORGANISATION + 1)]
    try:
        for holder in holders:
            holder.start()
        assert inside.wait(10)
        time.sleep(0.2)  # the others wait for their turn
        before = _counts(db)
        response = _upload(operator, vessel["id"], CSV, "one_more.csv")
        assert response.status_code == 429, response.text
        assert response.headers["retry-after"] == "10"
        assert response.headers["content-type"].startswith("application/problem+json")
        assert _counts(db) == before
        other = factory.operator()  # another organisation is not held up
        assert _upload(other, factory.vessel(other)["id"], CSV, "other.csv").status_code == 201
    finally:
        release.set()
        for holder in holders:
            holder.join(timeout=10)
    assert _upload(operator, vessel["id"], CSV, "later.csv").status_code == 201


@pytest.fixture
def small_quota(app):
    app.state.settings = app.state.settings.model_copy(update={"recording_quota_bytes": 2 * len(CSV) + 10})


def test_an_organisations_recordings_have_a_quota(factory, db, small_quota):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    first = _upload(operator, vessel["id"], CSV, "one.csv")
    assert first.status_code == 201, first.text
    assert _upload(operator, factory.vessel(operator)["id"], CSV, "two.csv").status_code == 201  # over vessels
    before = _counts(db)
    error = _refused(_upload(operator, vessel["id"], CSV, "three.csv"), "file_quota_exceeded")
    assert error["params"] == {"stored_bytes": 2 * len(CSV), "size_bytes": len(CSV), "quota_bytes": 2 * len(CSV) + 10}
    assert _counts(db) == before
    other = factory.operator()  # another organisation's quota is its own
    assert _upload(other, factory.vessel(other)["id"], CSV, "other.csv").status_code == 201
    deleted = operator.delete(f"/api/v1/vessels/{vessel['id']}/recordings/{first.json()['id']}")
    assert deleted.status_code == 204, deleted.text
    assert _upload(operator, vessel["id"], CSV, "three.csv").status_code == 201


def test_an_analysis_beyond_the_workers_limits_is_a_refusal_and_the_worker_is_replaced(factory, db, monkeypatch):
    """The limits themselves, with a worker of 8 MiB: the analysis runs out of memory in the worker, 422
    naming the limits, nothing stored; the worker works again afterwards."""
    from safespeed.processes import ChildProcess, Limits

    operator = factory.operator()
    vessel = factory.vessel(operator)
    small = ChildProcess(niceness=0, ready=worker._ready, limits=Limits(memory_bytes=8 * 2**20, cpu_s=30))
    monkeypatch.setattr(worker, "WORKER", small)
    try:
        before = _counts(db)
        error = _refused(_upload(operator, vessel["id"], CSV, "crossing.csv"), "file_too_costly")
        assert error["params"] == {"max_memory_mib": 8, "max_cpu_s": 30}
        assert _counts(db) == before
    finally:
        small._executor().shutdown(wait=True, cancel_futures=True)
    monkeypatch.undo()
    assert _upload(operator, vessel["id"], CSV, "crossing.csv").status_code == 201
