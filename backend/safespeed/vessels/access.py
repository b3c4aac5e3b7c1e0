"""Who may read and change a vessel: the tenancy rule as statement builders (WHERE clauses) that every
read of a vessel or revision uses, and the checks built on them."""

from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy import ColumnElement, exists, func, select, true
from sqlalchemy.orm import Session, aliased

from ..accounts.principal import Principal
from ..problems import forbidden, not_found
from .models import Submission, Vessel, VesselRevision

# The one visibility rule. Operators read everything of their own organisation's vessels. The inspection
# body reads a vessel only through what was submitted to it: the revisions with a submission it was asked
# to decide (under review, approved or rejected; not one the operator withdrew), their charts and sheets,
# and nothing of later drafts or of the operator's routes and briefings.
SUBMITTED_FOR_REVIEW = ("submitted", "approved", "rejected")


def visible_vessels(principal: Principal) -> ColumnElement[bool]:
    """Operators see their own organisation's vessels; the inspection body those submitted to it."""
    if principal.is_inspector:
        return exists().where(Submission.vessel_id == Vessel.id, Submission.status.in_(SUBMITTED_FOR_REVIEW))
    return Vessel.organisation_id == principal.organisation_id


def readable_revisions(principal: Principal, revision: Any = VesselRevision) -> ColumnElement[bool]:
    """The revisions of a visible vessel this principal may read (a WHERE clause on VesselRevision, or on
    an alias of it given as `revision`)."""
    if principal.is_inspector:
        return exists().where(Submission.revision_id == revision.id, Submission.status.in_(SUBMITTED_FOR_REVIEW))
    return true()


def default_revision_number(principal: Principal | None) -> Any:
    """The number of the revision a principal reads of a vessel when none is named (a column expression
    correlated on Vessel): the current one; for the inspection body the latest one it may read, so that
    it sees nothing of a later draft, not even its number."""
    if principal is None or not principal.is_inspector:
        return Vessel.current_revision_number
    readable = aliased(VesselRevision)
    return (
        select(func.max(readable.number))
        .where(readable.vessel_id == Vessel.id, readable_revisions(principal, readable))
        .scalar_subquery()
    )


def require_operations_reader(principal: Principal) -> None:
    """Routes and briefings are the operator's own: 404 for the inspection body (existence not disclosed)."""
    if principal.is_inspector:
        raise not_found("vessel")


def vessel_for_principal(
    db: Session, principal: Principal, vessel_id: uuid.UUID, *, for_update: bool = False
) -> Vessel:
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
