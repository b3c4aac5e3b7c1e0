from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Any, Literal

import anyio.to_thread
from fastapi import APIRouter, Depends, Header, Query, Response, status
from sqlalchemy.orm import Session

from .. import __version__
from ..accounts.deps import DbSession, ReadDb, RenderingPrincipal, VesselEditor
from ..accounts.models import Organisation
from ..api_types import Page, PageParams, file_response
from ..problems import invalid
from ..reports.briefing import MAX_SEAT_ROWS, render_briefing_pdf, sheet_from_briefing
from ..reports.sheets import etagged_json, sheet_response
from ..routing import AuthorisedFirstRoute
from ..vessels.deps import OperatedVessel, OperatedVesselRead
from ..vessels.models import Vessel
from ..vessels.schemas import WAVE_HEIGHT_MIN_M
from ..vessels.voyage_routes import route_of
from . import service
from .schemas import BriefingOut, RouteIn, RouteOut

router = APIRouter(tags=["routes and briefing"], route_class=AuthorisedFirstRoute)


def _routes_page(db: Session, vessel: Vessel, page: PageParams) -> Page[RouteOut]:
    routes, total = service.list_routes(db, vessel, page.limit, page.offset)
    return Page[RouteOut](
        items=[RouteOut.model_validate(service.route_view(r)) for r in routes],
        total=total,
        limit=page.limit,
        offset=page.offset,
    )


@router.get("/vessels/{vessel_id}/routes", response_model=Page[RouteOut])
async def list_routes(vessel: OperatedVesselRead, db: ReadDb, page: Annotated[PageParams, Depends()]) -> Page[RouteOut]:
    return await db.run(_routes_page, vessel, page)


@router.post("/vessels/{vessel_id}/routes", response_model=RouteOut, status_code=status.HTTP_201_CREATED)
def create_route(body: RouteIn, vessel: OperatedVessel, principal: VesselEditor, db: DbSession) -> RouteOut:
    return RouteOut.model_validate(service.route_view(service.create_route(db, principal, vessel, body)))


def _route_out(db: Session, vessel: Vessel, route_id: uuid.UUID) -> RouteOut:
    return RouteOut.model_validate(service.route_view(route_of(db, vessel, route_id)))


@router.get("/vessels/{vessel_id}/routes/{route_id}", response_model=RouteOut)
async def get_route(route_id: uuid.UUID, vessel: OperatedVesselRead, db: ReadDb) -> RouteOut:
    return await db.run(_route_out, vessel, route_id)


@router.delete("/vessels/{vessel_id}/routes/{route_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_route(route_id: uuid.UUID, vessel: OperatedVessel, principal: VesselEditor, db: DbSession) -> Response:
    service.delete_route(db, principal, vessel, route_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


# The briefing's query, shared by the JSON and the PDF so that both refuse the same input the same way.
HsQuery = Annotated[float, Query(ge=WAVE_HEIGHT_MIN_M, le=20, allow_inf_nan=False, description="forecast H1/3 [m]")]
T1Query = Annotated[float | None, Query(gt=0, le=30, allow_inf_nan=False, description="forecast mean period [s]")]
SpeedQuery = Annotated[float | None, Query(gt=0, le=100, allow_inf_nan=False, description="crossing speed [kn]")]


# The body is the canonical bytes its ETag names (etagged_json): the model documents it, tests hold the bytes to it.
@router.get(
    "/vessels/{vessel_id}/briefing",
    responses={200: {"model": BriefingOut}, 304: {"description": "If-None-Match names this answer"}},
)
def briefing(
    vessel: OperatedVessel,
    db: DbSession,
    hs: HsQuery,
    t1: T1Query = None,
    speed: SpeedQuery = None,
    route: uuid.UUID | None = None,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    """Today's sea on the current revision: per seat row the highest speed under −1 G within the bounding
    chart (the approved one, else the current default chart; `bounding_chart` names it), the rows to
    close at the crossing speed (default: the service speed), what slowing down costs on the route, and
    the verdict: sail, close rows, or suspend (above the chart's top band, or no row open).
    ETag of the answer's bytes; If-None-Match → 304."""
    return etagged_json(service.briefing_of(db, vessel, hs, t1, speed, route), if_none_match)


@router.get(
    "/vessels/{vessel_id}/briefing.pdf",
    response_class=Response,
    responses={
        200: file_response("application/pdf", "the one-page A4 briefing"),
        429: {"description": "Too many sheets rendered for this user or token (Retry-After)"},
    },
)
async def briefing_pdf(
    vessel: OperatedVessel,
    principal: RenderingPrincipal,
    db: DbSession,
    hs: HsQuery,
    t1: T1Query = None,
    speed: SpeedQuery = None,
    route: uuid.UUID | None = None,
    lang: Literal["ja", "en"] = "ja",
    issued_at: Annotated[
        dt.datetime | None, Query(description="the forecast's issue time; default: this UTC minute")
    ] = None,
    if_none_match: Annotated[str | None, Header()] = None,
) -> Response:
    """The briefing above as the one-page A4 sheet for the morning safety meeting. The only time on it
    is issued_at, so the same forecast and issue time give the same bytes."""
    # A forecast is issued in our time; years 1 and 9999 would also overflow turning into UTC.
    if issued_at is not None and not 2000 <= issued_at.year <= 2100:
        raise invalid(
            "issued_at",
            "issued_at is out of range",
            "a date and time in the years 2000 to 2100",
            "out_of_range",
            {"ge": "2000-01-01T00:00:00Z", "lt": "2101-01-01T00:00:00Z"},
        )

    def read() -> tuple[dict[str, Any], str]:
        brief = service.briefing_of(db, vessel, hs, t1, speed, route)
        return brief, db.get_one(Organisation, vessel.organisation_id).time_zone

    brief, time_zone = await anyio.to_thread.run_sync(read)
    if len(brief["rows"]) > MAX_SEAT_ROWS:
        raise invalid(
            "seat_rows",
            "too many seat rows for the one-page briefing",
            f"at most {MAX_SEAT_ROWS} seat rows",
            "too_long",
            {"max_length": MAX_SEAT_ROWS},
        )
    issued = issued_at or dt.datetime.now(dt.timezone.utc).replace(second=0, microsecond=0)
    sheet = sheet_from_briefing(brief, issued_at=issued, time_zone=time_zone)
    filename = f"safespeed-briefing-{vessel.id}-{sheet['issued_at'][:16].replace(':', '')}-{lang}.pdf"
    # The sheet's digest covers everything printed on it (the issue time included).
    etag = f'"{sheet["digest"]}.{lang}.pdf.{__version__}"'
    return await sheet_response(
        etag,
        if_none_match,
        render_briefing_pdf,
        sheet,
        lang,
        "application/pdf",
        {"Content-Disposition": f'inline; filename="{filename}"'},
        principal.organisation_id,
    )
