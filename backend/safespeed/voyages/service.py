from __future__ import annotations

import json
import math
import uuid
from typing import Any, Mapping

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..approvals import audit
from ..approvals.models import Approval
from ..method import SeatRow
from ..method.briefing import ChartCeiling, build_briefing, computed_ceiling
from ..method.errors import InvalidInput
from ..method.forward import tied_sea_period_s
from ..problems import invalid, invalid_input_problem, not_found
from ..vessels import engine as vessel_engine
from ..vessels import service as vessel_service
from ..vessels.models import ChartRecord, Vessel, VesselRevision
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


def bounding_charts(db: Session, vessel: Vessel, revision: VesselRevision) -> list[ChartCeiling]:
    """The charts a briefing of this revision may never exceed (docs/contract.md, "The chart is the
    ceiling"), the first naming it. The vessel's valid approval of this very revision: its approved
    chart alone. Otherwise the revision's default chart (stored like any chart) — and, when an earlier
    revision is approved, that approved chart too, for every seat row it has at the same station: an
    edit since the approval never loosens what the master holds on paper."""
    approval = db.scalar(select(Approval).where(Approval.vessel_id == vessel.id, Approval.status == "valid"))
    approved = None
    if approval is not None:
        chart = db.get(ChartRecord, approval.chart_id)
        number = db.scalar(select(VesselRevision.number).where(VesselRevision.id == approval.revision_id))
        approved = ChartCeiling.from_chart(json.loads(chart.result_json), "approved", digest=chart.digest,
                                           revision=number, approval_number=approval.number)
        if approval.revision_id == revision.id:
            return [approved]
    default = vessel_service.chart_for_revision(db, vessel, revision, None)
    db.commit()
    ceilings = [ChartCeiling.from_chart(json.loads(default.result_json), "default", digest=default.digest,
                                        revision=revision.number)]
    return ceilings if approved is None else ceilings + [approved]


def estimate_limit_speed(request: Mapping[str, Any]) -> dict[str, Any]:
    """POST /estimate/limit-speed: per (ss, H1/3) the briefing's own answer (build_briefing, the same
    function as the vessel briefing and `safespeed briefing`), bounded by the default chart of the same
    inputs: the cell of the band holding H, suspended above its top band; with every envelope flag."""
    particulars = request["particulars"]
    hull = vessel_engine.hull(particulars, vessel_engine.ESTIMATE_FIELDS)
    crit = vessel_engine.criterion(request.get("criterion") or {}, particulars.get("lcg_ss"),
                                   vessel_engine.ESTIMATE_FIELDS)
    seats = [SeatRow(float(ss), str(i)) for i, ss in enumerate(request["ss"], start=1)]
    service, minimum = particulars["service_speed_kn"], particulars["min_speed_kn"]
    mode, mitigation = request.get("mode", "exact"), request.get("mitigation", True)
    if minimum > service:
        raise invalid("particulars.min_speed_kn", "the minimum speed is above the service speed", f"<= {service:g} kn",
                      "out_of_range", {"le": service, "unit": "kn"})
    try:
        ceiling = computed_ceiling(hull, seats, service, min_speed_kn=minimum, criterion=crit, mitigation=mitigation,
                                   mode=mode)
        briefs = [build_briefing(hull, seats, service, hs, t1_s=request.get("t1_s"), min_speed_kn=minimum,
                                 criterion=crit, mitigation=mitigation, mode=mode, ceilings=[ceiling])
                  for hs in request["hs_m"]]
    except InvalidInput as exc:
        raise invalid_input_problem(exc, vessel_engine.ESTIMATE_FIELDS) from None
    # Rows are per station, columns per wave height, as the request lists them.
    def per_cell(value) -> list[list[Any]]:
        return [[value(b.rows[i]) for b in briefs] for i in range(len(seats))]

    flags = sorted({f for b in briefs for f in b.flags})
    return {
        "ss": [s.ss for s in seats],
        "hs_m": [float(h) for h in request["hs_m"]],
        "service_speed_kn": service,
        "min_speed_kn": minimum,
        "mode": mode,
        "criterion": crit.as_dict(),
        # null: the service speed holds (as before); 0: suspended, no speed is allowed at that sea.
        "speed_kn": per_cell(lambda r: None if r.status == "service" else (0.0 if r.status == "suspend" else r.max_speed_kn)),
        "status": per_cell(lambda r: r.status),
        "computed_speed_kn": per_cell(lambda r: r.computed_speed_kn),
        "cell_flags": per_cell(lambda r: r.flags),
        "bounding_chart": {k: v for k, v in ceiling.as_dict(0.0).items() if k not in ("band_m", "above_top_band")},
        "flags": flags,
        "warnings": vessel_engine.warnings_for(flags),
    }
