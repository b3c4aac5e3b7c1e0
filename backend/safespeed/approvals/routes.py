from __future__ import annotations

import uuid
from typing import Annotated, Literal

from fastapi import APIRouter, Depends, Query, Request, status

from ..accounts import ratelimit
from ..accounts.deps import AppSettings, AuditReader, CurrentPrincipal, DbSession, ReadDb, Reviewer, VesselEditor
from ..api_types import Page, PageParams
from ..audit import service as audit
from ..audit.schemas import AuditEntryOut
from ..routing import AuthorisedFirstRoute
from . import service
from .schemas import (
    ApprovalOut,
    Rejection,
    ReviewDecision,
    Revocation,
    SubmissionCreate,
    SubmissionOut,
    VerificationOut,
)

router = APIRouter(tags=["approvals"], route_class=AuthorisedFirstRoute)


def _out(db, submission) -> SubmissionOut:
    return SubmissionOut.model_validate(service.submission_view(db, submission))


@router.post("/vessels/{vessel_id}/submissions", response_model=SubmissionOut, status_code=status.HTTP_201_CREATED)
def submit(
    vessel_id: uuid.UUID, principal: VesselEditor, db: DbSession, body: SubmissionCreate | None = None
) -> SubmissionOut:
    return _out(db, service.submit(db, principal, vessel_id, body or SubmissionCreate()))


def _submissions_page(
    db, principal, page: PageParams, status: str | None, vessel_id: uuid.UUID | None, organisation_id: uuid.UUID | None
) -> Page[SubmissionOut]:
    items, total = service.list_submissions(db, principal, page.limit, page.offset, status, vessel_id, organisation_id)
    views = [SubmissionOut.model_validate(view) for view in service.submission_views(db, items)]
    return Page[SubmissionOut](items=views, total=total, limit=page.limit, offset=page.offset)


@router.get("/submissions", response_model=Page[SubmissionOut])
async def list_submissions(
    principal: CurrentPrincipal,
    db: ReadDb,
    page: Annotated[PageParams, Depends()],
    status: Literal["submitted", "approved", "rejected", "withdrawn"] | None = None,
    vessel_id: uuid.UUID | None = None,
    organisation_id: uuid.UUID | None = None,
) -> Page[SubmissionOut]:
    return await db.run(_submissions_page, principal, page, status, vessel_id, organisation_id)


def _submission_out(db, principal, submission_id: uuid.UUID) -> SubmissionOut:
    return _out(db, service.submission_for_principal(db, principal, submission_id))


@router.get("/submissions/{submission_id}", response_model=SubmissionOut)
async def get_submission(submission_id: uuid.UUID, principal: CurrentPrincipal, db: ReadDb) -> SubmissionOut:
    return await db.run(_submission_out, principal, submission_id)


@router.post("/submissions/{submission_id}/approve", response_model=SubmissionOut)
def approve(
    submission_id: uuid.UUID, principal: Reviewer, db: DbSession, body: ReviewDecision | None = None
) -> SubmissionOut:
    return _out(db, service.approve(db, principal, submission_id, body.comment if body else None))


@router.post("/submissions/{submission_id}/reject", response_model=SubmissionOut)
def reject(submission_id: uuid.UUID, body: Rejection, principal: Reviewer, db: DbSession) -> SubmissionOut:
    return _out(db, service.reject(db, principal, submission_id, body.comment))


@router.post("/submissions/{submission_id}/withdraw", response_model=SubmissionOut)
def withdraw(submission_id: uuid.UUID, principal: VesselEditor, db: DbSession) -> SubmissionOut:
    return _out(db, service.withdraw(db, principal, submission_id))


@router.post("/approvals/{number}/revoke", response_model=ApprovalOut)
def revoke(number: str, body: Revocation, principal: Reviewer, db: DbSession) -> ApprovalOut:
    return ApprovalOut.model_validate(service.approval_view(db, service.revoke(db, principal, number, body.reason)))


@router.get(
    "/verify/{number}",
    response_model=VerificationOut,
    tags=["public"],
    responses={429: {"description": "Too many lookups from this client (Retry-After)"}},
)
def verify(number: str, request: Request, db: DbSession, settings: AppSettings) -> VerificationOut:
    """Public: anyone holding a sheet checks its approval number here, without logging in. Rate-limited
    per client address across all app processes."""
    ratelimit.hit(
        db,
        "verify",
        request.client.host if request.client else "unknown",
        settings.verify_max_requests_per_client,
        settings.verify_window_s,
    )
    return VerificationOut.model_validate(service.verification(db, number))


def _audit_page(db, principal, page: PageParams, entity_id, entity_type, action, actor) -> Page[AuditEntryOut]:
    entries, total = audit.list_audit(
        db, principal, page.limit, page.offset, entity_id, entity_type=entity_type, action=action, actor=actor
    )
    return Page[AuditEntryOut](
        items=[AuditEntryOut.model_validate(e) for e in entries], total=total, limit=page.limit, offset=page.offset
    )


@router.get("/audit", response_model=Page[AuditEntryOut])
async def audit_log(
    principal: AuditReader,
    db: ReadDb,
    page: Annotated[PageParams, Depends()],
    entity_id: Annotated[str | None, Query(max_length=100)] = None,
    entity_type: Annotated[str | None, Query(max_length=50)] = None,
    action: Annotated[
        str | None, Query(max_length=100, description="an action, or its prefix ending in '.' (e.g. 'submission.')")
    ] = None,
    actor: Annotated[str | None, Query(max_length=320)] = None,
) -> Page[AuditEntryOut]:
    return await db.run(_audit_page, principal, page, entity_id, entity_type, action, actor)
