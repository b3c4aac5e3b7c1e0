from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, Field

from ..api_types import RequestModel
from ..vessels.schemas import ChartOptions

Comment = Annotated[str, Field(max_length=4000)]


class SubmissionCreate(RequestModel):
    revision: Annotated[int, Field(ge=1, le=1_000_000)] | None = None
    """None: the current revision."""
    options: ChartOptions | None = None
    """None: the default chart options."""
    comment: Comment | None = None


class ReviewDecision(RequestModel):
    comment: Comment | None = None


class Rejection(RequestModel):
    comment: Annotated[str, Field(min_length=1, max_length=4000)]


class Revocation(RequestModel):
    reason: Annotated[str, Field(min_length=1, max_length=4000)]


class OrganisationRef(BaseModel):
    id: uuid.UUID
    name: str


class ApprovalOut(BaseModel):
    number: str
    status: Literal["valid", "superseded", "revoked"]
    approved_at: dt.datetime
    approved_by: str
    superseded_at: dt.datetime | None
    superseded_by: str | None
    revoked_at: dt.datetime | None
    revoke_reason: str | None


class SubmissionOut(BaseModel):
    id: uuid.UUID
    vessel_id: uuid.UUID
    vessel_name: str
    organisation: OrganisationRef
    revision: int
    status: Literal["submitted", "approved", "rejected", "withdrawn"]
    comment: str | None
    submitted_at: dt.datetime
    submitted_by: str
    reviewed_at: dt.datetime | None
    reviewed_by: str | None
    review_comment: str | None
    chart_digest: str
    approval: ApprovalOut | None


class VerificationOut(BaseModel):
    """What anyone holding the sheet can check: no login, nothing beyond what the sheet shows."""

    approval_number: str
    status: Literal["valid", "superseded", "revoked"]
    vessel_name: str
    registration_number: str | None
    revision: int
    approved_at: dt.datetime
    approving_organisation: str
    chart_digest: str
    superseded_by: str | None
    revoked_at: dt.datetime | None
