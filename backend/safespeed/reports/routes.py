"""The bridge chart sheet over HTTP: a vessel's stored chart as PDF or HTML, and a stateless PDF of
an estimate. An approved chart downloads byte-identical every time: everything on the sheet comes
from the stored chart and the approval record, nothing from the request's clock."""

from __future__ import annotations

import datetime as dt
import json
import uuid
from collections.abc import Callable
from typing import Annotated, Any, Literal, TypeVar
from urllib.parse import quote

from fastapi import APIRouter, Request, Response
from pydantic import BaseModel, ConfigDict, Field

from .. import __version__
from ..accounts.deps import RenderingPrincipal, read_by_hand
from ..api_types import file_response, path_parameter, query_model
from ..problems import invalid
from ..routing import AuthorisedFirstRoute
from ..settings import Settings
from ..vessels import engine
from ..vessels.charts import (
    CACHE,
    CACHE_CONTROL,
    Found,
    SheetRead,
    SheetState,
    answer_of,
    cached_answer,
    computed,
    not_modified,
    sheet_read,
)
from ..vessels.deps import principal_and_sheet_state
from ..vessels.schemas import EstimateChartRequest
from .render import MAX_BANDS, MAX_SEAT_ROWS, render_chart_html, render_chart_pdf, sheet_from_chart
from .sheets import rendered, sheet_response

router = APIRouter(tags=["charts"], route_class=AuthorisedFirstRoute)

Lang = Literal["ja", "en"]
PDF_MEDIA_TYPE = "application/pdf"
T = TypeVar("T")
# The HTML view is the PDF's own page: inline styles, inline SVG and the QR as a data: image; nothing fetched.
HTML_VIEW_CSP = "default-src 'none'; style-src 'unsafe-inline'; img-src data:; frame-ancestors 'self'"


class EstimateChartPdfRequest(EstimateChartRequest):
    # Not the JSON estimate's examples (they lack the name): a sheet is rendered, not checked against a schema.
    model_config = ConfigDict(json_schema_extra=None)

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
        raise invalid(
            rows_field,
            "too many seat rows for the one-page sheet",
            f"at most {MAX_SEAT_ROWS} seat rows",
            "too_long",
            {"max_length": MAX_SEAT_ROWS},
        )
    if len(chart["bands_m"]) > MAX_BANDS:
        raise invalid(
            bands_field,
            "too many wave bands for the one-page sheet",
            f"at most {MAX_BANDS} bands",
            "too_long",
            {"max_length": MAX_BANDS},
        )


# What the API adds to the engine's chart dict; the sheet prints the engine's dict.
_DOCUMENT_EXTRAS = ("digest", "inputs", "options", "warnings")


def _vessel_sheet(settings: Settings, view: SheetRead, answer: tuple[str, bytes]) -> dict[str, Any]:
    digest, body = answer
    chart = {k: v for k, v in json.loads(body).items() if k not in _DOCUMENT_EXTRAS}
    _check_fits(chart, "seat_rows", "options.bands_m")
    approval = None
    if view.approval is not None:
        approval = {**view.approval, "verify_url": verify_url(settings, view.approval["number"])}
    return sheet_from_chart(
        chart,
        name=view.inputs.name,
        registration=view.inputs.registration_number,
        generated_at=view.approval["date"] if view.approval is not None else view.inputs.created_at,
        approval=approval,
        revision=view.inputs.number,
        digest=digest,
        # the operator's zone and yellow rule: the sheet is theirs, printed and read on their bridge
        time_zone=view.time_zone,
        yellow_rule=view.yellow_rule,  # type: ignore[arg-type]  # stored from YELLOW_RULES only
    )


def sheet_etag(digest: str, state: SheetState, lang: str, kind: str) -> str:
    """What a vessel sheet's bytes depend on: the stored chart, the approval state, the language, the
    format, the time zone, the yellow rule and the renderer."""
    approval = "draft" if state.approval_number is None else f"{state.approval_number}.{state.approval_status}"
    return f'"{digest}.{approval}.{lang}.{kind}.{state.time_zone}.{state.yellow_rule}.{__version__}"'


def _etag(sheet: dict[str, Any], lang: str, kind: str) -> str:
    approval = sheet["approval"] or {}
    state = SheetState(approval.get("number"), approval.get("status"), sheet["time_zone"], sheet["yellow_rule"])
    return sheet_etag(sheet["chart_digest"], state, lang, kind)


def _filename(subject: uuid.UUID | str, revision: int | None, lang: str) -> str:
    numbered = f"-r{revision}" if revision is not None else ""
    return f"safespeed-chart-{subject}{numbered}-{lang}.pdf"


async def _read_sheet(request: Request, settings: Settings, found: Found, state: SheetState) -> dict[str, Any]:
    """The sheet of the revision `found` read, on a read session (nothing stored), its chart computed in
    the chart engine's process if this process has not got it."""
    async with request.app.state.reads.session() as db:
        view = await db.run(sheet_read, found, state.time_zone, state.yellow_rule)
    return _vessel_sheet(settings, view, await answer_of(view.plan))


class SheetQuery(BaseModel):
    lang: Lang = "ja"
    revision: Annotated[int | None, Field(ge=1, le=1_000_000, description="the revision (default: current)")] = None


_sheet_vessel_id, _VESSEL_ID_DOC = path_parameter("vessel_id", uuid.UUID, "the vessel")
_sheet_query, _SHEET_QUERY_DOC = query_model(SheetQuery)
_SHEET_PARAMETERS = {
    "parameters": [
        _VESSEL_ID_DOC,
        *_SHEET_QUERY_DOC["parameters"],
        {
            "name": "If-None-Match",
            "in": "header",
            "required": False,
            "schema": {"type": "string"},
            "description": "the ETag of a copy the client holds: 304 if it is still the sheet",
        },
    ]
}


def _pdf_headers(vessel_id: uuid.UUID, revision: int, lang: str) -> dict[str, str]:
    return {"Content-Disposition": f'inline; filename="{_filename(vessel_id, revision, lang)}"'}


def _html_headers(vessel_id: uuid.UUID, revision: int, lang: str) -> dict[str, str]:
    return {"Content-Security-Policy": HTML_VIEW_CSP, "X-Frame-Options": "SAMEORIGIN"}


Render = Callable[[dict[str, Any], str], bytes | str]
# kind → how it renders, its media type and its own headers
_SHEET_KINDS: dict[str, tuple[Render, str, Callable[[uuid.UUID, int, str], dict[str, str]]]] = {
    "pdf": (render_chart_pdf, PDF_MEDIA_TYPE, _pdf_headers),
    "html": (render_chart_html, "text/html; charset=utf-8", _html_headers),
}


async def _sheet_inputs(request: Request) -> tuple[uuid.UUID, SheetQuery]:
    return _sheet_vessel_id(request), await _sheet_query(request) or SheetQuery()


async def _vessel_sheet_response(request: Request, kind: str) -> Response:
    """A vessel's sheet. Warm (its chart and its bytes in this process), one read on the event loop
    answers: who is calling, which revision, its chart and its approval state, which name the ETag;
    a 304 or the kept bytes follow with no session and no sheet built. Otherwise the sheet is read on
    a read session and rendered in the render process. Parameters read by hand, as the chart route's."""
    vessel_id, query = await read_by_hand(request, _sheet_inputs)
    render, media_type, own_headers = _SHEET_KINDS[kind]
    if_none_match = request.headers.get("If-None-Match")
    principal, found, state = await principal_and_sheet_state(request, vessel_id, query.revision)
    headers = own_headers(vessel_id, found.revision_number, query.lang)
    answer = cached_answer(found)
    if answer is not None:
        etag = sheet_etag(answer[0], state, query.lang, kind)
        if not_modified(etag, if_none_match):
            return Response(status_code=304, headers={"ETag": etag, "Cache-Control": CACHE_CONTROL})
        content = CACHE.get(("sheet", etag))
        if content is not None:
            return Response(
                content, media_type=media_type, headers={"ETag": etag, "Cache-Control": CACHE_CONTROL, **headers}
            )
    sheet = await _read_sheet(request, request.app.state.settings, found, state)
    return await sheet_response(
        _etag(sheet, query.lang, kind),
        if_none_match,
        render,
        sheet,
        query.lang,
        media_type,
        headers,
        principal.organisation_id,
    )


@router.get(
    "/vessels/{vessel_id}/chart.pdf",
    response_class=Response,
    responses={200: file_response(PDF_MEDIA_TYPE, "the one-page bridge chart")},
    openapi_extra=_SHEET_PARAMETERS,
)
async def vessel_chart_pdf(request: Request) -> Response:
    """The bridge chart of a revision (current by default) as the one-page A4 PDF: DRAFT until the
    revision is approved, then with the approval number, date, organisation and verification QR.
    ETag and If-None-Match (304); rendered once per ETag and worker."""
    return await _vessel_sheet_response(request, "pdf")


@router.get(
    "/vessels/{vessel_id}/chart.html",
    response_class=Response,
    responses={200: file_response("text/html", "the sheet as a web page")},
    openapi_extra=_SHEET_PARAMETERS,
)
async def vessel_chart_html(request: Request) -> Response:
    """The same sheet as an HTML page (the PDF's template), for the browser."""
    return await _vessel_sheet_response(request, "html")


@router.post(
    "/estimate/chart.pdf",
    response_class=Response,
    tags=["estimate"],
    responses={
        200: file_response(PDF_MEDIA_TYPE, "a draft bridge chart"),
        429: {"description": "Too many sheets rendered for this user or token (Retry-After)"},
    },
)
async def estimate_chart_pdf(body: EstimateChartPdfRequest, principal: RenderingPrincipal) -> Response:
    """A draft sheet for particulars that are not stored: the body of POST /estimate/chart plus the
    name and registration to print and the language. Rendered for each request: limited per user or
    token (429 with Retry-After)."""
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
    content = await rendered(render_chart_pdf, sheet, body.lang, principal.organisation_id)
    return Response(
        content,
        media_type=PDF_MEDIA_TYPE,
        headers={"Content-Disposition": f'inline; filename="{_filename(sheet["chart_digest"][:12], None, body.lang)}"'},
    )
