"""The bridge chart sheet over HTTP: a vessel's stored chart as PDF or HTML, and a stateless PDF of
an estimate. An approved chart downloads byte-identical every time: everything on the sheet comes
from the stored chart and the approval record, nothing from the request's clock."""

from __future__ import annotations

import datetime as dt
import json
import uuid
from typing import Annotated, Any, Literal
from urllib.parse import quote

from fastapi import APIRouter, Query, Response
from pydantic import Field

from .. import __version__
from ..accounts.deps import AppSettings, CurrentPrincipal, DbSession
from ..accounts.models import Organisation
from ..problems import invalid
from ..settings import Settings
from ..vessels import engine
from ..vessels.schemas import EstimateChartRequest
from ..vessels.service import ChartView, chart_view
from .render import MAX_BANDS, MAX_SEAT_ROWS, render_chart_html, render_chart_pdf, sheet_from_chart

# Sync handlers: FastAPI runs them in its thread pool, so a render never blocks the event loop.
router = APIRouter(tags=["charts"])

Lang = Literal["ja", "en"]
PDF_MEDIA_TYPE = "application/pdf"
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


def _vessel_sheet(db, settings: Settings, view: ChartView) -> dict[str, Any]:
    chart = json.loads(view.chart.result_json)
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
        name=view.revision.name,
        registration=view.revision.registration_number,
        generated_at=view.approval.approved_at if view.approval is not None else view.revision.created_at,
        approval=approval,
        revision=view.revision.number,
        digest=view.chart.digest,
        # the operator's zone: the sheet is theirs, printed and read on their bridge
        time_zone=db.get(Organisation, view.vessel.organisation_id).time_zone,
    )


def _etag(sheet: dict[str, Any], lang: str) -> str:
    """What the bytes depend on: the stored chart, the approval state, the language and the renderer."""
    approval = sheet["approval"]
    state = "draft" if approval is None else f"{approval['number']}.{approval['status']}"
    return f'"{sheet["chart_digest"]}.{state}.{lang}.{sheet["time_zone"]}.{__version__}"'


def _filename(sheet: dict[str, Any], lang: str, vessel_id: uuid.UUID | None = None) -> str:
    revision = f"-r{sheet['revision']}" if sheet["revision"] is not None else ""
    subject = vessel_id or sheet["chart_digest"][:12]
    return f"safespeed-chart-{subject}{revision}-{lang}.pdf"


def _pdf_response(sheet: dict[str, Any], lang: str, filename: str, extra_headers: dict[str, str]) -> Response:
    headers = {"Content-Disposition": f'inline; filename="{filename}"', **extra_headers}
    return Response(render_chart_pdf(sheet, lang), media_type=PDF_MEDIA_TYPE, headers=headers)


@router.get("/vessels/{vessel_id}/chart.pdf", response_class=Response,
            responses={200: {"content": {PDF_MEDIA_TYPE: {}}, "description": "the one-page bridge chart"}})
def vessel_chart_pdf(
    vessel_id: uuid.UUID,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    lang: Lang = "ja",
    revision: Annotated[int | None, Query(ge=1, le=1_000_000)] = None,
) -> Response:
    """The bridge chart of a revision (current by default) as the one-page A4 PDF: DRAFT until the
    revision is approved, then with the approval number, date, organisation and verification QR."""
    view = chart_view(db, principal, vessel_id, revision)
    sheet = _vessel_sheet(db, settings, view)
    return _pdf_response(sheet, lang, _filename(sheet, lang, vessel_id), {"ETag": _etag(sheet, lang)})


@router.get("/vessels/{vessel_id}/chart.html", response_class=Response,
            responses={200: {"content": {"text/html": {}}, "description": "the sheet as a web page"}})
def vessel_chart_html(
    vessel_id: uuid.UUID,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    lang: Lang = "ja",
    revision: Annotated[int | None, Query(ge=1, le=1_000_000)] = None,
) -> Response:
    """The same sheet as an HTML page (the PDF's template), for the browser."""
    view = chart_view(db, principal, vessel_id, revision)
    sheet = _vessel_sheet(db, settings, view)
    return Response(render_chart_html(sheet, lang), media_type="text/html; charset=utf-8", headers={
        "ETag": _etag(sheet, lang),
        "Content-Security-Policy": HTML_VIEW_CSP,
        "X-Frame-Options": "SAMEORIGIN",
    })


@router.post("/estimate/chart.pdf", response_class=Response, tags=["estimate"],
             responses={200: {"content": {PDF_MEDIA_TYPE: {}}, "description": "a draft bridge chart"}})
def estimate_chart_pdf(body: EstimateChartPdfRequest, principal: CurrentPrincipal) -> Response:
    """A draft sheet for particulars that are not stored: the body of POST /estimate/chart plus the
    name and registration to print and the language."""
    particulars = body.particulars.model_dump()
    rows = engine.seat_rows_with_ss([r.model_dump() for r in body.seat_rows], particulars["lpp_m"])
    options = engine.resolved_options(body.options.model_dump(), particulars)
    chart = engine.compute_chart(particulars, rows, options)
    _check_fits(chart, "seat_rows", "options.bands_m")
    sheet = sheet_from_chart(
        chart,
        name=body.name,
        registration=body.registration_number,
        generated_at=body.generated_at or dt.datetime.now(dt.timezone.utc),
    )
    return _pdf_response(sheet, body.lang, _filename(sheet, body.lang), {})
