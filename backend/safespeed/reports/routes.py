"""The bridge chart sheet over HTTP: a vessel's stored chart as PDF or HTML, and a stateless PDF of
an estimate. An approved chart downloads byte-identical every time: everything on the sheet comes
from the stored chart and the approval record, nothing from the request's clock."""

from __future__ import annotations

import asyncio
import datetime as dt
import json
import threading
import uuid
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Annotated, Any, Literal, TypeVar
from urllib.parse import quote

import anyio.to_thread
from sqlalchemy import select
from fastapi import APIRouter, Header, Query, Response
from fastapi.encoders import jsonable_encoder
from pydantic import Field

from ..hardening import AuthorisedFirstRoute
from .. import __version__
from ..accounts.deps import AppSettings, CurrentPrincipal, DbSession
from ..accounts.models import Organisation
from ..problems import invalid
from ..settings import Settings
from ..vessels import engine
from ..vessels.models import Vessel
from ..vessels.schemas import EstimateChartRequest
from ..vessels.charts import CACHE, CACHE_CONTROL, ChartView, chart_view, computed, not_modified
from .render import MAX_BANDS, MAX_SEAT_ROWS, render_chart_html, render_chart_pdf, sheet_from_chart

router = APIRouter(tags=["charts"], route_class=AuthorisedFirstRoute)

Lang = Literal["ja", "en"]
PDF_MEDIA_TYPE = "application/pdf"
T = TypeVar("T")
# The HTML view is the PDF's own page: inline styles, inline SVG and the QR as a data: image; nothing fetched.
HTML_VIEW_CSP = "default-src 'none'; style-src 'unsafe-inline'; img-src data:; frame-ancestors 'self'"


class EstimateChartPdfRequest(EstimateChartRequest):
    name: Annotated[str, Field(min_length=1, max_length=200)]
    registration_number: Annotated[str, Field(max_length=40)] | None = None
    lang: Lang = "ja"
    generated_at: dt.datetime | None = None
    """Printed as the generation time; default now. Send it to get the same bytes again."""


def verify_url(settings: Settings, approval_number: str) -> str:
    """The public verification page of the browser app, which the QR code on the sheet opens."""
    return f"{settings.public_base_url.rstrip('/')}/verify/{quote(approval_number, safe='')}"


def _check_fits(chart: dict[str, Any], rows_field: str, bands_field: str) -> None:
    if len(chart["rows"]) > MAX_SEAT_ROWS:
        raise invalid(rows_field, "too many seat rows for the one-page sheet", f"at most {MAX_SEAT_ROWS} seat rows",
                      "too_long", {"max_length": MAX_SEAT_ROWS})
    if len(chart["bands_m"]) > MAX_BANDS:
        raise invalid(bands_field, "too many wave bands for the one-page sheet", f"at most {MAX_BANDS} bands",
                      "too_long", {"max_length": MAX_BANDS})


# What the API adds to the engine's chart dict; the sheet prints the engine's dict.
_DOCUMENT_EXTRAS = ("digest", "inputs", "options", "warnings")


def _vessel_sheet(db, settings: Settings, view: ChartView) -> dict[str, Any]:
    chart = {k: v for k, v in json.loads(view.body).items() if k not in _DOCUMENT_EXTRAS}
    _check_fits(chart, "seat_rows", "options.bands_m")
    approval = None
    if view.approval is not None:
        organisation = db.get(Organisation, view.approval.approving_organisation_id)
        approval = {
            "number": view.approval.number,
            "date": view.approval.approved_at,
            "organisation": organisation.name,
            "verify_url": verify_url(settings, view.approval.number),
            "status": view.approval.status,
        }
    return sheet_from_chart(
        chart,
        name=view.inputs.name,
        registration=view.inputs.registration_number,
        generated_at=view.approval.approved_at if view.approval is not None else view.inputs.created_at,
        approval=approval,
        revision=view.inputs.number,
        digest=view.digest,
        # the operator's zone: the sheet is theirs, printed and read on their bridge
        time_zone=db.scalar(select(Organisation.time_zone).join(Vessel, Vessel.organisation_id == Organisation.id)
                            .where(Vessel.id == view.inputs.vessel_id)),
    )


def _etag(sheet: dict[str, Any], lang: str, kind: str) -> str:
    """What the bytes depend on: the stored chart, the approval state, the language, the format and
    the renderer."""
    approval = sheet["approval"]
    state = "draft" if approval is None else f"{approval['number']}.{approval['status']}"
    return f'"{sheet["chart_digest"]}.{state}.{lang}.{kind}.{sheet["time_zone"]}.{__version__}"'


def _filename(sheet: dict[str, Any], lang: str, vessel_id: uuid.UUID | None = None) -> str:
    revision = f"-r{sheet['revision']}" if sheet["revision"] is not None else ""
    subject = vessel_id or sheet["chart_digest"][:12]
    return f"safespeed-chart-{subject}{revision}-{lang}.pdf"


# Sheets render in RENDER, one thread (the renderer is serialised anyway: Pango and fontconfig are
# not thread-safe), so a burst of downloads queues there and never takes the worker threads the
# JSON API's database work needs. A rendered sheet is kept in the one cache under its ETag, which
# names everything its bytes depend on (an approved sheet's bytes are kept as they are).
RENDER = ThreadPoolExecutor(1, thread_name_prefix="sheet-render")


_rendering: dict[tuple, Future] = {}
_rendering_lock = threading.Lock()


async def rendered(render: Callable[..., T], *args: Any) -> T:
    return await asyncio.wrap_future(RENDER.submit(render, *args))


async def _render_once(key: tuple, render: Callable[[dict[str, Any], str], bytes | str], sheet: dict[str, Any],
                       lang: str) -> bytes:
    """The sheet rendered and kept under key; requests for a sheet already being rendered wait for
    that render instead of queueing another (a burst of one sheet costs one render)."""
    with _rendering_lock:
        future = _rendering.get(key)
        if future is None:
            future = _rendering[key] = RENDER.submit(_render_and_keep, key, render, sheet, lang)
    return await asyncio.wrap_future(future)


def _render_and_keep(key: tuple, render: Callable[[dict[str, Any], str], bytes | str], sheet: dict[str, Any],
                     lang: str) -> bytes:
    try:
        content = render(sheet, lang)
        content = content.encode() if isinstance(content, str) else content
        CACHE.put(key, content)
        return content
    finally:
        with _rendering_lock:
            _rendering.pop(key, None)


async def _read_sheet(db, principal, settings: Settings, vessel_id: uuid.UUID, revision: int | None) -> dict[str, Any]:
    def read() -> dict[str, Any]:
        sheet = _vessel_sheet(db, settings, chart_view(db, principal, vessel_id, revision))
        db.rollback()
        return sheet

    return await anyio.to_thread.run_sync(read)


async def sheet_response(etag: str, if_none_match: str | None, render: Callable[[dict[str, Any], str], bytes | str],
                         sheet: dict[str, Any], lang: str, media_type: str, headers: dict[str, str]) -> Response:
    """304 if the client has this ETag; else the sheet's bytes, from the cache or rendered in RENDER."""
    head = {"ETag": etag, "Cache-Control": CACHE_CONTROL}
    if not_modified(etag, if_none_match):
        return Response(status_code=304, headers=head)
    key = ("sheet", etag)
    content = CACHE.get(key)
    if content is None:
        content = await _render_once(key, render, sheet, lang)
    return Response(content, media_type=media_type, headers={**head, **headers})


def etagged_json(document: Any, if_none_match: str | None) -> Response:
    """A JSON document with an ETag of its canonical bytes, and a 304 when the client has them."""
    text = engine.canonical_json(jsonable_encoder(document))
    body, etag = text.encode(), f'"{engine.sha256_hex(text)}"'
    head = {"ETag": etag, "Cache-Control": CACHE_CONTROL}
    if not_modified(etag, if_none_match):
        return Response(status_code=304, headers=head)
    return Response(body, media_type="application/json", headers=head)


@router.get("/vessels/{vessel_id}/chart.pdf", response_class=Response,
            responses={200: {"content": {PDF_MEDIA_TYPE: {}}, "description": "the one-page bridge chart"}})
async def vessel_chart_pdf(
    vessel_id: uuid.UUID,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    lang: Lang = "ja",
    revision: Annotated[int | None, Query(ge=1, le=1_000_000)] = None,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    """The bridge chart of a revision (current by default) as the one-page A4 PDF: DRAFT until the
    revision is approved, then with the approval number, date, organisation and verification QR.
    ETag and If-None-Match (304); rendered once per ETag and worker."""
    sheet = await _read_sheet(db, principal, settings, vessel_id, revision)
    return await sheet_response(_etag(sheet, lang, "pdf"), if_none_match, render_chart_pdf, sheet, lang, PDF_MEDIA_TYPE,
                                {"Content-Disposition": f'inline; filename="{_filename(sheet, lang, vessel_id)}"'})


@router.get("/vessels/{vessel_id}/chart.html", response_class=Response,
            responses={200: {"content": {"text/html": {}}, "description": "the sheet as a web page"}})
async def vessel_chart_html(
    vessel_id: uuid.UUID,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    lang: Lang = "ja",
    revision: Annotated[int | None, Query(ge=1, le=1_000_000)] = None,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    """The same sheet as an HTML page (the PDF's template), for the browser."""
    sheet = await _read_sheet(db, principal, settings, vessel_id, revision)
    return await sheet_response(_etag(sheet, lang, "html"), if_none_match, render_chart_html, sheet, lang,
                                "text/html; charset=utf-8",
                                {"Content-Security-Policy": HTML_VIEW_CSP, "X-Frame-Options": "SAMEORIGIN"})


@router.post("/estimate/chart.pdf", response_class=Response, tags=["estimate"],
             responses={200: {"content": {PDF_MEDIA_TYPE: {}}, "description": "a draft bridge chart"}})
async def estimate_chart_pdf(body: EstimateChartPdfRequest, principal: CurrentPrincipal) -> Response:
    """A draft sheet for particulars that are not stored: the body of POST /estimate/chart plus the
    name and registration to print and the language."""
    particulars = body.particulars.model_dump()
    rows = engine.seat_rows_with_ss([r.model_dump() for r in body.seat_rows], particulars["lpp_m"])
    options = engine.resolved_options(body.options.model_dump(), particulars)
    chart = await computed(engine.compute_chart, particulars, rows, options)
    _check_fits(chart, "seat_rows", "options.bands_m")
    sheet = sheet_from_chart(
        chart,
        name=body.name,
        registration=body.registration_number,
        generated_at=body.generated_at or dt.datetime.now(dt.timezone.utc),
    )
    content = await rendered(render_chart_pdf, sheet, body.lang)
    return Response(content, media_type=PDF_MEDIA_TYPE,
                    headers={"Content-Disposition": f'inline; filename="{_filename(sheet, body.lang)}"'})
