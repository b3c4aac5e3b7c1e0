"""The events' payloads, `{"type", "id", "at", "data"}`, one model per type (a discriminated union in
OpenAPI), and the webhook management bodies. Payloads carry ids, numbers and digests only: no names,
comments, reasons or e-mail addresses, so an event never carries another organisation's text."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal, Union, cast, get_args

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..api_types import RequestModel

Digest = Annotated[str, Field(pattern=r"^[0-9a-f]{64}$", description="SHA-256, lower-case hex")]


class _Data(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SubmissionData(_Data):
    submission_id: uuid.UUID
    vessel_id: uuid.UUID
    revision: int
    chart_digest: Digest
    approval_number: str | None = Field(default=None, description="Set on submission.approved")


class ApprovalData(_Data):
    approval_number: str
    submission_id: uuid.UUID
    vessel_id: uuid.UUID
    revision: int
    chart_digest: Digest
    superseded_by: str | None = Field(default=None, description="Set on approval.superseded: the new approval's number")


class ChartReissuedData(_Data):
    vessel_id: uuid.UUID
    revision: int
    chart_digest: Digest
    engine_version: str


class RecordingAddedData(_Data):
    recording_id: uuid.UUID
    vessel_id: uuid.UUID
    sha256: Digest = Field(description="Digest of the recording as stored")


class _Event(BaseModel):
    id: uuid.UUID = Field(
        description="Unique per event; the same in every delivery (the webhook-id header) and in the feed"
    )
    at: dt.datetime


class SubmissionSubmitted(_Event):
    type: Literal["submission.submitted"]
    data: SubmissionData


class SubmissionApproved(_Event):
    type: Literal["submission.approved"]
    data: SubmissionData


class SubmissionRejected(_Event):
    type: Literal["submission.rejected"]
    data: SubmissionData


class SubmissionWithdrawn(_Event):
    type: Literal["submission.withdrawn"]
    data: SubmissionData


class ApprovalRevoked(_Event):
    type: Literal["approval.revoked"]
    data: ApprovalData


class ApprovalSuperseded(_Event):
    type: Literal["approval.superseded"]
    data: ApprovalData


class ChartReissued(_Event):
    type: Literal["chart.reissued"]
    data: ChartReissuedData


class RecordingAdded(_Event):
    type: Literal["recording.added"]
    data: RecordingAddedData


EVENT_MODELS = (
    SubmissionSubmitted,
    SubmissionApproved,
    SubmissionRejected,
    SubmissionWithdrawn,
    ApprovalRevoked,
    ApprovalSuperseded,
    ChartReissued,
    RecordingAdded,
)
EventType = Literal[
    "submission.submitted",
    "submission.approved",
    "submission.rejected",
    "submission.withdrawn",
    "approval.revoked",
    "approval.superseded",
    "chart.reissued",
    "recording.added",
]
EVENT_TYPES: tuple[str, ...] = get_args(EventType)
DATA_MODELS: dict[str, type[_Data]] = {
    get_args(m.model_fields["type"].annotation)[0]: cast(type[_Data], m.model_fields["data"].annotation)
    for m in EVENT_MODELS
}

# Union of the tuple: the union of its models (the | form cannot spread a tuple, so UP007 does not apply).
EventOut = Annotated[Union[EVENT_MODELS], Field(discriminator="type")]  # type: ignore[valid-type]  # noqa: UP007


class EventPage(BaseModel):
    items: list[EventOut]
    next_cursor: uuid.UUID | None = Field(
        description="Pass as `after` for the next page (the last item's id; `after` again when empty)"
    )


class WebhookCreate(RequestModel):
    url: str = Field(
        min_length=1, max_length=2048, description="http or https; see docs/contract.md for what is refused"
    )
    event_types: list[EventType] = Field(min_length=1, max_length=len(EVENT_TYPES))

    @field_validator("event_types")
    @classmethod
    def _distinct(cls, value: list[str]) -> list[str]:
        return sorted(set(value))


class WebhookOut(BaseModel):
    id: uuid.UUID
    url: str
    event_types: list[EventType]
    enabled: bool
    disabled_at: dt.datetime | None
    disabled_reason: str | None
    consecutive_failures: int
    created_at: dt.datetime
    created_by: str


class WebhookCreated(WebhookOut):
    secret: str = Field(description="The signing secret (whsec_…), shown this once only.")


class DeliveryOut(BaseModel):
    id: uuid.UUID
    event_id: uuid.UUID
    event_type: EventType
    event_at: dt.datetime
    status: Literal["pending", "delivered", "failed", "cancelled"]
    attempts: int
    next_attempt_at: dt.datetime | None
    last_attempt_at: dt.datetime | None
    last_status_code: int | None
    last_error: str | None
    delivered_at: dt.datetime | None
