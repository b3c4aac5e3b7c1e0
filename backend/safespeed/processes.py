"""What every long-lived process of the service does about the garbage collector, and the child
processes an app process starts (the chart engine, the sheet renderer, the parsers of uploaded files):
how they start, at which CPU priority, within which memory and CPU limits, and that they end with the
process that started them."""

from __future__ import annotations

import functools
import gc
import logging
import multiprocessing
import os
import pickle
import re
import resource
import threading
import time
from collections.abc import Callable, Hashable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

# Measured on the polled chart route (2 workers, 16 connections): with Python's defaults (gen0 at 700),
# a full collection traversed every object of the loaded app every few seconds, 130-290 ms each with
# the event loop held: p99 80-135 ms against 12 ms. Objects alive after startup (modules, schemas,
# routes, compiled statements) are frozen out of collection, and gen0 runs less often, which also
# costs less CPU per request (0.42 -> 0.38 ms). In the render process the defaults cost 33-46 ms of
# collection per chart render on average (a full collection of ~65 ms every other render).
GC_THRESHOLDS = (20_000, 10, 10)
logger = logging.getLogger(__name__)


def settle_memory() -> None:
    """After startup, for a serving process (not each test client): collect once, freeze the survivors."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)


def end_with_parent(parent: int) -> None:
    """In a child process: exit as soon as `parent` is gone, even if it was killed (SIGKILL, the OOM
    killer) and nothing closed the child's work queue behind it. The child would otherwise stay."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1)
        os._exit(0)

    threading.Thread(target=watch, name="end-with-parent", daemon=True).start()


def _call(function: Callable[..., Any], args: tuple) -> Any:
    """In a child process: function(*args), its exception sent back as it is if it survives pickling,
    else as a RuntimeError naming it (one whose constructor differs from its args, say): the executor
    cannot read such an exception back, and counts the process as dead."""
    try:
        return function(*args)
    except Exception as exc:
        try:
            pickle.loads(pickle.dumps(exc))
        except Exception:
            raise RuntimeError(f"{type(exc).__name__}: {exc}") from None
        raise


@dataclass(frozen=True)
class Limits:
    """What one piece of work in a child process may take: `memory_bytes` of address space beyond what
    the process holds once ready (its libraries loaded), `cpu_s` seconds of CPU per call. Beyond the
    memory, an allocation fails (MemoryError, or the process dies in C code); beyond the CPU, the kernel
    ends the process (SIGXCPU). Either way the caller gets LimitExceeded and a fresh process follows."""

    memory_bytes: int
    cpu_s: int


class LimitExceeded(Exception):
    """The work took more than its child process's Limits (the process ran out of memory, or was
    ended by its CPU limit)."""

    def __init__(self, limits: Limits) -> None:
        super().__init__(f"more than {limits.memory_bytes // 2**20} MiB or {limits.cpu_s} s of CPU")
        self.limits = limits


def _address_space_bytes() -> int:
    status = open("/proc/self/status").read()
    match = re.search(r"^VmSize:\s+(\d+) kB", status, re.MULTILINE)
    return int(match.group(1)) * 1024 if match else 0


def _ready_within(ready: Callable[[], None] | None, memory_bytes: int) -> None:
    """In a child process: load what the work needs, then hold its address space to that plus
    `memory_bytes` (the loaded libraries reserve hundreds of MB of address space they never touch, so
    the budget is counted from there, not from zero). Held even when `ready` failed."""
    try:
        if ready is not None:
            ready()
    finally:
        limit = _address_space_bytes() + memory_bytes
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def _call_within(cpu_s: int, function: Callable[..., Any], args: tuple) -> Any:
    """In a child process: _call() with `cpu_s` more seconds of CPU than the process has used so far
    (the limit counts the process's whole life)."""
    used = resource.getrusage(resource.RUSAGE_SELF)
    spent = used.ru_utime + used.ru_stime
    resource.setrlimit(resource.RLIMIT_CPU, (int(spent) + 1 + cpu_s, resource.RLIM_INFINITY))
    try:
        return _call(function, args)
    finally:
        resource.setrlimit(resource.RLIMIT_CPU, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))


def _log_failed_ready(readied: Future) -> None:
    if not readied.cancelled() and readied.exception() is not None:
        logger.error("a child process failed to get ready", exc_info=readied.exception())


def _prepare_child(parent: int, niceness: int, limited: bool = False) -> None:
    """In a child process: its CPU priority, and an end when `parent` (named by it: by the time this runs
    it may be gone already) is gone. A limited one leaves no core file when its limit ends it."""
    if niceness:
        os.nice(niceness)
    if limited:
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    end_with_parent(parent)


class ChildProcess:
    """One spawned process of this process for one kind of work, started at first use (or by start()),
    `niceness` below this process's CPU priority, ending with this process, and started afresh when it
    died (the queue of a dead process fails every submission). `ready` runs in each new process first
    (loading what the work needs), before any submitted work.

    A process, not a thread: the work is Python-heavy (numpy called from Python loops, WeasyPrint) and in
    a thread it would take the interpreter from the event loop that answers the JSON API; in another
    process the operating system shares the CPU, and a higher niceness gives the API the CPU first.
    spawn, not fork: a fork of a process running threads (the event loop's, the pools') may inherit
    held locks.

    With `limits`, each call may take that much memory and CPU (Limits); call() then turns the process
    running out of either into LimitExceeded."""

    def __init__(self, niceness: int, ready: Callable[[], None] | None = None, limits: Limits | None = None) -> None:
        self.niceness = niceness
        self.limits = limits
        self._ready: Callable[[], None] | None = ready
        if limits is not None:
            self._ready = functools.partial(_ready_within, ready, limits.memory_bytes)
        self._pool: ProcessPoolExecutor | None = None
        self._readied: Future | None = None
        self._lock = threading.Lock()
        self._retrying = threading.Lock()

    def _executor(self) -> ProcessPoolExecutor:
        with self._lock:
            if self._pool is None:
                self._pool = ProcessPoolExecutor(
                    1,
                    mp_context=multiprocessing.get_context("spawn"),
                    initializer=_prepare_child,
                    initargs=(os.getpid(), self.niceness, self.limits is not None),
                )
                if self._ready is not None:
                    self._readied = self._pool.submit(self._ready)
                    self._readied.add_done_callback(_log_failed_ready)
            return self._pool

    def start(self) -> None:
        """Start the process now (if there is none), so that the first piece of work does not wait for it."""
        self._executor()

    def is_ready(self) -> bool:
        """Started, and its ready function has returned (or failed: the work will then fail on its own,
        and say why, rather than keep the whole process out of service)."""
        with self._lock:
            return self._pool is not None and (self._readied is None or self._readied.done())

    def submit(self, function: Callable[..., Any], *args: Any) -> Future:
        if self.limits is not None:
            return self._submit(_call_within, self.limits.cpu_s, function, args)
        return self._submit(_call, function, args)

    def _submit(self, *work: Any) -> Future:
        pool = self._executor()
        try:
            return pool.submit(*work)
        except BrokenProcessPool:
            self._forget(pool)
            return self._executor().submit(*work)

    def _forget(self, pool: ProcessPoolExecutor) -> None:
        with self._lock:
            if self._pool is pool:
                self._pool = None

    def call(self, function: Callable[..., Any], *args: Any) -> Any:
        """function(*args) in the process, waited for (in the caller's thread). With limits: LimitExceeded
        when it ran out of memory or CPU. A process that died under a call is replaced at once, and the
        call tried once more in the new one: the death may have been another call's, queued before it
        (every call waiting in a dead process's queue fails with it). Retried calls go one at a time, so
        the call that killed the process dies alone the second time."""
        try:
            return self._wait(function, args)
        except BrokenProcessPool:
            pass
        with self._retrying:
            try:
                return self._wait(function, args)
            except BrokenProcessPool:
                if self.limits is None:
                    raise
                raise LimitExceeded(self.limits) from None

    def _wait(self, function: Callable[..., Any], args: tuple) -> Any:
        pool = self._executor()
        try:
            return self.submit(function, *args).result()
        except MemoryError:  # in the work, or sending its answer back
            if self.limits is None:
                raise
            raise LimitExceeded(self.limits) from None
        except BrokenProcessPool:
            self._forget(pool)
            self.start()
            raise

    def pids(self) -> list[int]:
        """The process's id, once it runs (for tests)."""
        return list(self._executor()._processes)


class InFlight:
    """Work in a child process by key, each key's at most once at a time: a request for work already
    under way waits for that (a burst of requests for one new sheet or chart costs one render or one
    engine run), and `keep` gets the result when it succeeded."""

    def __init__(self) -> None:
        self._futures: dict[Hashable, Future] = {}
        self._lock = threading.Lock()

    def future(self, key: Hashable, start: Callable[[], Future], keep: Callable[[Any], None]) -> Future:
        with self._lock:
            future = self._futures.get(key)
            started = future is None
            if future is None:
                future = self._futures[key] = start()
        if started:
            # Outside the lock: a future already done (its process died at once) calls back right here.
            future.add_done_callback(functools.partial(self._landed, key, keep))
        return future

    def _landed(self, key: Hashable, keep: Callable[[Any], None], done: Future) -> None:
        with self._lock:
            if self._futures.get(key) is done:
                del self._futures[key]
        if not done.cancelled() and done.exception() is None:
            keep(done.result())


class Busy(Exception):
    """A key has as many pieces of work in Turns as it may (one in the child process, the rest waiting)."""


class Turns:
    """Work for a child process in a queue of its own per key (an organisation): one of a key's at a time
    in the process, so the process's queue holds at most one piece of each key's work, and another key's
    waits for at most one of theirs however many they send. Beyond `waiting` more of a key's waiting:
    Busy (each waits in a thread that every synchronous request needs)."""

    def __init__(self, waiting: int) -> None:
        self.waiting = waiting
        self._lock = threading.Lock()
        self._turns: dict[Hashable, threading.Lock] = {}
        self._admitted: dict[Hashable, int] = {}

    @contextmanager
    def turn(self, key: Hashable) -> Iterator[None]:
        with self._lock:
            admitted = self._admitted.get(key, 0)
            if admitted > self.waiting:
                raise Busy
            self._admitted[key] = admitted + 1
            turn = self._turns.setdefault(key, threading.Lock())
        try:
            with turn:
                yield
        finally:
            with self._lock:
                self._admitted[key] -= 1
                if not self._admitted[key]:  # nobody holds or waits for this key's turn any more
                    del self._admitted[key], self._turns[key]
