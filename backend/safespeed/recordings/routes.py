from __future__ import annotations

import base64
import json
import re
import uuid
from typing import Annotated

from fastapi import APIRouter, Depends, File, Form, Response, UploadFile, status

from ..accounts.deps import AppSettings, CurrentPrincipal, DbSession, ReadDb, VesselEditor
from ..analysis import MAX_FILE_BYTES
from ..api_types import Page, PageParams, file_response
from ..problems import invalid
from ..routing import AuthorisedFirstRoute
from ..vessels.deps import VisibleVessel, VisibleVesselRead
from ..vessels.models import Submission
from . import service
from .schemas import AttachIn, EvidenceSummaryOut, RecordingDetailOut, RecordingOut

router = APIRouter(tags=["recordings"], route_class=AuthorisedFirstRoute)

UPLOAD_PATH = re.compile(r"^/api/v1/vessels/[^/]+/recordings$")
"""The one path whose body may be as large as a recording (settings.max_recording_bytes)."""

FormText = Annotated[str | None, Form()]


def _detail(db, recording) -> RecordingDetailOut:
    (view,) = service.views(db, [recording])
    return RecordingDetailOut.model_validate({**view, "results": json.loads(recording.results_json)})


@router.post("/vessels/{vessel_id}/recordings", response_model=RecordingDetailOut, status_code=status.HTTP_201_CREATED)
def upload_recording(
    vessel: VisibleVessel,
    principal: CurrentPrincipal,
    db: DbSession,
    settings: AppSettings,
    file: Annotated[
        UploadFile | None,
        File(
            description="phyphox CSV or zip, Sensor Logger zip or CSV, AndroSensor CSV, Physics Toolbox CSV, or generic CSV"
        ),
    ] = None,
    seat_row: FormText = None,
    ss: FormText = None,
    speed_kn: FormText = None,
    hs_m: FormText = None,
    t1_s: FormText = None,
    heading_deg: FormText = None,
) -> RecordingDetailOut:
    """Analyse a recording of a crossing and keep it with its results (multipart form). Give the seat
    row (label) or its station ss; speed_kn is used when the file has no speed data; hs_m and t1_s are
    the observed sea (without hs_m there is no prediction); heading_deg 180 = head seas.

    A synchronous route: FastAPI runs it in a worker thread, so parsing and analysing a large file
    does not hold up the event loop."""
    service.require_editor_of(principal, vessel)
    fields = service.parse_fields(
        {"seat_row": seat_row, "ss": ss, "speed_kn": speed_kn, "hs_m": hs_m, "t1_s": t1_s, "heading_deg": heading_deg}
    )
    if file is None:
        raise invalid("file", "the recording file is missing", "a multipart field 'file'", "required")
    data = file.file.read(MAX_FILE_BYTES + 1)
    recording = service.create_recording(
        db, principal, vessel, data, file.filename or "recording", fields, settings.recording_quota_bytes
    )
    return _detail(db, recording)


def _recordings_page(db, principal, vessel, page: PageParams) -> Page[RecordingOut]:
    recordings, total = service.list_recordings(db, principal, vessel, page.limit, page.offset)
    return Page[RecordingOut](
        items=[RecordingOut.model_validate(v) for v in service.views(db, recordings)],
        total=total,
        limit=page.limit,
        offset=page.offset,
    )


@router.get("/vessels/{vessel_id}/recordings", response_model=Page[RecordingOut])
async def list_recordings(
    vessel: VisibleVesselRead, principal: CurrentPrincipal, db: ReadDb, page: Annotated[PageParams, Depends()]
) -> Page[RecordingOut]:
    return await db.run(_recordings_page, principal, vessel, page)


def _summary(db, principal, vessel) -> EvidenceSummaryOut:
    return EvidenceSummaryOut.model_validate(service.evidence_summary(db, principal, vessel))


@router.get("/vessels/{vessel_id}/recordings/summary", response_model=EvidenceSummaryOut)
async def evidence_summary(vessel: VisibleVesselRead, principal: CurrentPrincipal, db: ReadDb) -> EvidenceSummaryOut:
    """All recordings of the vessel, per station: encounters, excursions beyond 1 G, measured/predicted."""
    return await db.run(_summary, principal, vessel)


def _recording_detail(db, principal, vessel, recording_id: uuid.UUID) -> RecordingDetailOut:
    return _detail(db, service.recording_of(db, principal, vessel, recording_id))


@router.get("/vessels/{vessel_id}/recordings/{recording_id}", response_model=RecordingDetailOut)
async def get_recording(
    recording_id: uuid.UUID, vessel: VisibleVesselRead, principal: CurrentPrincipal, db: ReadDb
) -> RecordingDetailOut:
    return await db.run(_recording_detail, principal, vessel, recording_id)


@router.get(
    "/vessels/{vessel_id}/recordings/{recording_id}/file",
    response_class=Response,
    responses={
        200: file_response(
            "application/octet-stream",
            "the file as uploaded, byte for byte (Repr-Digest: its SHA-256, as the recording's sha256)",
        )
    },
)
def get_recording_file(
    recording_id: uuid.UUID, vessel: VisibleVessel, principal: CurrentPrincipal, db: DbSession
) -> Response:
    """The evidence as uploaded. Its bytes may hold anything (a cell `=HYPERLINK(…)`): a name a spreadsheet
    opens by default (.csv, .tsv, .txt) gets `.evidence` appended, so that a double click never hands it to
    a spreadsheet that would run such a cell; the bytes and their hash are the upload's."""
    # A synchronous route: decompressing a large file runs in a worker thread, not on the event loop.
    recording = service.recording_of(db, principal, vessel, recording_id)
    return Response(
        service.raw_file(db, recording),
        media_type="application/octet-stream",
        headers={
            "Content-Disposition": f'attachment; filename="{evidence_filename(recording.filename)}"',
            "Repr-Digest": f"sha-256=:{base64.b64encode(bytes.fromhex(recording.sha256)).decode()}:",
        },
    )


SPREADSHEET_SUFFIXES = (".csv", ".tsv", ".txt", ".tab", ".prn", ".dif", ".slk")


def evidence_filename(uploaded: str) -> str:
    safe = re.sub(r"[^A-Za-z0-9._-]", "_", uploaded) or "recording"
    return f"{safe}.evidence" if safe.lower().endswith(SPREADSHEET_SUFFIXES) else safe


@router.delete("/vessels/{vessel_id}/recordings/{recording_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_recording(
    recording_id: uuid.UUID, vessel: VisibleVessel, principal: CurrentPrincipal, db: DbSession
) -> Response:
    service.delete_recording(db, principal, vessel, recording_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


def attachable_submission(submission_id: uuid.UUID, principal: VesselEditor, db: DbSession) -> Submission:
    """Checked before the body is read (authorisation first): another organisation's submission is 404
    whatever the body says."""
    return service.attachable(db, principal, submission_id)


AttachableSubmission = Annotated[Submission, Depends(attachable_submission)]


@router.post(
    "/submissions/{submission_id}/recordings", response_model=list[RecordingOut], status_code=status.HTTP_201_CREATED
)
def attach_recording(
    submission: AttachableSubmission, body: AttachIn, principal: VesselEditor, db: DbSession
) -> list[RecordingOut]:
    """Attach a recording of the submitted vessel as evidence for the reviewer; answers the attached list."""
    service.attach(db, principal, submission, body.recording_id)
    return _attached(db, principal, submission.id)


@router.delete("/submissions/{submission_id}/recordings/{recording_id}", response_model=list[RecordingOut])
def detach_recording(
    submission: AttachableSubmission, recording_id: uuid.UUID, principal: VesselEditor, db: DbSession
) -> list[RecordingOut]:
    """Take a recording off a submission under review (the recording itself stays); answers the
    attached list. The same rule as attaching: editors of the submitting organisation, while submitted."""
    service.detach(db, principal, submission, recording_id)
    return _attached(db, principal, submission.id)


def _attached(db, principal, submission_id: uuid.UUID) -> list[RecordingOut]:
    return [
        RecordingOut.model_validate(v)
        for v in service.views(db, service.submission_recordings(db, principal, submission_id))
    ]


@router.get("/submissions/{submission_id}/recordings", response_model=list[RecordingOut])
async def submission_recordings(
    submission_id: uuid.UUID, principal: CurrentPrincipal, db: ReadDb
) -> list[RecordingOut]:
    return await db.run(_attached, principal, submission_id)
