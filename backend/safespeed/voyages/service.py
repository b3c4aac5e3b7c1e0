from __future__ import annotations

import json
import uuid
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..audit import service as audit
from ..method.briefing import ChartCeiling
from ..vessels import charts
from ..vessels.access import require_editor
from ..vessels.models import Approval, ChartRecord, Vessel, VesselRevision, VoyageRoute
from ..vessels.stored_charts import chart_for_revision
from ..vessels.voyage_routes import route_of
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
    total = db.execute(select(func.count()).select_from(query.subquery())).scalar_one()
    routes = db.scalars(query.order_by(VoyageRoute.created_at, VoyageRoute.id).limit(limit).offset(offset)).all()
    return list(routes), total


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
    audit.record(
        db,
        principal,
        "route.create",
        "voyage_route",
        route.id,
        organisation_id=vessel.organisation_id,
        after=route_view(route),
    )
    db.commit()
    return route


def delete_route(db: Session, principal: Principal, vessel: Vessel, route_id: uuid.UUID) -> None:
    require_editor(principal, vessel)
    route = route_of(db, vessel, route_id)
    before = route_view(route)
    db.delete(route)
    audit.record(
        db, principal, "route.delete", "voyage_route", route_id, organisation_id=vessel.organisation_id, before=before
    )
    db.commit()


def default_chart(db: Session, vessel: Vessel, revision: VesselRevision) -> tuple[str, dict[str, Any]]:
    """The revision's default-options chart (digest, document) as the chart route answers it: this
    process's copy, else the stored chart, else computed (and kept in this process, not stored)."""
    answer = charts.CACHE.get(("default", revision.id))
    if answer is None:
        answer = charts.body_of(chart_for_revision(db, vessel, revision, None, store=False))
        charts.CACHE.put(("default", revision.id), answer)
    return answer[0], json.loads(answer[1])


def bounding_charts(db: Session, vessel: Vessel, revision: VesselRevision) -> list[ChartCeiling]:
    """The charts a briefing of this revision may never exceed (docs/contract.md, "The chart is the
    ceiling"), the first naming it. The vessel's valid approval of this very revision: its approved
    chart alone. Otherwise the revision's default chart (the charts' own: stored, or computed and kept in
    this process; a briefing stores nothing) — and, when an earlier
    revision is approved, that approved chart too, for every seat row it has at the same station: an
    edit since the approval never loosens what the master holds on paper."""
    approval = db.scalar(select(Approval).where(Approval.vessel_id == vessel.id, Approval.status == "valid"))
    approved = None
    if approval is not None:
        chart = db.get_one(ChartRecord, approval.chart_id)
        number = db.scalar(select(VesselRevision.number).where(VesselRevision.id == approval.revision_id))
        approved = ChartCeiling.from_chart(
            json.loads(chart.result_json),
            "approved",
            digest=chart.digest,
            revision=number,
            approval_number=approval.number,
        )
        if approval.revision_id == revision.id:
            return [approved]
    digest, default = default_chart(db, vessel, revision)
    ceilings = [ChartCeiling.from_chart(default, "default", digest=digest, revision=revision.number)]
    return ceilings if approved is None else ceilings + [approved]
