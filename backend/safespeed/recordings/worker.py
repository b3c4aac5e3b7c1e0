"""Parsing, analysing and compressing an upload in a worker process of its own.

A worker thread is not enough: numpy's CSV reader and the filters hold the GIL for seconds on a
50 MB file, and the event loop of the same process would wait for them. A spawned process (not a
fork of a threaded server) does the work; the request thread waits for it, other requests go on.
One worker per application process bounds the memory a burst of uploads can take."""

from __future__ import annotations

import gzip
import hashlib
from dataclasses import dataclass
from typing import Any

from ..analysis import Conditions, RecordingError
from ..method.errors import InvalidInput
from ..processes import ChildProcess

# Level 1: CSV of noisy sensor values takes ~16 s per 50 MB at level 6 for 10 % less size.
GZIP_LEVEL = 1

WORKER = ChildProcess(niceness=0)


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


def analyse_in_worker(data: bytes, filename: str, conditions: Conditions) -> Analysed:
    """Blocks the calling thread (not the event loop) until the worker answers; raises RecordingError
    or InvalidInput as analyse_file would."""
    outcome = WORKER.submit(_run, data, filename, conditions).result()  # a dead worker: a fresh one next time
    kind = outcome[0]
    if kind == "recording":
        raise RecordingError(outcome[1], outcome[2], outcome[3], code=outcome[4], params=outcome[5])
    if kind == "invalid":
        raise InvalidInput(outcome[1], outcome[2], outcome[3])
    return Analysed(outcome[1], outcome[2], outcome[3])
