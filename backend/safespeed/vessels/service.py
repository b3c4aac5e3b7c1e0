from __future__ import annotations

import uuid
from typing import Any, Callable

from sqlalchemy import and_, delete, exists, func, select, true
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, aliased

from ..accounts.principal import Principal
from ..approvals.audit import record
from ..approvals.models import Approval, Submission
from ..db import utcnow
from ..engine_identity import ENGINE_VERSION as engine_version
from ..events import service as events
from ..problems import Problem, conflict, forbidden, invalid, not_found
from ..voyages.models import VoyageRoute
from . import engine
from .models import ChartRecord, SeatRowRecord, Vessel, VesselRevision
from .schemas import VesselCreate, VesselPatch

PARTICULAR_FIELDS = ("lpp_m", "beam_m", "deadrise_deg", "service_speed_kn", "min_speed_kn", "lcg_ss")
IDENTITY_FIELDS = ("name", "registration_number", "gross_tonnage", "hull_type_note")
# Fields a PATCH may set to null (clearing them); the others must stay present.
NULLABLE_FIELDS = {"registration_number", "gross_tonnage", "hull_type_note", "lcg_ss"}


# --- tenancy -------------------------------------------------------------------------------------


# The one visibility rule. Operators read everything of their own organisation's vessels. The inspection
# body reads a vessel only through what was submitted to it: the revisions with a submission it was asked
# to decide (under review, approved or rejected; not one the operator withdrew), their charts and sheets,
# and nothing of later drafts or of the operator's routes and briefings.
SUBMITTED_FOR_REVIEW = ("submitted", "approved", "rejected")


def visible_vessels(principal: Principal):
    """Operators see their own organisation's vessels; the inspection body those submitted to it."""
    if principal.is_inspector:
        return exists().where(Submission.vessel_id == Vessel.id, Submission.status.in_(SUBMITTED_FOR_REVIEW))
    return Vessel.organisation_id == principal.organisation_id


def readable_revisions(principal: Principal, revision=VesselRevision):
    """The revisions of a visible vessel this principal may read (a WHERE clause on VesselRevision, or on
    an alias of it given as `revision`)."""
    if principal.is_inspector:
        return exists().where(Submission.revision_id == revision.id, Submission.status.in_(SUBMITTED_FOR_REVIEW))
    return true()


def default_revision_number(principal: Principal | None):
    """The number of the revision a principal reads of a vessel when none is named (a column expression
    correlated on Vessel): the current one; for the inspection body the latest one it may read, so that
    it sees nothing of a later draft, not even its number."""
    if principal is None or not principal.is_inspector:
        return Vessel.current_revision_number
    readable = aliased(VesselRevision)
    return (select(func.max(readable.number))
            .where(readable.vessel_id == Vessel.id, readable_revisions(principal, readable))
            .scalar_subquery())


def require_operations_reader(principal: Principal) -> None:
    """Routes and briefings are the operator's own: 404 for the inspection body (existence not disclosed)."""
    if principal.is_inspector:
        raise not_found("vessel")


def vessel_for_principal(db: Session, principal: Principal, vessel_id: uuid.UUID, *, for_update: bool = False) -> Vessel:
    """The vessel if this principal may see it, else 404 (never 403: existence is not disclosed)."""
    query = select(Vessel).where(Vessel.id == vessel_id, visible_vessels(principal))
    if for_update:
        query = query.with_for_update().execution_options(populate_existing=True)
    vessel = db.scalar(query)
    if vessel is None:
        raise not_found("vessel")
    return vessel


def require_editor(principal: Principal, vessel: Vessel | None = None) -> None:
    if not principal.can_edit_vessels or (vessel is not None and vessel.organisation_id != principal.organisation_id):
        raise forbidden("Only an editor of the operating organisation changes its vessels.")


# --- revisions -----------------------------------------------------------------------------------


def revision_of(db: Session, vessel: Vessel, number: int | None = None, principal: Principal | None = None) -> VesselRevision:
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


def etag(vessel: Vessel, number: int | None = None) -> str:
    """The ETag of a vessel as read at revision `number` (default: its current one)."""
    return f'"{vessel.id}.{vessel.current_revision_number if number is None else number}"'


def _checked(particulars: dict[str, Any], seat_rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Validate a would-be revision like the engine will; returns the rows with their ss."""
    engine.hull(particulars)
    if particulars["min_speed_kn"] > particulars["service_speed_kn"]:
        raise invalid("particulars.min_speed_kn", "the minimum speed is above the service speed",
                      f"<= {particulars['service_speed_kn']:g} kn", "out_of_range",
                      {"le": particulars["service_speed_kn"], "unit": "kn"})
    return engine.seat_rows_with_ss(seat_rows, particulars["lpp_m"])


def _new_revision(vessel: Vessel, number: int, identity: dict[str, Any], particulars: dict[str, Any],
                  rows: list[dict[str, Any]], principal: Principal) -> VesselRevision:
    revision = VesselRevision(vessel_id=vessel.id, number=number, created_by=principal.actor, **identity, **particulars)
    revision.seat_rows = [
        SeatRowRecord(position_index=i, label=r["label"], seats=r["seats"], position_ref=r["position"]["ref"],
                      position_value=r["position"]["value"], ss=r["ss"])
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
    record(db, principal, "vessel.create", "vessel", vessel.id, organisation_id=vessel.organisation_id,
           after=revision_snapshot(revision))
    db.commit()
    return vessel


def _matches(if_match: str, current: str) -> bool:
    candidates = [tag.strip().removeprefix("W/") for tag in if_match.split(",")]
    return current in candidates


def update_vessel(db: Session, principal: Principal, vessel_id: uuid.UUID, body: VesselPatch, if_match: str | None) -> Vessel:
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
        raise Problem(412, "Precondition Failed", "Another edit of this revision landed first; reload and edit again.") from None
    record(db, principal, "vessel.update", "vessel", vessel.id, organisation_id=vessel.organisation_id,
           before=revision_snapshot(base), after=revision_snapshot(revision))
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
            record(db, principal, "vessel.archive", "vessel", vessel.id, organisation_id=vessel.organisation_id,
                   before={"archived": False}, after={"archived": True})
            # A vessel taken out of service is no longer asking for approval: its open submission is
            # withdrawn (the reviewer sees why in the audit log). The vessel row is locked first, as a
            # decision locks it (approvals.service._open_for_review), so neither can slip past the other.
            open_submissions = db.scalars(select(Submission).where(
                Submission.vessel_id == vessel.id, Submission.status == "submitted").with_for_update()).all()
            for submission in open_submissions:
                submission.status = "withdrawn"
                record(db, principal, "submission.withdraw", "submission", submission.id,
                       organisation_id=vessel.organisation_id, before={"status": "submitted"},
                       after={"status": "withdrawn", "reason": "vessel archived"})
        db.commit()
        return "archived"
    snapshot = revision_snapshot(revision_of(db, vessel))
    revision_ids = select(VesselRevision.id).where(VesselRevision.vessel_id == vessel.id)
    db.execute(delete(ChartRecord).where(ChartRecord.revision_id.in_(revision_ids)))
    db.execute(delete(SeatRowRecord).where(SeatRowRecord.revision_id.in_(revision_ids)))
    db.execute(delete(VesselRevision).where(VesselRevision.vessel_id == vessel.id))
    db.execute(delete(VoyageRoute).where(VoyageRoute.vessel_id == vessel.id))
    db.delete(vessel)
    record(db, principal, "vessel.delete", "vessel", vessel_id, organisation_id=principal.organisation_id, before=snapshot)
    db.commit()
    return "deleted"


def list_vessels(db: Session, principal: Principal, limit: int, offset: int, include_archived: bool) -> tuple[list[Vessel], int]:
    where = [visible_vessels(principal)]
    if not include_archived:
        where.append(Vessel.archived.is_(False))
    total = db.scalar(select(func.count()).select_from(Vessel).where(*where))
    vessels = db.scalars(select(Vessel).where(*where).order_by(Vessel.created_at, Vessel.id).limit(limit).offset(offset)).all()
    return list(vessels), total


def list_revisions(db: Session, vessel: Vessel, limit: int, offset: int, principal: Principal) -> tuple[list[VesselRevision], int]:
    where = and_(VesselRevision.vessel_id == vessel.id, readable_revisions(principal))
    total = db.scalar(select(func.count()).select_from(VesselRevision).where(where))
    revisions = db.scalars(select(VesselRevision).where(where).order_by(VesselRevision.number).limit(limit).offset(offset)).all()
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
            {"label": r.label, "seats": r.seats, "position": {"ref": r.position_ref, "value": r.position_value}, "ss": r.ss}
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
            .where(Vessel.id.in_(ids), readable_revisions(principal),
                   VesselRevision.number == default_revision_number(principal))
        )
    }
    revision_ids = [r.id for r in revisions.values()]
    rows: dict[uuid.UUID, list[SeatRowRecord]] = {rid: [] for rid in revision_ids}
    for row in db.scalars(select(SeatRowRecord).where(SeatRowRecord.revision_id.in_(revision_ids)).order_by(SeatRowRecord.position_index)):
        rows[row.revision_id].append(row)
    latest_submission: dict[uuid.UUID, Submission] = {}
    submissions = select(Submission).where(Submission.revision_id.in_(revision_ids))
    if principal.is_inspector:  # its status is that of the decisions asked of it, not of a withdrawal
        submissions = submissions.where(Submission.status.in_(SUBMITTED_FOR_REVIEW))
    for submission in db.scalars(submissions.order_by(Submission.submitted_at)):
        latest_submission[submission.revision_id] = submission
    approvals = list(db.scalars(select(Approval).where(Approval.vessel_id.in_(ids)).order_by(Approval.approved_at, Approval.sequence)))
    approval_of_submission = {a.submission_id: a for a in approvals}
    latest_approval = {a.vessel_id: a for a in approvals}
    approved_numbers = dict(
        db.execute(select(VesselRevision.id, VesselRevision.number).where(VesselRevision.id.in_([a.revision_id for a in latest_approval.values()]))).all()
    ) if latest_approval else {}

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
        views.append({
            "id": vessel.id,
            "organisation_id": vessel.organisation_id,
            **{name: snapshot[name] for name in IDENTITY_FIELDS},
            "archived": vessel.archived,
            "status": status,
            "current_revision": snapshot,
            "approval": None if approval is None else {
                "number": approval.number, "approved_at": approval.approved_at, "status": approval.status,
                "revision": approved_numbers[approval.revision_id],
            },
            "created_at": vessel.created_at,
            # The inspection body is not told when a draft was last saved.
            "updated_at": revision.created_at if principal.is_inspector else vessel.updated_at,
        })
    return views


def vessel_view(db: Session, vessel: Vessel, principal: Principal) -> dict[str, Any]:
    views = vessel_views(db, [vessel], principal)
    if not views:
        raise not_found("vessel")
    return views[0]


# --- charts --------------------------------------------------------------------------------------


def _chart_query(revision: VesselRevision, options_key: str):
    return select(ChartRecord).where(
        ChartRecord.revision_id == revision.id, ChartRecord.options_key == options_key, ChartRecord.engine_version == engine_version
    )


def chart_record(vessel_id: uuid.UUID, revision_id: uuid.UUID, number: int, name: str, registration_number: str | None,
                 particulars: dict[str, Any], rows: list[dict[str, Any]], options: dict[str, Any],
                 options_key: str, result: dict[str, Any]) -> ChartRecord:
    """A computed chart as a record (not added to any session), its digest over inputs, options and outputs."""
    inputs = {
        "vessel": {"id": str(vessel_id), "name": name, "registration_number": registration_number, "revision": number},
        "particulars": particulars,
        "seat_rows": rows,
    }
    digest = engine.sha256_hex(engine.canonical_json({"inputs": inputs, "options": options, "outputs": result}))
    return ChartRecord(
        revision_id=revision_id,
        options_key=options_key,
        engine_version=result["engine_version"],
        options_json=engine.canonical_json(options),
        inputs_json=engine.canonical_json(inputs),
        result_json=engine.canonical_json(result),
        digest=digest,
    )


def _store_chart(db: Session, vessel: Vessel, revision: VesselRevision, rows: list[dict[str, Any]],
                 options: dict[str, Any], options_key: str, result: dict[str, Any]) -> ChartRecord:
    chart = chart_record(vessel.id, revision.id, revision.number, revision.name, revision.registration_number,
                         particulars_of(revision), rows, options, options_key, result)
    try:
        with db.begin_nested():
            db.add(chart)
            db.flush()
    except IntegrityError:  # computed concurrently by another request: theirs is the same chart
        existing = db.scalar(_chart_query(revision, options_key))
        if existing is None:  # not a twin: the revision went away under us
            raise not_found("vessel") from None
        return existing
    return chart


def chart_for_revision(db: Session, vessel: Vessel, revision: VesselRevision, options_in: dict[str, Any] | None) -> ChartRecord:
    """The stored chart for these options and this engine version, computed and stored if new."""
    particulars = particulars_of(revision)
    options = engine.resolved_options(options_in or {}, particulars)
    options_key = engine.sha256_hex(engine.canonical_json(options))
    existing = db.scalar(_chart_query(revision, options_key))
    if existing is not None:
        return existing
    rows = seat_rows_of(revision)
    return _store_chart(db, vessel, revision, rows, options, options_key, engine.compute_chart(particulars, rows, options))


REISSUE_BATCH_VESSELS = 2000


def reissue_charts(db: Session, progress: Callable[[int, int], None] | None = None) -> int:
    """Computes the default chart of every vessel's current revision that has none for this engine
    version (after an engine update: ENGINE_VERSION changes with the method's source), in vectorised
    batches of the engine; returns how many were made. progress(done, total) is told after each chart.

    Stored charts are never changed. A submitted or approved revision (locked) gets no new chart: what
    was submitted, or approved, is the chart of record until a new revision is submitted."""
    from .. import method

    pending = []
    for vessel, revision in db.execute(
        select(Vessel, VesselRevision).join(
            VesselRevision,
            and_(VesselRevision.vessel_id == Vessel.id, VesselRevision.number == Vessel.current_revision_number),
        ).where(VesselRevision.locked.is_(False)).order_by(Vessel.id)
    ).all():
        particulars = particulars_of(revision)
        options = engine.resolved_options({}, particulars)
        options_key = engine.sha256_hex(engine.canonical_json(options))
        if db.scalar(select(ChartRecord.id).where(ChartRecord.revision_id == revision.id,
                                                  ChartRecord.options_key == options_key,
                                                  ChartRecord.engine_version == engine_version)) is None:
            pending.append((vessel, revision, particulars, options, options_key))
    made = 0
    if progress is not None:
        progress(0, len(pending))
    for lo in range(0, len(pending), REISSUE_BATCH_VESSELS):
        batch = pending[lo : lo + REISSUE_BATCH_VESSELS]
        rows_of = [seat_rows_of(revision) for _, revision, _, _, _ in batch]
        requests = [
            method.ChartRequest(engine.hull(particulars), [method.SeatRow(r["ss"], r["label"]) for r in rows],
                                particulars["service_speed_kn"], options["min_speed_kn"], options["bands_m"])
            for (_, _, particulars, options, _), rows in zip(batch, rows_of)
        ]
        # The default options are the same for every vessel, so one batch serves them all.
        charts = method.build_charts(requests)
        stored = []
        for (vessel, revision, _, options, options_key), rows, chart in zip(batch, rows_of, charts):
            stored.append((vessel, revision, _store_chart(db, vessel, revision, rows, options, options_key, chart.as_dict())))
            made += 1
            if progress is not None:
                progress(made, len(pending))
        # The events last, just before the commit (emitting takes the event counter's lock; see events.emit).
        for vessel, revision, record_ in stored:
            events.emit(db, "chart.reissued", organisation_id=vessel.organisation_id, subject=vessel.id,
                        data={"vessel_id": vessel.id, "revision": revision.number, "chart_digest": record_.digest,
                              "engine_version": record_.engine_version})
        db.commit()
    return made
