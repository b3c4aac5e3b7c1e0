"""Per-process cache of stateless chart estimates (`POST /api/v1/estimate/chart`), as response bytes.

The key is a digest of everything the chart depends on (engine version, particulars, seat rows with
their ss, resolved options), so an edit of any input is a different key and nothing stale can be
served; there is nothing to invalidate. Workers keep their own copies (stateless across processes).
It sits behind authentication and validation: only a request that got that far reaches it."""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from . import __version__
from .vessels import engine

MAX_ENTRIES = 512  # a chart body is ~10–40 kB: at most ~20 MB per worker


class LRU:
    def __init__(self, max_entries: int) -> None:
        self.max_entries = max_entries
        self._items: OrderedDict[str, bytes] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get_or_make(self, key: str, make: Callable[[], bytes]) -> bytes:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
                self.hits += 1
                return value
            self.misses += 1
        value = make()  # outside the lock: two threads may both compute a new key, harmlessly
        with self._lock:
            self._items[key] = value
            while len(self._items) > self.max_entries:
                self._items.popitem(last=False)
        return value


ESTIMATES = LRU(MAX_ENTRIES)


def estimate_key(particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]) -> str:
    return engine.sha256_hex(engine.canonical_json(
        {"engine": __version__, "particulars": particulars, "seat_rows": rows, "options": options}
    ))


def estimate_body(particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]) -> bytes:
    """The estimate's response body: the engine's chart dict plus seat_rows, options and warnings."""

    def make() -> bytes:
        result = engine.compute_chart(particulars, rows, options)
        document = {**result, "seat_rows": list(rows), "options": dict(options), "warnings": engine.warnings_for(result["flags"])}
        return engine.canonical_json(document).encode()

    return ESTIMATES.get_or_make(estimate_key(particulars, rows, options), make)
