from __future__ import annotations

import json
import math
import uuid
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..approvals import audit
from ..method.forward import tied_sea_period_s
from ..problems import not_found
from ..vessels.models import Vessel
from ..vessels.service import require_editor
from .models import VoyageRoute
from .schemas import RouteIn


def route_view(route: VoyageRoute) -> dict[str, Any]:
    return {
        "id": route.id,
        "vessel_id": route.vessel_id,
        "name": route.name,
        "length_km": route.length_km,
        "band_periods": json.loads(route.band_periods_json),
        "waypoints": [{"lat": lat, "lon": lon} for lat, lon in json.loads(route.waypoints_json or "[]")],
        "timetable": json.loads(route.timetable_json or "[]"),
        "timezone": route.timezone or "Asia/Tokyo",
        "created_at": route.created_at,
    }


def list_routes(db: Session, vessel: Vessel, limit: int, offset: int) -> tuple[list[VoyageRoute], int]:
    query = select(VoyageRoute).where(VoyageRoute.vessel_id == vessel.id)
    total = db.scalar(select(func.count()).select_from(query.subquery()))
    routes = db.scalars(query.order_by(VoyageRoute.created_at, VoyageRoute.id).limit(limit).offset(offset)).all()
    return list(routes), total


def route_of(db: Session, vessel: Vessel, route_id: uuid.UUID) -> VoyageRoute:
    """The vessel's route; 404 for another vessel's (so another organisation's too)."""
    route = db.get(VoyageRoute, route_id)
    if route is None or route.vessel_id != vessel.id:
        raise not_found("route")
    return route


def create_route(db: Session, principal: Principal, vessel: Vessel, body: RouteIn) -> VoyageRoute:
    require_editor(principal, vessel)
    route = VoyageRoute(
        vessel_id=vessel.id,
        name=body.name,
        length_km=body.length_km,
        band_periods_json=json.dumps([p.model_dump() for p in body.band_periods]),
        waypoints_json=json.dumps([[w.lat, w.lon] for w in body.waypoints]),
        timetable_json=json.dumps(body.timetable),
        timezone=body.timezone,
        created_by=principal.actor,
    )
    db.add(route)
    db.flush()
    audit.record(db, principal, "route.create", "voyage_route", route.id, organisation_id=vessel.organisation_id,
                 after=route_view(route))
    db.commit()
    return route


def delete_route(db: Session, principal: Principal, vessel: Vessel, route_id: uuid.UUID) -> None:
    require_editor(principal, vessel)
    route = route_of(db, vessel, route_id)
    before = route_view(route)
    db.delete(route)
    audit.record(db, principal, "route.delete", "voyage_route", route_id, organisation_id=vessel.organisation_id,
                 before=before)
    db.commit()


def band_periods_for(route: VoyageRoute, bands_m: list[float]) -> list[float] | None:
    """The route's mean period for each chart band; the tied sea where the route names none.
    None when the route gives no periods at all (the chart is then the plain tied-sea one)."""
    given = {p["band_m"]: p["t1_s"] for p in json.loads(route.band_periods_json)}
    if not given:
        return None
    return [
        next((t1 for band, t1 in given.items() if math.isclose(band, b, abs_tol=1e-9)), float(tied_sea_period_s(b)))
        for b in bands_m
    ]


def chart_options_for(route: VoyageRoute, options: dict[str, Any] | None, bands_m: list[float]) -> dict[str, Any]:
    """Chart options with the route's exposure: the expected maximum over its encounters, its periods."""
    options = dict(options or {})
    criterion = dict(options.get("criterion") or {"kind": "downward"})
    criterion["route_length_km"] = route.length_km
    options["criterion"] = criterion
    periods = band_periods_for(route, bands_m)
    if periods is not None:
        options["band_t1_s"] = periods
    options["route"] = {"id": str(route.id), "name": route.name}
    return options
