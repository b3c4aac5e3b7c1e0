"""Storing forecasts for a route (uploaded, or pulled from the organisation's provider) and planning its
departures with the vessel's own briefing."""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import uuid
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..audit import service as audit
from ..db import utcnow
from ..problems import FieldError, Problem, busy, invalid
from ..processes import Busy, ChildProcess, LimitExceeded, Limits, Turns
from ..settings import Settings
from ..vessels.access import require_editor
from ..vessels.models import Vessel, VoyageRoute
from ..vessels.revisions import particulars_of, revision_of
from ..vessels.voyage_routes import route_of
from ..voyages import service as route_service
from ..voyages.service import briefer
from . import planner, series
from .formats import detect_format, issued_from_csv, joined_files, parse_forecast
from .geo import RoutePoint, sample_route
from .models import PROVIDER_KINDS, ForecastProvider, RouteForecastRecord
from .periods import PERIOD_KINDS
from .providers import ProviderUnavailable, fetch_open_meteo, newest_run
from .series import ForecastError, RouteForecast


def forecast_problem(exc: ForecastError) -> Problem:
    """422 at the field, with the refusal's code and params (like a recording's)."""
    return invalid(exc.field, exc.message, exc.allowed, exc.code, exc.params)


def provider_problem(exc: ProviderUnavailable) -> Problem:
    """503: the provider has nothing to give; `errors[0]` (field `provider`) carries its code and params."""
    message = f"The forecast provider is unavailable: {exc.message}"
    return Problem(
        503,
        "Service Unavailable",
        message,
        [FieldError("provider", exc.message, None, exc.code, exc.params)],
        headers={"Retry-After": "60"},
    )


def _provider_conflict(message: str, code: str, kind: str | None = None) -> Problem:
    """409: the organisation's provider cannot be fetched from here (field `kind`, its provider kind)."""
    return Problem(
        409, "Conflict", message, [FieldError("kind", message, None, code, {} if kind is None else {"kind": kind})]
    )


def waypoints_of(route: VoyageRoute) -> list[tuple[float, float]]:
    return [(float(lat), float(lon)) for lat, lon in json.loads(route.waypoints_json or "[]")]


def _age_h(issued_at: dt.datetime, now: dt.datetime) -> float:
    return (now - issued_at).total_seconds() / 3600.0


def check_fresh(forecast: RouteForecast, settings: Settings, now: dt.datetime) -> None:
    """Refuse (422 at issued_at) a forecast older than the configured age, or issued in the future."""
    try:
        series.check_fresh(forecast.issued_at, now, settings.forecast_max_age_h)
    except ForecastError as exc:
        raise forecast_problem(exc) from None


PARSE_LIMITS = Limits(memory_bytes=384 * 2**20, cpu_s=10)
"""What parsing one forecast file may take (beyond the parser's loaded libraries, ~130 MB resident): a
real GRIB2 file takes milliseconds and a few MB; the caps of formats (MAX_GRID_VALUES…) keep every file
they admit well inside."""


def _ready_parser() -> None:
    """In the parser's process: ecCodes loaded, with its definitions (read at the first message)."""
    import eccodes as ec

    ec.codes_release(ec.codes_grib_new_from_samples("regular_ll_sfc_grib2"))


PARSER = ChildProcess(niceness=5, ready=_ready_parser, limits=PARSE_LIMITS)
"""Every forecast file is parsed here, not in the app process: a file that costs more than
PARSE_LIMITS ends in a refusal, and the app's memory and threads stay the API's."""
WAITING_PER_ORGANISATION = 2
TURNS = Turns(WAITING_PER_ORGANISATION)
"""Each organisation's forecast files take turns in the parser (processes.Turns): another organisation's
waits for at most one of theirs."""
BUSY_RETRY_AFTER_S = 5


Files = list[tuple[str, bytes]]
"""A forecast's files as uploaded (name, bytes): one, several GRIB2 steps, or an archive of them."""


def _parse(
    files: Files, source: str, points: list[RoutePoint], issued_at: dt.datetime | None, time_zone: str
) -> RouteForecast:
    """In the parser's process: archives are opened here too, within its limits. Times without a UTC
    offset (a CSV's, issued_at's) are in `time_zone`."""
    data = joined_files(files)
    if issued_at is None and detect_format(data) == "csv":
        issued_at = issued_from_csv(data)
    return parse_forecast(data, source, points, issued_at=issued_at, time_zone=time_zone)


def too_costly(limits: Limits) -> ForecastError:
    memory_mib = limits.memory_bytes // 2**20
    return ForecastError(
        "file",
        f"parsing the file took more than {memory_mib} MiB of memory or {limits.cpu_s} s of CPU",
        f"a forecast file that parses within {memory_mib} MiB and {limits.cpu_s} s of CPU",
        code="forecast_file_too_costly",
        params={"max_memory_mib": memory_mib, "max_cpu_s": limits.cpu_s},
    )


def read_forecast(
    organisation_id: uuid.UUID, route: VoyageRoute, files: Files, source: str, issued_at: dt.datetime | None
) -> RouteForecast:
    """Blocks the calling thread (never the event loop's) for the organisation's turn and while the
    parser's process reads the file."""
    waypoints = waypoints_of(route)
    points = sample_route(waypoints) if waypoints else []
    try:
        with TURNS.turn(organisation_id):
            return PARSER.call(_parse, files, source, points, issued_at, route.timezone or "Asia/Tokyo")
    except Busy:
        raise busy(
            f"The organisation has {WAITING_PER_ORGANISATION + 1} forecast files being read or waiting; "
            "send this one when they are done.",
            BUSY_RETRY_AFTER_S,
        ) from None
    except ForecastError as exc:
        raise forecast_problem(exc) from None
    except LimitExceeded as exc:
        raise forecast_problem(too_costly(exc.limits)) from None


def _store(
    db: Session,
    principal: Principal,
    vessel: Vessel,
    route: VoyageRoute,
    forecast: RouteForecast,
    digest: str,
    settings: Settings,
    now: dt.datetime,
) -> RouteForecastRecord:
    check_fresh(forecast, settings, now)
    record = RouteForecastRecord(
        route_id=route.id,
        format=forecast.format,
        source=forecast.source[:500],
        issued_at=forecast.issued_at,
        valid_from=forecast.valid_from,
        valid_until=forecast.valid_until,
        sampled_json=json.dumps(forecast.as_dict(), separators=(",", ":")),
        digest=digest,
        created_by=principal.actor,
    )
    db.add(record)
    db.flush()
    audit.record(
        db,
        principal,
        "forecast.store",
        "route_forecast",
        record.id,
        organisation_id=vessel.organisation_id,
        after=forecast_view(record, settings, now),
    )
    db.commit()
    return record


def upload_forecast(
    db: Session,
    principal: Principal,
    vessel: Vessel,
    route_id: uuid.UUID,
    files: Files,
    issued_at: dt.datetime | None,
    settings: Settings,
    now: dt.datetime | None = None,
) -> RouteForecastRecord:
    """`files`: the upload's files (the form's `file` field, repeated for a run's GRIB2 steps)."""
    require_editor(principal, vessel)
    route = route_of(db, vessel, route_id)
    source = "upload:" + ",".join(name for name, _ in files)
    forecast = read_forecast(vessel.organisation_id, route, files, source, issued_at)
    return _store(db, principal, vessel, route, forecast, _digest(files), settings, now or utcnow())


def _digest(files: Files) -> str:
    """One file's SHA-256 as before; several files', of their bytes in the order given."""
    digest = hashlib.sha256()
    for _, data in files:
        digest.update(data)
    return digest.hexdigest()


def pull_forecast(
    db: Session,
    principal: Principal,
    vessel: Vessel,
    route_id: uuid.UUID,
    settings: Settings,
    now: dt.datetime | None = None,
) -> RouteForecastRecord:
    """The forecast from the organisation's provider (drop directory or Open-Meteo), stored like an upload."""
    require_editor(principal, vessel)
    route = route_of(db, vessel, route_id)
    kind = provider_kind(db, vessel.organisation_id)
    now = now or utcnow()
    try:
        if kind == "gpv_grib2_directory":
            if settings.forecast_grib2_dir is None:
                raise _provider_conflict(
                    "No GRIB2 drop directory is configured on this installation.", "provider_not_configured", kind
                )
            files = newest_run(settings.forecast_grib2_dir, str(vessel.organisation_id))
            source = "gpv_grib2_directory:" + ",".join(name for name, _ in files)
            forecast = read_forecast(vessel.organisation_id, route, files, source, None)
        elif kind == "open_meteo":
            if not settings.forecast_open_meteo_url:
                raise _provider_conflict(
                    "No Open-Meteo service is configured on this installation.", "provider_not_configured", kind
                )
            waypoints = waypoints_of(route)
            if not waypoints:
                raise invalid(
                    "waypoints",
                    "fetching a forecast needs the route's waypoints",
                    "a route with 2 to 200 waypoints",
                    "provider_needs_waypoints",
                )
            data = fetch_open_meteo(settings.forecast_open_meteo_url, waypoints, settings.forecast_fetch_timeout_s)
            # The service says nothing of its model run: the forecast is as old as this fetch.
            files = [("open_meteo.json", data)]
            forecast = read_forecast(
                vessel.organisation_id, route, files, f"open_meteo:{settings.forecast_open_meteo_url}", now
            )
        else:
            raise _provider_conflict(
                "This organisation's forecasts are uploaded; choose a provider to fetch them.", "provider_upload_only"
            )
    except ProviderUnavailable as exc:
        raise provider_problem(exc) from None
    except ForecastError as exc:
        raise forecast_problem(exc) from None
    return _store(db, principal, vessel, route, forecast, _digest(files), settings, now)


def latest_forecast(db: Session, route: VoyageRoute) -> RouteForecastRecord | None:
    return db.scalar(
        select(RouteForecastRecord)
        .where(RouteForecastRecord.route_id == route.id)
        .order_by(RouteForecastRecord.issued_at.desc(), RouteForecastRecord.created_at.desc())
        .limit(1)
    )


def forecast_view(record: RouteForecastRecord, settings: Settings, now: dt.datetime) -> dict[str, Any]:
    forecast = RouteForecast.from_dict(json.loads(record.sampled_json))
    age = _age_h(record.issued_at, now)
    return {
        "id": str(record.id),
        "route_id": str(record.route_id),
        "format": record.format,
        "source": record.source,
        "issued_at": record.issued_at.isoformat(),
        "age_h": round(age, 2),
        "max_age_h": settings.forecast_max_age_h,
        "stale": age > settings.forecast_max_age_h,
        "valid_from": record.valid_from.isoformat(),
        "valid_until": record.valid_until.isoformat(),
        "points": len(forecast.points),
        "flags": forecast.flags(),
        "periods": [{"key": k, "field": PERIOD_KINDS[k].field} for k in forecast.periods()],
        "local_time_zone": forecast.local_time_zone,
        "digest": record.digest,
        "received_at": record.created_at.isoformat(),
    }


def _brief(db: Session, vessel: Vessel, route: VoyageRoute, speed: float | None):
    briefing = briefer(db, vessel, speed, route.id)

    def brief(hs: float, t1: float | None) -> dict[str, Any]:
        try:
            return briefing(hs, t1)
        except Problem as problem:
            if problem.status != 422:
                raise
            raise planner.NoBasis(problem.detail or problem.title, [e.as_dict() for e in problem.errors]) from None

    return brief


def departures_view(
    db: Session,
    vessel: Vessel,
    route_id: uuid.UUID,
    start: dt.datetime | None,
    hours: float,
    speed: float | None,
    settings: Settings,
    now: dt.datetime | None = None,
) -> dict[str, Any]:
    """Every departure from `start` (default now) over `hours`, each with every sea the passage meets
    briefed by the vessel's briefing, the most restrictive per row. 409 without a forecast, or with a stale one."""
    now = now or utcnow()
    route = route_of(db, vessel, route_id)
    record = latest_forecast(db, route)
    if record is None:
        message = "No forecast for this route yet: upload one (POST …/forecast)."
        raise Problem(409, "Conflict", message, [FieldError("forecast", message, None, "forecast_none")])
    view = forecast_view(record, settings, now)
    if view["stale"]:
        raise Problem(
            409,
            "Conflict",
            f"The route's newest forecast was issued {view['age_h']:.1f} h ago "
            f"({view['issued_at']}), older than {settings.forecast_max_age_h:g} h: a stale forecast is not used. "
            "Upload or fetch a newer one.",
            [
                FieldError(
                    "forecast.issued_at",
                    "stale forecast",
                    f"issued within the last {settings.forecast_max_age_h:g} h",
                    "forecast_stale",
                    {"issued_at": view["issued_at"], "age_h": round(view["age_h"], 1), "max_age_h": view["max_age_h"]},
                )
            ],
        )
    forecast = RouteForecast.from_dict(json.loads(record.sampled_json))
    revision = revision_of(db, vessel)
    particulars = particulars_of(revision)
    crossing = particulars["service_speed_kn"] if speed is None else speed
    begin = (start or now).astimezone(dt.timezone.utc)
    times = planner.departure_times(begin, hours, json.loads(route.timetable_json or "[]"), route.timezone)
    planned, uncovered = planner.plan(forecast, times, route.length_km, crossing, _brief(db, vessel, route, speed))
    return {
        "vessel": {
            "id": str(vessel.id),
            "name": revision.name,
            "registration_number": revision.registration_number,
            "revision": revision.number,
        },
        "route": route_service.route_view(route),
        "forecast": view,
        "from": begin.isoformat(),
        "hours": hours,
        "timetable": bool(json.loads(route.timetable_json or "[]")),
        "service_speed_kn": particulars["service_speed_kn"],
        "min_speed_kn": particulars["min_speed_kn"],
        "crossing_speed_kn": crossing,
        "departures": [planner.departure_dict(d) for d in planned],
        "uncovered_departures": [t.isoformat() for t in uncovered],
        "model_note": "Head seas at constant speed, no avoiding action (the severest case), whatever the heading "
        "to the waves; every sea state met on the passage is briefed, at both ends of its T1 range, and each row "
        "takes the most restrictive.",
    }


# --- provider per organisation -------------------------------------------------------------------


def provider_kind(db: Session, organisation_id: uuid.UUID) -> str:
    row = db.get(ForecastProvider, organisation_id)
    return "upload" if row is None else row.kind


def set_provider(db: Session, principal: Principal, kind: str, settings: Settings) -> str:
    """The organisation's provider, chosen by its administrator (accounts.deps.ProviderAdministrator)."""
    if kind not in PROVIDER_KINDS:
        raise invalid("kind", f"unknown provider {kind!r}", ", ".join(PROVIDER_KINDS))
    if kind == "gpv_grib2_directory" and settings.forecast_grib2_dir is None:
        raise invalid(
            "kind",
            "no GRIB2 drop directory is configured on this installation",
            "upload or open_meteo",
            "provider_not_configured",
            {"kind": kind},
        )
    if kind == "open_meteo" and not settings.forecast_open_meteo_url:
        raise invalid(
            "kind",
            "no Open-Meteo service is configured on this installation",
            "upload or gpv_grib2_directory",
            "provider_not_configured",
            {"kind": kind},
        )
    row = db.get(ForecastProvider, principal.organisation_id)
    before = None if row is None else row.kind
    if row is None:
        row = ForecastProvider(organisation_id=principal.organisation_id, kind=kind, updated_by=principal.actor)
        db.add(row)
    else:
        row.kind, row.updated_at, row.updated_by = kind, utcnow(), principal.actor
    audit.record(
        db,
        principal,
        "forecast_provider.set",
        "organisation",
        principal.organisation_id,
        organisation_id=principal.organisation_id,
        before={"kind": before},
        after={"kind": kind},
    )
    db.commit()
    return kind
