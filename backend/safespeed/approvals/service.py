from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy import ColumnElement, func, select, true
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from ..accounts.models import Organisation
from ..accounts.principal import Principal
from ..audit.service import record
from ..db import utcnow
from ..events import service as events
from ..problems import conflict, forbidden, not_found
from ..vessels.access import require_editor, vessel_for_principal
from ..vessels.models import Approval, ChartRecord, Submission, Vessel, VesselRevision
from ..vessels.revisions import revision_of
from ..vessels.stored_charts import chart_for_revision
from .models import ApprovalCounter
from .schemas import SubmissionCreate

APPROVAL_PREFIX = "JCI"


def _snapshot(submission: Submission) -> dict[str, Any]:
    return {
        "status": submission.status,
        "reviewed_by": submission.reviewed_by,
        "review_comment": submission.review_comment,
    }


def _submission_changed(
    db: Session,
    principal: Principal,
    submission: Submission,
    action: str,
    event: str,
    *,
    before: dict[str, Any] | None = None,
    after: dict[str, Any] | None = None,
    **event_extra: Any,
) -> None:
    """A submission's step in the review loop, said once: its audit entry and its event (both in the
    caller's transaction)."""
    record(
        db,
        principal,
        f"submission.{action}",
        "submission",
        submission.id,
        organisation_id=submission.organisation_id,
        before=before,
        after=after if after is not None else _snapshot(submission),
    )
    events.emit(
        db,
        f"submission.{event}",
        organisation_id=submission.organisation_id,
        subject=submission.vessel_id,
        inspectors=True,
        data=_event_data(db, submission.id, submission, **event_extra),
    )


def readable_submissions(principal: Principal) -> ColumnElement[bool]:
    """The inspection body reads every submission made to it; an operator its own organisation's."""
    return true() if principal.is_inspector else Submission.organisation_id == principal.organisation_id


def submission_for_principal(
    db: Session, principal: Principal, submission_id: uuid.UUID, *, for_update: bool = False
) -> Submission:
    query = select(Submission).where(Submission.id == submission_id, readable_submissions(principal))
    if for_update:
        query = query.with_for_update().execution_options(populate_existing=True)
    submission = db.scalar(query)
    if submission is None:
        raise not_found("submission")
    return submission


def submit(db: Session, principal: Principal, vessel_id: uuid.UUID, body: SubmissionCreate) -> Submission:
    """Submit a revision's chart to the inspection body; the revision is locked from here on."""
    vessel = vessel_for_principal(db, principal, vessel_id, for_update=True)
    require_editor(principal, vessel)
    if vessel.archived:
        raise conflict("The vessel is archived.")
    open_submission = db.scalar(
        select(Submission.id).where(Submission.vessel_id == vessel.id, Submission.status == "submitted")
    )
    if open_submission is not None:
        raise conflict("This vessel already has a submission under review; withdraw it first.")
    revision = revision_of(db, vessel, body.revision)
    options = body.options.model_dump() if body.options is not None else None
    chart = chart_for_revision(db, vessel, revision, options)
    revision.locked = True
    submission = Submission(
        organisation_id=vessel.organisation_id,
        vessel_id=vessel.id,
        revision_id=revision.id,
        chart_id=chart.id,
        status="submitted",
        comment=body.comment,
        submitted_by=principal.actor,
    )
    db.add(submission)
    db.flush()
    _submission_changed(
        db,
        principal,
        submission,
        "create",
        "submitted",
        after={"vessel_id": str(vessel.id), "revision": revision.number, "chart_digest": chart.digest},
    )
    db.commit()
    return submission


def _require_reviewer(principal: Principal) -> None:
    if not principal.can_review:
        raise forbidden("Only a reviewer of the inspection body decides on submissions.")


def _open_for_review(db: Session, principal: Principal, submission_id: uuid.UUID) -> Submission:
    """The submission under review, locked with its vessel: the vessel first, the order archiving takes
    them in (vessels.service.delete_vessel), so a decision and an archive never deadlock and an archived
    vessel's submission is never decided."""
    vessel_id = submission_for_principal(db, principal, submission_id).vessel_id
    _require_reviewer(principal)
    vessel = db.execute(
        select(Vessel).where(Vessel.id == vessel_id).with_for_update().execution_options(populate_existing=True)
    ).scalar_one()
    submission = submission_for_principal(db, principal, submission_id, for_update=True)
    if submission.status != "submitted":
        raise conflict(f"The submission is {submission.status}, not under review.")
    if vessel.archived:
        raise conflict("The vessel is archived; its submission cannot be decided.")
    return submission


def _next_approval_number(db: Session, year: int) -> tuple[int, str]:
    query = (
        select(ApprovalCounter)
        .where(ApprovalCounter.year == year)
        .with_for_update()
        .execution_options(populate_existing=True)
    )
    counter = db.scalar(query)
    if counter is None:
        try:
            with db.begin_nested():
                db.add(ApprovalCounter(year=year, last_sequence=0))
                db.flush()
        except IntegrityError:  # another approval opened the year at the same moment
            pass
        counter = db.execute(query).scalar_one()
    counter.last_sequence += 1
    return counter.last_sequence, f"{APPROVAL_PREFIX}-{year}-{counter.last_sequence:06d}"


def approve(db: Session, principal: Principal, submission_id: uuid.UUID, comment: str | None) -> Submission:
    """Approve: number the approval, and supersede the vessel's earlier valid approval."""
    submission = _open_for_review(db, principal, submission_id)
    before = _snapshot(submission)
    now = utcnow()
    sequence, number = _next_approval_number(db, now.year)
    approval = Approval(
        number=number,
        year=now.year,
        sequence=sequence,
        submission_id=submission.id,
        vessel_id=submission.vessel_id,
        revision_id=submission.revision_id,
        chart_id=submission.chart_id,
        approving_organisation_id=principal.organisation_id,
        approved_at=now,
        approved_by=principal.actor,
        status="valid",
    )
    db.add(approval)
    db.flush()
    earlier = db.scalars(
        select(Approval).where(
            Approval.vessel_id == submission.vessel_id, Approval.status == "valid", Approval.id != approval.id
        )
    ).all()
    for old in earlier:
        old.status = "superseded"
        old.superseded_at = now
        old.superseded_by_id = approval.id
        record(
            db,
            principal,
            "approval.supersede",
            "approval",
            old.number,
            organisation_id=submission.organisation_id,
            before={"status": "valid"},
            after={"status": "superseded", "superseded_by": number},
        )
        events.emit(
            db,
            "approval.superseded",
            organisation_id=submission.organisation_id,
            subject=old.vessel_id,
            inspectors=True,
            data=_event_data(db, old.submission_id, old, approval_number=old.number, superseded_by=number),
        )
    submission.status = "approved"
    submission.reviewed_at = now
    submission.reviewed_by = principal.actor
    submission.review_comment = comment
    _submission_changed(
        db,
        principal,
        submission,
        "approve",
        "approved",
        before=before,
        after={**_snapshot(submission), "approval_number": number},
        approval_number=number,
    )
    db.commit()
    return submission


def reject(db: Session, principal: Principal, submission_id: uuid.UUID, comment: str) -> Submission:
    submission = _open_for_review(db, principal, submission_id)
    before = _snapshot(submission)
    submission.status = "rejected"
    submission.reviewed_at = utcnow()
    submission.reviewed_by = principal.actor
    submission.review_comment = comment
    _submission_changed(db, principal, submission, "reject", "rejected", before=before)
    db.commit()
    return submission


def withdraw(db: Session, principal: Principal, submission_id: uuid.UUID) -> Submission:
    submission = submission_for_principal(db, principal, submission_id, for_update=True)
    if not principal.can_edit_vessels or submission.organisation_id != principal.organisation_id:
        raise forbidden("Only an editor of the operating organisation withdraws its submissions.")
    if submission.status != "submitted":
        raise conflict(f"The submission is {submission.status}; only one under review can be withdrawn.")
    before = _snapshot(submission)
    submission.status = "withdrawn"
    _submission_changed(db, principal, submission, "withdraw", "withdrawn", before=before)
    db.commit()
    return submission


def list_submissions(
    db: Session,
    principal: Principal,
    limit: int,
    offset: int,
    status: str | None,
    vessel_id: uuid.UUID | None,
    organisation_id: uuid.UUID | None = None,
) -> tuple[list[Submission], int]:
    where = [readable_submissions(principal)]
    if status is not None:
        where.append(Submission.status == status)
    if vessel_id is not None:
        where.append(Submission.vessel_id == vessel_id)
    if organisation_id is not None:
        where.append(Submission.organisation_id == organisation_id)
    total = db.execute(select(func.count()).select_from(Submission).where(*where)).scalar_one()
    items = db.scalars(
        select(Submission)
        .where(*where)
        .order_by(Submission.submitted_at.desc(), Submission.id)
        .limit(limit)
        .offset(offset)
    ).all()
    return list(items), total


def approval_by_number(db: Session, number: str, *, for_update: bool = False) -> Approval:
    # Numbers are read off paper and typed in: forgive case and surrounding spaces.
    query = select(Approval).where(Approval.number == number.strip().upper())
    if for_update:
        query = query.with_for_update().execution_options(populate_existing=True)
    approval = db.scalar(query)
    if approval is None:
        raise not_found("approval")
    return approval


def revoke(db: Session, principal: Principal, number: str, reason: str) -> Approval:
    _require_reviewer(principal)  # before the lookup: a non-reviewer learns nothing of which numbers exist
    approval = approval_by_number(db, number, for_update=True)
    if approval.status == "revoked":
        raise conflict("The approval is already revoked.")
    before = {"status": approval.status}
    approval.status = "revoked"
    approval.revoked_at = utcnow()
    approval.revoked_by = principal.actor
    approval.revoke_reason = reason
    organisation_id = db.execute(select(Vessel.organisation_id).where(Vessel.id == approval.vessel_id)).scalar_one()
    record(
        db,
        principal,
        "approval.revoke",
        "approval",
        approval.number,
        organisation_id=organisation_id,
        before=before,
        after={"status": "revoked", "reason": reason},
    )
    events.emit(
        db,
        "approval.revoked",
        organisation_id=organisation_id,
        subject=approval.vessel_id,
        inspectors=True,
        data=_event_data(db, approval.submission_id, approval, approval_number=approval.number),
    )
    db.commit()
    return approval


def _event_data(db: Session, submission_id: uuid.UUID, of: Submission | Approval, **extra: Any) -> dict[str, Any]:
    """An event's data (safespeed/events/schemas.py): ids, the revision number and the chart digest only."""
    revision = db.scalar(select(VesselRevision.number).where(VesselRevision.id == of.revision_id))
    digest = db.scalar(select(ChartRecord.digest).where(ChartRecord.id == of.chart_id))
    return {
        "submission_id": submission_id,
        "vessel_id": of.vessel_id,
        "revision": revision,
        "chart_digest": digest,
        **extra,
    }


def _approval_dict(approval: Approval, superseded_by: str | None) -> dict[str, Any]:
    return {
        "number": approval.number,
        "status": approval.status,
        "approved_at": approval.approved_at,
        "approved_by": approval.approved_by,
        "superseded_at": approval.superseded_at,
        "superseded_by": superseded_by,
        "revoked_at": approval.revoked_at,
        "revoke_reason": approval.revoke_reason,
    }


def _successor_number(db: Session, approval: Approval) -> str | None:
    if approval.superseded_by_id is None:
        return None
    return db.execute(select(Approval.number).where(Approval.id == approval.superseded_by_id)).scalar_one()


def approval_view(db: Session, approval: Approval | None) -> dict[str, Any] | None:
    if approval is None:
        return None
    return _approval_dict(approval, _successor_number(db, approval))


def submission_views(db: Session, submissions: list[Submission]) -> list[dict[str, Any]]:
    """The API view of many submissions in a fixed handful of queries."""
    if not submissions:
        return []
    revisions = {
        r.id: r
        for r in db.scalars(select(VesselRevision).where(VesselRevision.id.in_({s.revision_id for s in submissions})))
    }
    organisations = {
        o.id: o
        for o in db.scalars(select(Organisation).where(Organisation.id.in_({s.organisation_id for s in submissions})))
    }
    digests = dict(
        db.execute(
            select(ChartRecord.id, ChartRecord.digest).where(ChartRecord.id.in_({s.chart_id for s in submissions}))
        ).all()
    )
    approvals = {
        a.submission_id: a
        for a in db.scalars(select(Approval).where(Approval.submission_id.in_([s.id for s in submissions])))
    }
    successor_ids = {a.superseded_by_id for a in approvals.values() if a.superseded_by_id}
    successors = (
        dict(db.execute(select(Approval.id, Approval.number).where(Approval.id.in_(successor_ids))).all())
        if successor_ids
        else {}
    )
    views = []
    for submission in submissions:
        revision = revisions[submission.revision_id]
        organisation = organisations[submission.organisation_id]
        approval = approvals.get(submission.id)
        views.append(
            {
                "id": submission.id,
                "vessel_id": submission.vessel_id,
                "vessel_name": revision.name,
                "organisation": {"id": organisation.id, "name": organisation.name},
                "revision": revision.number,
                "status": submission.status,
                "comment": submission.comment,
                "submitted_at": submission.submitted_at,
                "submitted_by": submission.submitted_by,
                "reviewed_at": submission.reviewed_at,
                "reviewed_by": submission.reviewed_by,
                "review_comment": submission.review_comment,
                "chart_digest": digests[submission.chart_id],
                "approval": None
                if approval is None
                else _approval_dict(
                    approval, successors.get(approval.superseded_by_id) if approval.superseded_by_id else None
                ),
            }
        )
    return views


def submission_view(db: Session, submission: Submission) -> dict[str, Any]:
    return submission_views(db, [submission])[0]


def verification(db: Session, number: str) -> dict[str, Any]:
    approval = approval_by_number(db, number)
    revision = db.get_one(VesselRevision, approval.revision_id)
    organisation = db.get_one(Organisation, approval.approving_organisation_id)
    digest = db.scalar(select(ChartRecord.digest).where(ChartRecord.id == approval.chart_id))
    return {
        "approval_number": approval.number,
        "status": approval.status,
        "vessel_name": revision.name,
        "registration_number": revision.registration_number,
        "revision": revision.number,
        "approved_at": approval.approved_at,
        "approving_organisation": organisation.name,
        "chart_digest": digest,
        "superseded_by": _successor_number(db, approval),
        "revoked_at": approval.revoked_at,
    }
