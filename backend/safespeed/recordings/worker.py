"""Parsing, analysing and compressing an upload in a worker process of its own, within its limits.

A worker thread is not enough: numpy's CSV reader and the filters hold the GIL for seconds on a
50 MB file, and the event loop of the same process would wait for them. A spawned process (not a
fork of a threaded server) does the work; the request thread waits for it, other requests go on.
One worker per application process bounds the memory a burst of uploads can take, and its Limits
bound what one upload can take: beyond them the upload is refused (file_too_costly)."""

from __future__ import annotations

import gzip
import hashlib
import uuid
from dataclasses import dataclass
from typing import Any

from ..analysis import Conditions, RecordingError
from ..method.errors import InvalidInput
from ..processes import ChildProcess, LimitExceeded, Limits, Turns

# Level 1: CSV of noisy sensor values takes ~16 s per 50 MB at level 6 for 10 % less size.
GZIP_LEVEL = 1
# 480 MiB (503 MB): a 64 MiB file of the most samples per byte (MAX_SAMPLES of them) takes 440 MiB
# (tests/recordings/test_costly_uploads.py, the largest shapes).
LIMITS = Limits(memory_bytes=480 * 2**20, cpu_s=30)


def _ready() -> None:
    """In the worker: the analysis (numpy, scipy) loaded before the first upload."""
    from ..analysis import analyse  # noqa: F401


WORKER = ChildProcess(niceness=5, ready=_ready, limits=LIMITS)
WAITING_PER_ORGANISATION = 2
"""An organisation's uploads waiting for their turn in an app process, beyond the one in the worker."""
TURNS = Turns(WAITING_PER_ORGANISATION)
"""Each organisation's uploads take turns in the worker (processes.Turns)."""


@dataclass(frozen=True)
class Analysed:
    results: dict[str, Any]
    sha256: str
    compressed: bytes


def _run(data: bytes, filename: str, conditions: Conditions) -> tuple:
    """In the worker. Errors come back as plain tuples: the exceptions' constructors differ from
    their args, so they would not survive pickling intact."""
    from ..analysis.analyse import analyse_file

    try:
        results = analyse_file(data, filename, conditions)
    except RecordingError as exc:
        return ("recording", exc.message, exc.allowed, exc.field, exc.code, exc.params)
    except InvalidInput as exc:
        return ("invalid", exc.parameter, exc.value, exc.allowed)
    return ("ok", results, hashlib.sha256(data).hexdigest(), gzip.compress(data, compresslevel=GZIP_LEVEL, mtime=0))


def too_costly(limits: Limits) -> RecordingError:
    memory_mib = limits.memory_bytes // 2**20
    return RecordingError(
        f"analysing the file took more than {memory_mib} MiB of memory or {limits.cpu_s} s of CPU",
        f"a recording that is analysed within {memory_mib} MiB and {limits.cpu_s} s of CPU",
        code="file_too_costly",
        params={"max_memory_mib": memory_mib, "max_cpu_s": limits.cpu_s},
    )


def analyse_in_worker(data: bytes, filename: str, conditions: Conditions, organisation_id: uuid.UUID) -> Analysed:
    """Blocks the calling thread (not the event loop) until the organisation's turn and the worker's
    answer; raises RecordingError or InvalidInput as analyse_file would, RecordingError file_too_costly
    beyond the LIMITS, and processes.Busy when the organisation has too many uploads waiting already."""
    try:
        with TURNS.turn(organisation_id):
            outcome = WORKER.call(_run, data, filename, conditions)
    except LimitExceeded as exc:
        raise too_costly(exc.limits) from None
    kind = outcome[0]
    if kind == "recording":
        raise RecordingError(outcome[1], outcome[2], outcome[3], code=outcome[4], params=outcome[5])
    if kind == "invalid":
        raise InvalidInput(outcome[1], outcome[2], outcome[3])
    return Analysed(outcome[1], outcome[2], outcome[3])
