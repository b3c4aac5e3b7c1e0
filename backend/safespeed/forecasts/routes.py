from __future__ import annotations

import datetime as dt
import re
import uuid
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Depends, File, Form, Query, Response, UploadFile, status

from ..accounts.deps import AppSettings, CurrentPrincipal, DbSession, ProviderAdministrator, ReadDb, RenderingPrincipal
from ..api_types import file_response
from ..problems import invalid, not_found
from ..reports.departures import MAX_DEPARTURES, MAX_SEAT_ROWS, render_departures_pdf, sheet_from_departures
from ..reports.sheets import rendered
from ..routing import AuthorisedFirstRoute
from ..vessels.access import require_editor
from ..vessels.deps import OperatedVessel, OperatedVesselRead
from ..vessels.models import Vessel
from ..vessels.voyage_routes import route_of
from . import service
from .planner import DEFAULT_HOURS, MAX_HOURS
from .schemas import DeparturesOut, ForecastOut, ProviderIn, ProviderOut

router = APIRouter(tags=["forecasts and departures"], route_class=AuthorisedFirstRoute)

UPLOAD_PATH = re.compile(r"^/api/v1/vessels/[^/]+/routes/[^/]+/forecast$")
"""The forecast upload's body is a file (GRIB2 is binary): limited in size, never scanned as JSON."""


def editable_vessel(vessel: OperatedVessel, principal: CurrentPrincipal) -> Vessel:
    """The vessel, if this principal edits it: checked before the upload is read (authorisation first)."""
    require_editor(principal, vessel)
    return vessel


EditableVessel = Annotated[Vessel, Depends(editable_vessel)]


def _moment(value: str | None, field: str, *, local: bool = False) -> dt.datetime | None:
    """`local`: a time without a UTC offset is kept naive, for the route's time zone to place."""
    if value is None or not value.strip():
        return None
    text = {"value": value.strip()[:40]}
    try:
        moment = dt.datetime.fromisoformat(value.strip())
    except ValueError:
        raise invalid(
            field,
            f"{field} is not a date and time",
            "ISO 8601 with offset, e.g. 2026-12-16T06:00+09:00",
            "forecast_not_a_time",
            text,
        ) from None
    if moment.tzinfo is None and not local:
        raise invalid(field, f"{field} has no UTC offset", "ISO 8601 with Z or ±hh:mm", "forecast_time_no_offset", text)
    if not 2000 <= moment.year <= 2100:
        raise invalid(
            field,
            f"{field} is out of range",
            "a date and time in the years 2000 to 2100",
            "forecast_time_out_of_range",
            {**text, "min_year": 2000, "max_year": 2100},
        )
    return moment if moment.tzinfo is None else moment.astimezone(dt.timezone.utc)


@router.post(
    "/vessels/{vessel_id}/routes/{route_id}/forecast", response_model=ForecastOut, status_code=status.HTTP_201_CREATED
)
async def upload_forecast(
    route_id: uuid.UUID,
    vessel: EditableVessel,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    file: Annotated[
        list[UploadFile],
        File(
            description="GRIB2, Open-Meteo Marine JSON or CSV (format detected); repeated, or one zip or tar, "
            "for a run's GRIB2 files (one forecast step each, as the services publish them)"
        ),
    ],
    issued_at: Annotated[
        str | None,
        Form(
            description="the forecast's issue time (JSON and CSV; GRIB2 carries its own), ISO 8601; without a "
            "UTC offset in the route's time zone. Given, it is used over a CSV's `# issued_at:` line"
        ),
    ] = None,
) -> Any:
    """A forecast for the route, sampled along its waypoints and stored. Refused (422, nothing stored)
    when malformed, when it does not cover the route, or when older than the configured age."""
    files = [(part.filename or "forecast", await part.read()) for part in file]
    moment = _moment(issued_at, "issued_at", local=True)
    record = await _in_thread(service.upload_forecast, db, principal, vessel, route_id, files, moment, settings)
    return service.forecast_view(record, settings, service.utcnow())


async def _in_thread(fn, *args):
    # The parse (ecCodes, numpy) and the database work are blocking: off the event loop.
    import anyio.to_thread

    return await anyio.to_thread.run_sync(lambda: fn(*args))


@router.post(
    "/vessels/{vessel_id}/routes/{route_id}/forecast/fetch",
    response_model=ForecastOut,
    status_code=status.HTTP_201_CREATED,
)
def fetch_forecast(
    route_id: uuid.UUID, vessel: EditableVessel, principal: CurrentPrincipal, db: DbSession, settings: AppSettings
) -> Any:
    """The route's forecast from the organisation's provider (GRIB2 drop directory, Open-Meteo), stored."""
    record = service.pull_forecast(db, principal, vessel, route_id, settings)
    return service.forecast_view(record, settings, service.utcnow())


def _latest_forecast(db, vessel: Vessel, route_id: uuid.UUID, settings) -> dict[str, Any]:
    record = service.latest_forecast(db, route_of(db, vessel, route_id))
    if record is None:
        raise not_found("forecast for this route")
    return service.forecast_view(record, settings, service.utcnow())


@router.get("/vessels/{vessel_id}/routes/{route_id}/forecast", response_model=ForecastOut)
async def get_forecast(route_id: uuid.UUID, vessel: OperatedVesselRead, db: ReadDb, settings: AppSettings) -> Any:
    """The route's newest forecast: its source, issue time and age (stale says whether it is still used)."""
    return await db.run(_latest_forecast, vessel, route_id, settings)


HoursQuery = Annotated[float, Query(gt=0, le=MAX_HOURS, allow_inf_nan=False, description="hours from `from`")]
CROSSING_SPEED_MIN_KN = 1.0
"""Slower than this a passage is no crossing (and at 1e-10 kn its length in time overflows)."""
SpeedQuery = Annotated[
    float | None,
    Query(ge=CROSSING_SPEED_MIN_KN, le=100, allow_inf_nan=False, description="crossing speed [kn]"),
]


@router.get("/vessels/{vessel_id}/routes/{route_id}/departures", response_model=DeparturesOut)
def departures(
    route_id: uuid.UUID,
    vessel: OperatedVessel,
    db: DbSession,
    settings: AppSettings,
    from_: Annotated[str | None, Query(alias="from", description="ISO 8601 with offset; default now")] = None,
    hours: HoursQuery = DEFAULT_HOURS,
    speed: SpeedQuery = None,
) -> Any:
    """Every departure (the route's timetable, else every hour): every forecast sea on its passage briefed
    by the vessel's briefing (the approved chart its ceiling), per seat row the most restrictive, with the
    sea that binds it and how its T1 came from the forecast's period."""
    return service.departures_view(db, vessel, route_id, _moment(from_, "from"), hours, speed, settings)


@router.get(
    "/vessels/{vessel_id}/routes/{route_id}/departures.pdf",
    response_class=Response,
    responses={
        200: file_response("application/pdf", "the one-page departures sheet"),
        429: {"description": "Too many sheets rendered for this user or token (Retry-After)"},
    },
)
async def departures_pdf(
    route_id: uuid.UUID,
    vessel: OperatedVessel,
    principal: RenderingPrincipal,
    db: DbSession,
    settings: AppSettings,
    from_: Annotated[str | None, Query(alias="from", description="ISO 8601 with offset; default this UTC hour")] = None,
    hours: HoursQuery = DEFAULT_HOURS,
    speed: SpeedQuery = None,
    lang: Literal["ja", "en"] = "ja",
) -> Response:
    """The departures above on one A4 page for the morning meeting. The times printed are the forecast's
    issue and `from`, so the same forecast and `from` give the same bytes."""
    start = _moment(from_, "from") or service.utcnow().replace(minute=0, second=0, microsecond=0)
    plan = await _in_thread(service.departures_view, db, vessel, route_id, start, hours, speed, settings)
    sheet = sheet_from_departures(plan)
    if len(sheet["departures"]) > MAX_DEPARTURES:
        raise invalid("hours", "too many departures for the one-page sheet", f"at most {MAX_DEPARTURES} departures")
    if len(sheet["labels"]) > MAX_SEAT_ROWS:
        raise invalid("seat_rows", "too many seat rows for the one-page sheet", f"at most {MAX_SEAT_ROWS} seat rows")
    filename = f"safespeed-departures-{route_id}-{sheet['from'][:13].replace(':', '')}-{lang}.pdf"
    # In the render process, as every sheet: a burst of downloads holds no thread the JSON API needs.
    return Response(
        await rendered(render_departures_pdf, sheet, lang, principal.organisation_id),
        media_type="application/pdf",
        headers={"Content-Disposition": f'inline; filename="{filename}"'},
    )


@router.get("/forecast-provider", response_model=ProviderOut)
async def get_provider(principal: CurrentPrincipal, db: ReadDb, settings: AppSettings) -> ProviderOut:
    kind = await db.run(service.provider_kind, principal.organisation_id)
    return ProviderOut(kind=kind, available=_available(settings))


@router.put("/forecast-provider", response_model=ProviderOut)
def put_provider(
    body: ProviderIn, principal: ProviderAdministrator, db: DbSession, settings: AppSettings
) -> ProviderOut:
    """The organisation's forecast provider (org admins); only kinds this installation is configured for."""
    return ProviderOut(kind=service.set_provider(db, principal, body.kind, settings), available=_available(settings))


def _available(settings) -> list[str]:
    return (
        ["upload"]
        + (["gpv_grib2_directory"] if settings.forecast_grib2_dir else [])
        + (["open_meteo"] if settings.forecast_open_meteo_url else [])
    )
