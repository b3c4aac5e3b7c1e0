"""Rendered sheets served: the render process of each app process, each organisation's share of it, the
rendered bytes kept in the one cache under their ETag, and the HTTP answers (ETag, 304) that every sheet
route and the briefing give."""

from __future__ import annotations

import asyncio
import functools
import uuid
import weakref
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any

from fastapi import Response
from fastapi.encoders import jsonable_encoder

from ..processes import ChildProcess, InFlight, settle_memory
from ..vessels import engine
from ..vessels.charts import CACHE, CACHE_CONTROL, not_modified

# Sheets render in a process of their own per app process (RENDER_PROCESS, processes.ChildProcess), at
# a lower CPU priority than the app's and the chart engine's: a render takes about 0.25 s of CPU, and the
# JSON API must not wait for a burst of downloads. One process: the renderer is serialised anyway
# (Pango and fontconfig), and a burst queues there. A rendered sheet is kept in the one cache under its
# ETag, which names everything its bytes depend on (an approved sheet's bytes are kept as they are). The
# sheet handed over is plain data.
RENDER_NICENESS = 10
WARM_UP_SHEET_NAME = "warm-up"


def _ready() -> None:
    """In the render process, before the first download: one small sheet rendered, so that WeasyPrint,
    the fonts (a 6 MB face shaped by HarfBuzz), the templates and the stylesheets are loaded (the first
    render in a new process took 0.3-0.6 s more than the next); then the collector settled as in a
    serving process (processes.settle_memory)."""
    from ..method import Hull, SeatRow, build_chart
    from .render import render_chart_pdf, sheet_from_chart

    chart = build_chart(Hull(20.0, 4.0, 12.5), [SeatRow(7.0, "1")], 30.0).as_dict()
    render_chart_pdf(sheet_from_chart(chart, name=WARM_UP_SHEET_NAME, generated_at="2026-01-01T00:00:00Z"))
    settle_memory()


RENDER_PROCESS = ChildProcess(RENDER_NICENESS, ready=_ready)
_RENDERING = InFlight()
RENDERS_IN_FLIGHT_PER_ORGANISATION = 2
"""An organisation's renders in the render process's queue at once; its others wait in the app, so that
one organisation's burst delays another's sheet by this many renders (per organisation) at most."""


class _Shares:
    """Each organisation's share of the renderer: a semaphore per organisation and event loop (asyncio's
    primitives belong to one loop; the tests' clients run several)."""

    def __init__(self) -> None:
        self._by_loop: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, dict[uuid.UUID, asyncio.Semaphore]]
        self._by_loop = weakref.WeakKeyDictionary()

    def of(self, organisation_id: uuid.UUID) -> asyncio.Semaphore:
        shares = self._by_loop.setdefault(asyncio.get_running_loop(), {})
        share = shares.get(organisation_id)
        if share is None:
            share = shares[organisation_id] = asyncio.Semaphore(RENDERS_IN_FLIGHT_PER_ORGANISATION)
        return share


_SHARES = _Shares()


def _submit(render: Callable[[dict[str, Any], str], bytes | str], sheet: dict[str, Any], lang: str) -> Future:
    return RENDER_PROCESS.submit(_render_bytes, render, sheet, lang)


def _render_bytes(render: Callable[[dict[str, Any], str], bytes | str], sheet: dict[str, Any], lang: str) -> bytes:
    content = render(sheet, lang)
    return content.encode() if isinstance(content, str) else content


async def rendered(
    render: Callable[[dict[str, Any], str], bytes | str], sheet: dict[str, Any], lang: str, organisation_id: uuid.UUID
) -> bytes:
    """The sheet rendered in the render process, within the organisation's share of it."""
    async with _SHARES.of(organisation_id):
        return await asyncio.wrap_future(_submit(render, sheet, lang))


async def _render_once(
    key: tuple,
    render: Callable[[dict[str, Any], str], bytes | str],
    sheet: dict[str, Any],
    lang: str,
    organisation_id: uuid.UUID,
) -> bytes:
    """The sheet rendered and kept under key; requests for a sheet already being rendered wait for
    that render instead of queueing another (a burst of one sheet costs one render)."""
    async with _SHARES.of(organisation_id):
        future = _RENDERING.future(key, lambda: _submit(render, sheet, lang), functools.partial(CACHE.put, key))
        return await asyncio.wrap_future(future)


async def sheet_response(
    etag: str,
    if_none_match: str | None,
    render: Callable[[dict[str, Any], str], bytes | str],
    sheet: dict[str, Any],
    lang: str,
    media_type: str,
    headers: dict[str, str],
    organisation_id: uuid.UUID,
) -> Response:
    """304 if the client has this ETag; else the sheet's bytes, from the cache or rendered in the render
    process (within the calling organisation's share of it)."""
    head = {"ETag": etag, "Cache-Control": CACHE_CONTROL}
    if not_modified(etag, if_none_match):
        return Response(status_code=304, headers=head)
    key = ("sheet", etag)
    content = CACHE.get(key)
    if content is None:
        content = await _render_once(key, render, sheet, lang, organisation_id)
    return Response(content, media_type=media_type, headers={**head, **headers})


def etagged_json(document: Any, if_none_match: str | None) -> Response:
    """A JSON document with an ETag of its canonical bytes, and a 304 when the client has them."""
    text = engine.canonical_json(jsonable_encoder(document))
    body, etag = text.encode(), f'"{engine.sha256_hex(text)}"'
    head = {"ETag": etag, "Cache-Control": CACHE_CONTROL}
    if not_modified(etag, if_none_match):
        return Response(status_code=304, headers=head)
    return Response(body, media_type="application/json", headers=head)
