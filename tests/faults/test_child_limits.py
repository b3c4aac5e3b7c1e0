"""A child process with limits (processes.ChildProcess(limits=Limits(...)), as the parsers of uploaded files
run): a call beyond its memory or its CPU is LimitExceeded, never the work's own failure; a process its CPU
limit ended is replaced at once; a call queued behind one that killed the process is tried again in the new
one and succeeds; the limits are per call (a long-lived process is not ended by its total)."""

from __future__ import annotations

import os
import re
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from safespeed.processes import ChildProcess, LimitExceeded, Limits


def grab(size: int) -> int:
    return len(bytearray(size))


def spin(seconds: float) -> float:
    start = time.process_time()
    while time.process_time() - start < seconds:
        pass
    return seconds


@pytest.fixture
def child():
    made = ChildProcess(niceness=3, limits=Limits(memory_bytes=64 * 2**20, cpu_s=2))
    yield made
    made._executor().shutdown(wait=True, cancel_futures=True)


def test_memory_beyond_the_limit_is_refused_and_the_process_stays(child):
    assert child.call(grab, 8 * 2**20) == 8 * 2**20
    first = child.pids()
    with pytest.raises(LimitExceeded) as refused:
        child.call(grab, 128 * 2**20)
    assert refused.value.limits == Limits(64 * 2**20, 2)
    assert child.call(grab, 48 * 2**20) == 48 * 2**20  # the memory is back
    with pytest.raises(LimitExceeded):
        child.call(bytearray, 48 * 2**20)  # an answer that cannot be sent within the limit
    assert child.pids() == first
    # VmHWM, not getrusage's ru_maxrss: a spawned process starts from its parent's at the fork.
    (pid,) = first
    peak_kb = int(re.search(r"VmHWM:\s+(\d+)", open(f"/proc/{pid}/status").read()).group(1))
    assert peak_kb < 512 * 1024


def test_cpu_beyond_the_limit_ends_the_process_which_is_replaced(child):
    first = child.pids()
    with pytest.raises(LimitExceeded):
        child.call(spin, 30)
    second = child.pids()
    assert second != first and os.getpid() not in second
    assert child.call(spin, 0.5) == 0.5
    # Per call: three calls of 1.5 s each in one process, 4.5 s in all, beyond the 2 s of one call.
    assert [child.call(spin, 1.5) for _ in range(3)] == [1.5] * 3
    assert child.pids() == second


def test_a_call_queued_behind_one_that_killed_the_process_succeeds(child):
    child.call(os.getpid)
    with ThreadPoolExecutor(2) as threads:
        doomed = threads.submit(child.call, spin, 30)
        time.sleep(0.5)  # the doomed call is running; the next one waits in the same process's queue
        innocent = threads.submit(child.call, os.getpid)
        with pytest.raises(LimitExceeded):
            doomed.result(timeout=60)
        assert innocent.result(timeout=60) not in (os.getpid(), None)
