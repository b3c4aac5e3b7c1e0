"""Reading a vessel's revisions: which one a principal asked for and may read, and what it holds."""

from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..problems import not_found
from .access import default_revision_number, readable_revisions
from .models import Vessel, VesselRevision

PARTICULAR_FIELDS = ("lpp_m", "beam_m", "deadrise_deg", "service_speed_kn", "min_speed_kn", "lcg_ss")
IDENTITY_FIELDS = ("name", "registration_number", "gross_tonnage", "hull_type_note")


def revision_of(
    db: Session, vessel: Vessel, number: int | None = None, principal: Principal | None = None
) -> VesselRevision:
    """Revision `number` (default: the one `default_revision_number` names). With a principal, only a
    revision it may read."""
    query = select(VesselRevision).join(Vessel, Vessel.id == VesselRevision.vessel_id).where(Vessel.id == vessel.id)
    if principal is not None:
        query = query.where(readable_revisions(principal))
    query = query.where(VesselRevision.number == (default_revision_number(principal) if number is None else number))
    revision = db.scalar(query)
    if revision is None:
        raise not_found("revision")
    return revision


def particulars_of(revision: VesselRevision) -> dict[str, Any]:
    return {name: getattr(revision, name) for name in PARTICULAR_FIELDS}


def seat_rows_of(revision: VesselRevision) -> list[dict[str, Any]]:
    return [
        {"label": r.label, "seats": r.seats, "position": {"ref": r.position_ref, "value": r.position_value}, "ss": r.ss}
        for r in revision.seat_rows
    ]
