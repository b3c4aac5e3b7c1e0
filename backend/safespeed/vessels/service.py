"""The vessel service: creating, editing (a new revision per change), archiving or deleting a vessel,
listing vessels and revisions, and the API's views of them. Who may see what is vessels.access; reading
a revision, vessels.revisions; its stored charts, vessels.stored_charts."""

from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy import and_, delete, exists, func, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..audit.service import record
from ..db import utcnow
from ..problems import Problem, conflict, invalid, not_found
from . import engine
from .access import (
    SUBMITTED_FOR_REVIEW,
    default_revision_number,
    readable_revisions,
    require_editor,
    vessel_for_principal,
    visible_vessels,
)
from .models import Approval, ChartRecord, SeatRowRecord, Submission, Vessel, VesselRevision, VoyageRoute
from .revisions import IDENTITY_FIELDS, particulars_of, revision_of, seat_rows_of
from .schemas import VesselCreate, VesselPatch

# Fields a PATCH may set to null (clearing them); the others must stay present.
NULLABLE_FIELDS = {"registration_number", "gross_tonnage", "hull_type_note", "lcg_ss"}


def etag(vessel: Vessel, number: int | None = None) -> str:
    """The ETag of a vessel as read at revision `number` (default: its current one)."""
    return f'"{vessel.id}.{vessel.current_revision_number if number is None else number}"'


def _checked(particulars: dict[str, Any], seat_rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Validate a would-be revision like the engine will; returns the rows with their ss."""
    engine.hull(particulars)
    if particulars["min_speed_kn"] > particulars["service_speed_kn"]:
        raise invalid(
            "particulars.min_speed_kn",
            "the minimum speed is above the service speed",
            f"<= {particulars['service_speed_kn']:g} kn",
            "out_of_range",
            {"le": particulars["service_speed_kn"], "unit": "kn"},
        )
    return engine.seat_rows_with_ss(seat_rows, particulars["lpp_m"])


def _new_revision(
    vessel: Vessel,
    number: int,
    identity: dict[str, Any],
    particulars: dict[str, Any],
    rows: list[dict[str, Any]],
    principal: Principal,
) -> VesselRevision:
    revision = VesselRevision(vessel_id=vessel.id, number=number, created_by=principal.actor, **identity, **particulars)
    revision.seat_rows = [
        SeatRowRecord(
            position_index=i,
            label=r["label"],
            seats=r["seats"],
            position_ref=r["position"]["ref"],
            position_value=r["position"]["value"],
            ss=r["ss"],
        )
        for i, r in enumerate(rows)
    ]
    return revision


def create_vessel(db: Session, principal: Principal, body: VesselCreate) -> Vessel:
    require_editor(principal)
    particulars = body.particulars.model_dump()
    rows = _checked(particulars, [r.model_dump() for r in body.seat_rows])
    identity = {name: getattr(body, name) for name in IDENTITY_FIELDS}
    vessel = Vessel(organisation_id=principal.organisation_id, current_revision_number=1)
    db.add(vessel)
    db.flush()
    revision = _new_revision(vessel, 1, identity, particulars, rows, principal)
    db.add(revision)
    db.flush()
    record(
        db,
        principal,
        "vessel.create",
        "vessel",
        vessel.id,
        organisation_id=vessel.organisation_id,
        after=revision_snapshot(revision),
    )
    db.commit()
    return vessel


def _matches(if_match: str, current: str) -> bool:
    candidates = [tag.strip().removeprefix("W/") for tag in if_match.split(",")]
    return current in candidates


def update_vessel(
    db: Session, principal: Principal, vessel_id: uuid.UUID, body: VesselPatch, if_match: str | None
) -> Vessel:
    """A PATCH makes a new revision. The vessel row is locked (PostgreSQL) for the check-and-insert,
    and the unique (vessel, number) refuses a second writer of the same number on any backend."""
    vessel = vessel_for_principal(db, principal, vessel_id, for_update=True)
    require_editor(principal, vessel)
    if vessel.archived:
        raise conflict("The vessel is archived.")
    if not if_match:
        raise Problem(428, "Precondition Required", "Send If-Match with the ETag of the revision you edited.")
    if not _matches(if_match, etag(vessel)):
        raise Problem(412, "Precondition Failed", "The vessel was changed since you read it; reload and edit again.")
    patch = body.model_dump(exclude_unset=True)
    for name, value in patch.items():
        if value is None and name not in NULLABLE_FIELDS and name not in ("particulars", "seat_rows"):
            raise invalid(name, f"{name} cannot be null", "a value", "required")
    for name, value in (patch.get("particulars") or {}).items():
        if value is None and name not in NULLABLE_FIELDS:
            raise invalid(f"particulars.{name}", f"particulars.{name} cannot be null", "a value", "required")
    if patch.get("particulars") is None and "particulars" in patch:
        raise invalid("particulars", "particulars cannot be null", "an object", "required")
    if patch.get("seat_rows") is None and "seat_rows" in patch:
        raise invalid("seat_rows", "seat_rows cannot be null", "one or more seat rows", "required")

    base = revision_of(db, vessel)
    identity = {name: patch.get(name, getattr(base, name)) for name in IDENTITY_FIELDS}
    particulars = {**particulars_of(base), **(patch.get("particulars") or {})}
    # Rows entered in metres keep their metres; their ss follows a changed Lpp.
    rows_in = patch["seat_rows"] if "seat_rows" in patch else seat_rows_of(base)
    rows = _checked(particulars, rows_in)
    unchanged = (
        identity == {name: getattr(base, name) for name in IDENTITY_FIELDS}
        and particulars == particulars_of(base)
        and rows == seat_rows_of(base)
    )
    if unchanged:  # nothing to record: no new revision, the ETag stays
        db.rollback()
        return vessel

    number = vessel.current_revision_number + 1
    revision = _new_revision(vessel, number, identity, particulars, rows, principal)
    try:
        with db.begin_nested():
            db.add(revision)
            vessel.current_revision_number = number
            vessel.updated_at = utcnow()
            db.flush()
    except IntegrityError:
        db.rollback()
        raise Problem(
            412, "Precondition Failed", "Another edit of this revision landed first; reload and edit again."
        ) from None
    record(
        db,
        principal,
        "vessel.update",
        "vessel",
        vessel.id,
        organisation_id=vessel.organisation_id,
        before=revision_snapshot(base),
        after=revision_snapshot(revision),
    )
    db.commit()
    return vessel


def delete_vessel(db: Session, principal: Principal, vessel_id: uuid.UUID) -> str:
    """Archive a vessel that was ever submitted (its records must stay); delete one that never was."""
    vessel = vessel_for_principal(db, principal, vessel_id, for_update=True)
    require_editor(principal, vessel)
    submitted = db.scalar(select(exists().where(Submission.vessel_id == vessel.id)))
    if submitted:
        if not vessel.archived:
            vessel.archived = True
            vessel.updated_at = utcnow()
            record(
                db,
                principal,
                "vessel.archive",
                "vessel",
                vessel.id,
                organisation_id=vessel.organisation_id,
                before={"archived": False},
                after={"archived": True},
            )
            # A vessel taken out of service is no longer asking for approval: its open submission is
            # withdrawn (the reviewer sees why in the audit log). The vessel row is locked first, as a
            # decision locks it (approvals.service._open_for_review), so neither can slip past the other.
            open_submissions = db.scalars(
                select(Submission)
                .where(Submission.vessel_id == vessel.id, Submission.status == "submitted")
                .with_for_update()
            ).all()
            for submission in open_submissions:
                submission.status = "withdrawn"
                record(
                    db,
                    principal,
                    "submission.withdraw",
                    "submission",
                    submission.id,
                    organisation_id=vessel.organisation_id,
                    before={"status": "submitted"},
                    after={"status": "withdrawn", "reason": "vessel archived"},
                )
        db.commit()
        return "archived"
    snapshot = revision_snapshot(revision_of(db, vessel))
    revision_ids = select(VesselRevision.id).where(VesselRevision.vessel_id == vessel.id)
    db.execute(delete(ChartRecord).where(ChartRecord.revision_id.in_(revision_ids)))
    db.execute(delete(SeatRowRecord).where(SeatRowRecord.revision_id.in_(revision_ids)))
    db.execute(delete(VesselRevision).where(VesselRevision.vessel_id == vessel.id))
    db.execute(delete(VoyageRoute).where(VoyageRoute.vessel_id == vessel.id))
    db.delete(vessel)
    record(
        db, principal, "vessel.delete", "vessel", vessel_id, organisation_id=principal.organisation_id, before=snapshot
    )
    db.commit()
    return "deleted"


def list_vessels(
    db: Session, principal: Principal, limit: int, offset: int, include_archived: bool
) -> tuple[list[Vessel], int]:
    where = [visible_vessels(principal)]
    if not include_archived:
        where.append(Vessel.archived.is_(False))
    total = db.execute(select(func.count()).select_from(Vessel).where(*where)).scalar_one()
    vessels = db.scalars(
        select(Vessel).where(*where).order_by(Vessel.created_at, Vessel.id).limit(limit).offset(offset)
    ).all()
    return list(vessels), total


def list_revisions(
    db: Session, vessel: Vessel, limit: int, offset: int, principal: Principal
) -> tuple[list[VesselRevision], int]:
    where = and_(VesselRevision.vessel_id == vessel.id, readable_revisions(principal))
    total = db.execute(select(func.count()).select_from(VesselRevision).where(where)).scalar_one()
    revisions = db.scalars(
        select(VesselRevision).where(where).order_by(VesselRevision.number).limit(limit).offset(offset)
    ).all()
    return list(revisions), total


# --- views ---------------------------------------------------------------------------------------


def revision_snapshot(revision: VesselRevision, seat_rows: list[SeatRowRecord] | None = None) -> dict[str, Any]:
    """A revision as the API shows it. Built from immutable columns only, so that an approved
    revision reads back byte-identical whatever happens to the vessel later."""
    rows = revision.seat_rows if seat_rows is None else seat_rows
    return {
        "number": revision.number,
        **{name: getattr(revision, name) for name in IDENTITY_FIELDS},
        "particulars": particulars_of(revision),
        "seat_rows": [
            {
                "label": r.label,
                "seats": r.seats,
                "position": {"ref": r.position_ref, "value": r.position_value},
                "ss": r.ss,
            }
            for r in rows
        ],
        "locked": revision.locked,
        "created_at": revision.created_at.isoformat(),
        "created_by": revision.created_by,
    }


_STATUS_OF_APPROVAL = {"valid": "approved", "superseded": "superseded", "revoked": "revoked"}


def vessel_views(db: Session, vessels: list[Vessel], principal: Principal) -> list[dict[str, Any]]:
    """The API view of many vessels as this principal reads them (the revision `default_revision_number`
    names: for the inspection body the latest one submitted to it, and nothing of later drafts), in a
    fixed handful of queries (not a handful per vessel). A vessel with no such revision (its submission
    withdrawn since it was listed) is left out."""
    if not vessels:
        return []
    ids = [v.id for v in vessels]
    revisions = {
        r.vessel_id: r
        for r in db.scalars(
            select(VesselRevision)
            .join(Vessel, Vessel.id == VesselRevision.vessel_id)
            .where(
                Vessel.id.in_(ids),
                readable_revisions(principal),
                VesselRevision.number == default_revision_number(principal),
            )
        )
    }
    revision_ids = [r.id for r in revisions.values()]
    rows: dict[uuid.UUID, list[SeatRowRecord]] = {rid: [] for rid in revision_ids}
    for row in db.scalars(
        select(SeatRowRecord).where(SeatRowRecord.revision_id.in_(revision_ids)).order_by(SeatRowRecord.position_index)
    ):
        rows[row.revision_id].append(row)
    latest_submission: dict[uuid.UUID, Submission] = {}
    submissions = select(Submission).where(Submission.revision_id.in_(revision_ids))
    if principal.is_inspector:  # its status is that of the decisions asked of it, not of a withdrawal
        submissions = submissions.where(Submission.status.in_(SUBMITTED_FOR_REVIEW))
    for earlier in db.scalars(submissions.order_by(Submission.submitted_at)):
        latest_submission[earlier.revision_id] = earlier
    approvals = list(
        db.scalars(
            select(Approval).where(Approval.vessel_id.in_(ids)).order_by(Approval.approved_at, Approval.sequence)
        )
    )
    approval_of_submission = {a.submission_id: a for a in approvals}
    latest_approval = {a.vessel_id: a for a in approvals}
    approved_numbers = (
        dict(
            db.execute(
                select(VesselRevision.id, VesselRevision.number).where(
                    VesselRevision.id.in_([a.revision_id for a in latest_approval.values()])
                )
            ).all()
        )
        if latest_approval
        else {}
    )

    views = []
    for vessel in vessels:
        revision = revisions.get(vessel.id)
        if revision is None:
            continue
        submission = latest_submission.get(revision.id)
        if submission is None or submission.status == "withdrawn":
            status = "draft"
        elif submission.status == "approved":
            status = _STATUS_OF_APPROVAL[approval_of_submission[submission.id].status]
        else:
            status = submission.status
        approval = latest_approval.get(vessel.id)
        snapshot = revision_snapshot(revision, rows[revision.id])
        views.append(
            {
                "id": vessel.id,
                "organisation_id": vessel.organisation_id,
                **{name: snapshot[name] for name in IDENTITY_FIELDS},
                "archived": vessel.archived,
                "status": status,
                "current_revision": snapshot,
                "approval": None
                if approval is None
                else {
                    "number": approval.number,
                    "approved_at": approval.approved_at,
                    "status": approval.status,
                    "revision": approved_numbers[approval.revision_id],
                },
                "created_at": vessel.created_at,
                # The inspection body is not told when a draft was last saved.
                "updated_at": revision.created_at if principal.is_inspector else vessel.updated_at,
            }
        )
    return views


def vessel_view(db: Session, vessel: Vessel, principal: Principal) -> dict[str, Any]:
    views = vessel_views(db, [vessel], principal)
    if not views:
        raise not_found("vessel")
    return views[0]
