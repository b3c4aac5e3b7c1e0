from __future__ import annotations

import gzip
import json
import math
import uuid
from dataclasses import dataclass
from typing import Any

from sqlalchemy import ColumnElement, delete, func, select, true
from sqlalchemy.orm import Session

from ..accounts.principal import Principal
from ..analysis import MAX_FILE_BYTES, Conditions, RecordingError, too_large
from ..approvals.service import submission_for_principal
from ..audit import service as audit
from ..events import service as events
from ..method.errors import InvalidInput
from ..problems import FieldError, Problem, busy, conflict, forbidden, invalid, invalid_input_problem, not_found
from ..processes import Busy
from ..vessels import engine as vessel_engine
from ..vessels.access import SUBMITTED_FOR_REVIEW, require_editor
from ..vessels.models import Submission, Vessel
from ..vessels.revisions import particulars_of, revision_of, seat_rows_of
from .models import Recording, RecordingFile, RecordingLeg, SubmissionRecording
from .worker import WAITING_PER_ORGANISATION, Analysed, analyse_in_worker

# Request fields and their ranges (the same as the analysis' Conditions refuse).
FIELD_RANGES: dict[str, tuple[float, float, bool]] = {
    # name: (low, high, low is exclusive)
    "ss": (0.0, 10.0, False),
    "speed_kn": (0.0, 100.0, False),
    "hs_m": (0.0, 20.0, True),
    "t1_s": (0.0, 30.0, True),
    "heading_deg": (0.0, 360.0, False),
}


@dataclass(frozen=True)
class UploadFields:
    seat_row: str | None
    ss: float | None
    speed_kn: float | None
    hs_m: float | None
    t1_s: float | None
    heading_deg: float | None


def _allowed(name: str) -> str:
    low, high, open_low = FIELD_RANGES[name]
    return f"{'>' if open_low else '>='} {low:g} and <= {high:g}"


def _bounds(name: str) -> dict[str, float]:
    low, high, open_low = FIELD_RANGES[name]
    return {"gt" if open_low else "ge": low, "le": high}


def parse_fields(raw: dict[str, str | None]) -> UploadFields:
    """The form's text fields as numbers, refused at the field (422) like any request body."""
    values: dict[str, float | None] = {}
    for name, (low, high, open_low) in FIELD_RANGES.items():
        text = raw.get(name)
        if text is None or text.strip() == "":
            values[name] = None
            continue
        try:
            value = float(text)
        except ValueError:
            raise invalid(
                name, f"{name} is not a number", "a finite number", "invalid_type", {"type": "number"}
            ) from None
        if not math.isfinite(value) or value < low or value > high or (open_low and value == low):
            raise invalid(name, f"{name} is out of range", _allowed(name), "out_of_range", _bounds(name))
        values[name] = value
    seat_row = raw.get("seat_row")
    seat_row = None if seat_row is None or not seat_row.strip() else seat_row.strip()
    if seat_row is not None and ("\x00" in seat_row or len(seat_row) > 200):
        raise invalid(
            "seat_row",
            "seat_row is not a seat row label",
            "a seat row label of the vessel",
            "too_long",
            {"max_length": 200},
        )
    if seat_row is None and values["ss"] is None:
        raise invalid(
            "seat_row",
            "give the seat row or its station ss, one of the two",
            "seat_row: a seat row label of the vessel, or ss: 0 to 10",
            "required",
            {"or": "ss"},
        )
    if seat_row is not None and values["ss"] is not None:
        raise invalid(
            "seat_row",
            "give the seat row or its station ss, one of the two",
            "seat_row: a seat row label of the vessel, or ss: 0 to 10",
            "exclusive",
            {"with": "ss"},
        )
    return UploadFields(
        seat_row, values["ss"], values["speed_kn"], values["hs_m"], values["t1_s"], values["heading_deg"]
    )


def recording_view(recording: Recording, legs: list[RecordingLeg], submissions: list[uuid.UUID]) -> dict[str, Any]:
    return {
        "id": recording.id,
        "vessel_id": recording.vessel_id,
        "revision_number": recording.revision_number,
        "filename": recording.filename,
        "size_bytes": recording.size_bytes,
        "sha256": recording.sha256,
        "format": recording.format,
        "sample_rate_hz": recording.sample_rate_hz,
        "duration_s": recording.duration_s,
        "seat_row": recording.seat_row,
        "ss": recording.ss,
        "speed_kn": recording.speed_kn,
        "hs_m": recording.hs_m,
        "t1_s": recording.t1_s,
        "heading_deg": recording.heading_deg,
        "encounters": recording.encounters,
        "beyond_1g_count": recording.beyond_1g_count,
        "legs": [leg_view(leg) for leg in sorted(legs, key=lambda leg: leg.leg_index)],
        "submission_ids": submissions,
        "created_at": recording.created_at,
        "created_by": recording.created_by,
    }


def leg_view(leg: RecordingLeg) -> dict[str, Any]:
    interval = None if leg.down_max_1000_low_g is None else [leg.down_max_1000_low_g, leg.down_max_1000_high_g]
    ratio = (
        None
        if leg.ratio_max_1000 is None
        else {"max_1000": leg.ratio_max_1000, "max_1000_interval": [leg.ratio_max_1000_low, leg.ratio_max_1000_high]}
    )
    return {
        "index": leg.leg_index,
        "start_s": leg.start_s,
        "end_s": leg.end_s,
        "speed_kn": leg.speed_kn,
        "encounters": leg.encounters,
        "encounter_period_s": leg.encounter_period_s,
        "down": {
            "mean_g": leg.down_mean_g,
            "significant_g": leg.down_significant_g,
            "tenth_g": leg.down_tenth_g,
            "max_g": leg.down_max_g,
            "max_1000_g": leg.down_max_1000_g,
            "max_1000_interval_g": interval,
        },
        "up": {"significant_g": leg.up_significant_g, "max_g": leg.up_max_g},
        "beyond_1g": {"count": leg.beyond_1g_count, "per_minute": leg.beyond_1g_per_minute},
        "lift_offs": leg.lift_offs,
        "max_impact_velocity_mps": leg.max_impact_velocity_mps,
        "predicted": None
        if leg.predicted_down_max_1000_g is None
        else {
            "down_significant_g": leg.predicted_down_significant_g,
            "down_max_1000_g": leg.predicted_down_max_1000_g,
            "flags": json.loads(leg.prediction_flags),
        },
        "measured_over_predicted": ratio,
    }


def _legs_of(db: Session, ids: list[uuid.UUID]) -> dict[uuid.UUID, list[RecordingLeg]]:
    legs: dict[uuid.UUID, list[RecordingLeg]] = {i: [] for i in ids}
    if ids:
        for leg in db.scalars(select(RecordingLeg).where(RecordingLeg.recording_id.in_(ids))):
            legs[leg.recording_id].append(leg)
    return legs


def _submissions_of(db: Session, ids: list[uuid.UUID]) -> dict[uuid.UUID, list[uuid.UUID]]:
    found: dict[uuid.UUID, list[uuid.UUID]] = {i: [] for i in ids}
    if ids:
        rows = db.execute(
            select(SubmissionRecording.recording_id, SubmissionRecording.submission_id)
            .where(SubmissionRecording.recording_id.in_(ids))
            .order_by(SubmissionRecording.attached_at)
        )
        for recording_id, submission_id in rows:
            found[recording_id].append(submission_id)
    return found


def views(db: Session, recordings: list[Recording]) -> list[dict[str, Any]]:
    ids = [r.id for r in recordings]
    legs, submissions = _legs_of(db, ids), _submissions_of(db, ids)
    return [recording_view(r, legs[r.id], submissions[r.id]) for r in recordings]


def readable_recordings(principal: Principal) -> ColumnElement[bool]:
    """Inspectors see a vessel's recordings only as evidence attached to a submission made to them (not
    one the operator withdrew: vessels.access.SUBMITTED_FOR_REVIEW)."""
    if principal.is_inspector:
        return Recording.id.in_(
            select(SubmissionRecording.recording_id)
            .join(Submission, Submission.id == SubmissionRecording.submission_id)
            .where(Submission.status.in_(SUBMITTED_FOR_REVIEW))
        )
    return true()


def list_recordings(
    db: Session, principal: Principal, vessel: Vessel, limit: int, offset: int
) -> tuple[list[Recording], int]:
    query = select(Recording).where(Recording.vessel_id == vessel.id, readable_recordings(principal))
    total = db.execute(select(func.count()).select_from(query.subquery())).scalar_one()
    rows = db.scalars(query.order_by(Recording.created_at.desc(), Recording.id).limit(limit).offset(offset)).all()
    return list(rows), total


def recording_of(db: Session, principal: Principal, vessel: Vessel, recording_id: uuid.UUID) -> Recording:
    recording = db.scalar(
        select(Recording).where(
            Recording.id == recording_id, Recording.vessel_id == vessel.id, readable_recordings(principal)
        )
    )
    if recording is None:
        raise not_found("recording")
    return recording


def _station(db: Session, vessel: Vessel, fields: UploadFields) -> tuple[Any, float, int]:
    revision = revision_of(db, vessel)
    hull = vessel_engine.hull(particulars_of(revision))
    if fields.ss is not None:
        return hull, fields.ss, revision.number
    rows = seat_rows_of(revision)
    match = next((r for r in rows if r["label"] == fields.seat_row), None)
    if match is None:
        labels = ", ".join(repr(r["label"]) for r in rows[:12])
        raise invalid(
            "seat_row",
            f"the vessel has no seat row {fields.seat_row!r}",
            f"one of {labels}",
            "not_one_of",
            {"allowed": [r["label"] for r in rows]},
        )
    return hull, float(match["ss"]), revision.number


BUSY_RETRY_AFTER_S = 10


def stored_bytes(db: Session, organisation_id: uuid.UUID) -> int:
    """The bytes of the recordings the organisation keeps, as uploaded (what its quota counts)."""
    total = db.scalar(
        select(func.coalesce(func.sum(Recording.size_bytes), 0))
        .join(Vessel, Vessel.id == Recording.vessel_id)
        .where(Vessel.organisation_id == organisation_id)
    )
    return int(total or 0)


def _check_quota(db: Session, organisation_id: uuid.UUID, size_bytes: int, quota_bytes: int) -> None:
    stored = stored_bytes(db, organisation_id)
    if stored + size_bytes > quota_bytes:
        raise invalid(
            "file",
            f"the organisation keeps {stored} bytes of recordings; this file of {size_bytes} bytes would pass "
            f"its quota of {quota_bytes} bytes",
            f"at most {quota_bytes} bytes of recordings per organisation (delete recordings to make room)",
            "file_quota_exceeded",
            {"stored_bytes": stored, "size_bytes": size_bytes, "quota_bytes": quota_bytes},
        )


def analyse_upload(
    data: bytes, filename: str, hull, ss: float, fields: UploadFields, organisation_id: uuid.UUID
) -> Analysed:
    """The analysis, with the file's problems as 422 at `file` (nothing is stored before this returns),
    and 429 when the organisation has too many uploads waiting in this process."""
    try:
        if len(data) > MAX_FILE_BYTES:  # refused here, before a copy goes to the worker
            raise too_large(len(data))
        conditions = Conditions(hull, ss, fields.speed_kn, fields.hs_m, fields.t1_s, fields.heading_deg)
        return analyse_in_worker(data, filename, conditions, organisation_id)
    except Busy:
        raise busy(
            f"The organisation has {WAITING_PER_ORGANISATION + 1} recordings being analysed or waiting; "
            "send this one when they are done.",
            BUSY_RETRY_AFTER_S,
        ) from None
    except RecordingError as exc:
        raise Problem(
            422,
            "Unprocessable Content",
            f"The recording cannot be used: {exc.message}",
            [FieldError(exc.field, exc.message, exc.allowed, exc.code, exc.params)],
        ) from None
    except InvalidInput as exc:
        raise invalid_input_problem(exc, {"heading_deg": "heading_deg"}) from None


def _leg_row(recording_id: uuid.UUID, leg: dict[str, Any]) -> RecordingLeg:
    down, up, prediction = leg["down"], leg["up"], leg["prediction"]
    interval = down.get("max_1000_interval_g") or [None, None]
    ratio = (prediction or {}).get("measured_over_predicted") or {}
    ratio_interval = ratio.get("max_1000_interval") or [None, None]
    return RecordingLeg(
        recording_id=recording_id,
        leg_index=leg["index"],
        start_s=leg["start_s"],
        end_s=leg["end_s"],
        speed_kn=leg["speed_kn"],
        encounters=leg["encounters"],
        encounter_period_s=leg["encounter_period_s"],
        down_mean_g=down["mean_g"],
        down_significant_g=down["significant_g"],
        down_tenth_g=down["tenth_g"],
        down_max_g=down["max_g"],
        down_max_1000_g=down["max_1000_g"],
        down_max_1000_low_g=interval[0],
        down_max_1000_high_g=interval[1],
        up_significant_g=up["significant_g"],
        up_max_g=up["max_g"],
        beyond_1g_count=leg["beyond_1g"]["count"],
        beyond_1g_per_minute=leg["beyond_1g"]["per_minute"],
        lift_offs=leg["seat_impact"]["lift_offs"],
        max_impact_velocity_mps=leg["seat_impact"]["max_impact_velocity_mps"],
        predicted_down_significant_g=None if prediction is None else prediction["down"]["significant_g"],
        predicted_down_max_1000_g=None if prediction is None else prediction["down"]["max_1000_g"],
        ratio_max_1000=ratio.get("max_1000"),
        ratio_max_1000_low=ratio_interval[0],
        ratio_max_1000_high=ratio_interval[1],
        prediction_flags=json.dumps([] if prediction is None else prediction["flags"]),
    )


def create_recording(
    db: Session,
    principal: Principal,
    vessel: Vessel,
    data: bytes,
    filename: str,
    fields: UploadFields,
    quota_bytes: int,
) -> Recording:
    """Runs in a worker thread (the route is synchronous), the analysis in a worker process
    (worker.py): a 50 MB file takes seconds, and other requests are served meanwhile. `quota_bytes`:
    what the organisation's recordings may take in all (settings.recording_quota_bytes), checked before
    the analysis (two uploads at once may each pass it by one file)."""
    require_editor_of(principal, vessel)
    hull, ss, revision_number = _station(db, vessel, fields)
    _check_quota(db, vessel.organisation_id, len(data), quota_bytes)
    analysed = analyse_upload(data, filename, hull, ss, fields, vessel.organisation_id)
    results = analysed.results
    described = results["recording"]
    recording = Recording(
        vessel_id=vessel.id,
        revision_number=revision_number,
        filename=(filename or "recording")[:255],
        size_bytes=len(data),
        sha256=analysed.sha256,
        format=described["format"],
        sample_rate_hz=described["sample_rate_hz"],
        duration_s=described["duration_s"],
        seat_row=fields.seat_row,
        ss=ss,
        speed_kn=fields.speed_kn,
        hs_m=fields.hs_m,
        t1_s=fields.t1_s,
        heading_deg=fields.heading_deg,
        encounters=results["encounters"],
        beyond_1g_count=results["beyond_1g_total"],
        analysis_version=results["analysis_version"],
        results_json=json.dumps(results, ensure_ascii=False),
        created_by=principal.actor,
    )
    db.add(recording)
    db.flush()
    db.add(RecordingFile(recording_id=recording.id, compression="gzip", data=analysed.compressed))
    for leg in results["legs"]:
        db.add(_leg_row(recording.id, leg))
    audit.record(
        db,
        principal,
        "recording.create",
        "recording",
        recording.id,
        organisation_id=vessel.organisation_id,
        after={
            "filename": recording.filename,
            "sha256": recording.sha256,
            "ss": ss,
            "seat_row": fields.seat_row,
            "speed_kn": fields.speed_kn,
            "hs_m": fields.hs_m,
            "t1_s": fields.t1_s,
            "heading_deg": fields.heading_deg,
            "legs": len(results["legs"]),
        },
    )
    events.recording_added(
        db,
        organisation_id=vessel.organisation_id,
        vessel_id=vessel.id,
        recording_id=recording.id,
        sha256=recording.sha256,
    )
    db.commit()
    return recording


def require_editor_of(principal: Principal, vessel: Vessel) -> None:
    require_editor(principal, vessel)


def raw_file(db: Session, recording: Recording) -> bytes:
    stored = db.get(RecordingFile, recording.id)
    if stored is None:
        raise not_found("recording file")
    return gzip.decompress(stored.data)


def delete_recording(db: Session, principal: Principal, vessel: Vessel, recording_id: uuid.UUID) -> None:
    require_editor_of(principal, vessel)
    recording = recording_of(db, principal, vessel, recording_id)
    in_review = db.execute(
        select(func.count())
        .select_from(SubmissionRecording)
        .join(Submission, Submission.id == SubmissionRecording.submission_id)
        .where(SubmissionRecording.recording_id == recording.id, Submission.status != "withdrawn")
    ).scalar_one()
    if in_review:
        raise conflict("The recording is evidence in a submission (pending or decided) and is kept with it.")
    before = {"filename": recording.filename, "sha256": recording.sha256, "ss": recording.ss}
    db.execute(delete(SubmissionRecording).where(SubmissionRecording.recording_id == recording.id))
    db.execute(delete(RecordingLeg).where(RecordingLeg.recording_id == recording.id))
    db.execute(delete(RecordingFile).where(RecordingFile.recording_id == recording.id))
    db.delete(recording)
    audit.record(
        db,
        principal,
        "recording.delete",
        "recording",
        recording_id,
        organisation_id=vessel.organisation_id,
        before=before,
    )
    db.commit()


# --- submissions ---------------------------------------------------------------------------------


def attachable(db: Session, principal: Principal, submission_id: uuid.UUID) -> Submission:
    """The submission if this principal may change its evidence (checked before a body is read): 404 for
    another organisation's, 403 for anyone but an editor of its own."""
    submission = submission_for_principal(db, principal, submission_id)
    if (
        principal.is_inspector
        or not principal.can_edit_vessels
        or submission.organisation_id != principal.organisation_id
    ):
        raise forbidden(
            "Only an editor of the operating organisation attaches or detaches recordings of its submission."
        )
    return submission


def _under_review(submission: Submission) -> None:
    """Evidence changes while the submission is under review (once decided, it stays as it was decided on)."""
    if submission.status != "submitted":
        raise conflict(
            f"The submission is {submission.status}; recordings are attached and detached while it is under review."
        )


def attach(db: Session, principal: Principal, submission: Submission, recording_id: uuid.UUID) -> Submission:
    """Attach a recording of the vessel to a submission from `attachable`."""
    _under_review(submission)
    recording = db.get(Recording, recording_id)
    if recording is None or recording.vessel_id != submission.vessel_id:
        raise invalid("recording_id", "no such recording of this submission's vessel", "a recording of the vessel")
    if db.get(SubmissionRecording, (submission.id, recording.id)) is None:
        db.add(SubmissionRecording(submission_id=submission.id, recording_id=recording.id, attached_by=principal.actor))
        audit.record(
            db,
            principal,
            "recording.attach",
            "submission",
            submission.id,
            organisation_id=submission.organisation_id,
            after={"recording_id": str(recording.id)},
        )
        db.commit()
    return submission


def detach(db: Session, principal: Principal, submission: Submission, recording_id: uuid.UUID) -> Submission:
    """Take a recording off a submission from `attachable`."""
    _under_review(submission)
    # One statement: of two detaching at once, the second finds nothing to delete (404, one audit entry).
    removed = db.execute(
        delete(SubmissionRecording).where(
            SubmissionRecording.submission_id == submission.id, SubmissionRecording.recording_id == recording_id
        )
    )
    if removed.rowcount == 0:  # type: ignore[attr-defined]  # a DELETE's result is a CursorResult
        db.rollback()
        raise not_found("recording attached to this submission")
    audit.record(
        db,
        principal,
        "recording.detach",
        "submission",
        submission.id,
        organisation_id=submission.organisation_id,
        before={"recording_id": str(recording_id)},
    )
    db.commit()
    return submission


def submission_recordings(db: Session, principal: Principal, submission_id: uuid.UUID) -> list[Recording]:
    submission = submission_for_principal(db, principal, submission_id)
    return list(
        db.scalars(
            select(Recording)
            .join(SubmissionRecording, SubmissionRecording.recording_id == Recording.id)
            .where(SubmissionRecording.submission_id == submission.id, readable_recordings(principal))
            .order_by(SubmissionRecording.attached_at, Recording.id)
        )
    )


def evidence_summary(db: Session, principal: Principal, vessel: Vessel) -> dict[str, Any]:
    """Every visible leg of every recording, grouped by station: how the measurements stand against
    the method for this vessel."""
    rows = db.execute(
        select(Recording, RecordingLeg)
        .join(RecordingLeg, RecordingLeg.recording_id == Recording.id)
        .where(Recording.vessel_id == vessel.id, readable_recordings(principal))
        .order_by(Recording.ss.desc(), Recording.created_at, RecordingLeg.leg_index)
    ).all()
    stations: dict[float, dict[str, Any]] = {}
    recordings: set[uuid.UUID] = set()
    for recording, leg in rows:
        recordings.add(recording.id)
        group = stations.setdefault(recording.ss, {"ss": recording.ss, "seat_rows": [], "legs": []})
        if recording.seat_row and recording.seat_row not in group["seat_rows"]:
            group["seat_rows"].append(recording.seat_row)
        group["legs"].append(
            {"recording_id": recording.id, "filename": recording.filename, "hs_m": recording.hs_m, **leg_view(leg)}
        )
    out = []
    for group in stations.values():
        legs = group["legs"]
        ratios = [leg["measured_over_predicted"]["max_1000"] for leg in legs if leg["measured_over_predicted"]]
        minutes = sum(leg["end_s"] - leg["start_s"] for leg in legs) / 60.0
        beyond = sum(leg["beyond_1g"]["count"] for leg in legs)
        out.append(
            {
                **group,
                "encounters": sum(leg["encounters"] for leg in legs),
                "beyond_1g_count": beyond,
                "beyond_1g_per_minute": round(beyond / minutes, 4) if minutes > 0 else None,
                "ratio_max_1000_max": max(ratios) if ratios else None,
                "ratio_max_1000_mean": round(sum(ratios) / len(ratios), 4) if ratios else None,
                "legs_above_prediction": sum(
                    1
                    for leg in legs
                    if leg["measured_over_predicted"] and leg["measured_over_predicted"]["max_1000_interval"][0] > 1.0
                ),
            }
        )
    return {"vessel_id": vessel.id, "recordings": len(recordings), "legs": len(rows), "stations": out}
