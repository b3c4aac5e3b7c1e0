"""What every long-lived process of the service does about the garbage collector, and what its child
processes (the sheet renderer, the recordings worker) do to end with the process that started them."""

from __future__ import annotations

import gc
import os
import threading
import time

# Measured on the polled chart route (2 workers, 16 connections): with Python's defaults (gen0 at 700),
# a full collection traversed every object of the loaded app every few seconds, 130-290 ms each with
# the event loop held: p99 80-135 ms against 12 ms. Objects alive after startup (modules, schemas,
# routes, compiled statements) are frozen out of collection, and gen0 runs less often, which also
# costs less CPU per request (0.42 -> 0.38 ms). In the render process the defaults cost 33-46 ms of
# collection per chart render on average (a full collection of ~65 ms every other render).
GC_THRESHOLDS = (20_000, 10, 10)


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
