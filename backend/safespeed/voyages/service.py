from __future__ import annotations

import json
import uuid
from collections.abc import Callable
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from ..accounts.models import Organisation
from ..accounts.principal import Principal
from ..audit import service as audit
from ..method import SeatRow
from ..method.briefing import ChartCeiling, build_briefing
from ..method.errors import InvalidInput
from ..problems import invalid_input_problem
from ..reports.briefing import briefing_answer
from ..vessels import charts
from ..vessels import engine as vessel_engine
from ..vessels.access import require_editor
from ..vessels.models import Approval, ChartRecord, Vessel, VesselRevision, VoyageRoute
from ..vessels.revisions import particulars_of, revision_of, seat_rows_of
from ..vessels.stored_charts import chart_for_revision
from ..vessels.voyage_routes import route_of
from .schemas import RouteIn, RouteOut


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


BRIEFING_FIELDS = {
    "hs_m": "hs",
    "t1_s": "t1",
    "crossing_speed_kn": "speed",
    "route_length_km": "route",
    "service_speed_kn": "particulars.service_speed_kn",
    "min_speed_kn": "particulars.min_speed_kn",
}


def briefing_of(
    db: Session, vessel: Vessel, hs: float, t1: float | None, speed: float | None, route: uuid.UUID | None
) -> dict[str, Any]:
    """The briefing as the JSON endpoint answers it; the briefing PDF prints exactly this."""
    return briefer(db, vessel, speed, route)(hs, t1)


def briefer(
    db: Session, vessel: Vessel, speed: float | None, route: uuid.UUID | None
) -> Callable[[float, float | None], dict[str, Any]]:
    """The vessel's briefing for any sea (hs, t1), the revision, its charts and the route read once: the
    departure planner briefs many seas with it. A refused sea raises the 422 Problem."""
    revision = revision_of(db, vessel)
    particulars = particulars_of(revision)
    rows = seat_rows_of(revision)
    chosen = None if route is None else route_of(db, vessel, route)
    # A route changes the passage times, not the ceiling: its briefing is bounded by the same charts.
    ceilings = bounding_charts(db, vessel, revision)
    # What a yellow row means is the operator's rule (the departure planner briefs through here too).
    yellow_rule = db.get_one(Organisation, vessel.organisation_id).yellow_rule
    hull = vessel_engine.hull(particulars)
    seats = [SeatRow(r["ss"], r["label"]) for r in rows]
    vessel_view = {
        "id": str(vessel.id),
        "name": revision.name,
        "registration_number": revision.registration_number,
        "revision": revision.number,
    }
    route_shown = None if chosen is None else RouteOut.model_validate(route_view(chosen)).model_dump(mode="json")

    def brief(hs: float, t1: float | None) -> dict[str, Any]:
        try:
            result = build_briefing(
                hull,
                seats,
                particulars["service_speed_kn"],
                hs,
                t1_s=t1,
                crossing_speed_kn=speed,
                route_length_km=None if chosen is None else chosen.length_km,
                min_speed_kn=particulars["min_speed_kn"],
                ceilings=ceilings,
                yellow_rule=yellow_rule,  # type: ignore[arg-type]  # stored from YELLOW_RULES only
            ).as_dict()
        except InvalidInput as exc:
            raise invalid_input_problem(exc, BRIEFING_FIELDS) from None
        return briefing_answer(
            result,
            vessel=vessel_view,
            service_speed_kn=particulars["service_speed_kn"],
            min_speed_kn=particulars["min_speed_kn"],
            route=route_shown,
        )

    return brief
