"""The recordings API on SQLite and PostgreSQL (the `factory` fixture): upload, list, one, file,
delete, attach to a submission; refusals that store nothing; tenancy and roles."""

from __future__ import annotations

import gzip
import uuid

import pytest
from sqlalchemy import func, select

from safespeed.approvals.audit import AuditEntry
from safespeed.method import Hull, vertical_acceleration
from safespeed.recordings.models import Recording, RecordingFile, RecordingLeg, SubmissionRecording

from . import synth

CROSSING = synth.crossing(100, 480, tilt_deg=60, seed=31, speed_steps=((240.0, 20.0), (480.0, 28.0)))
ZIP = synth.phyphox_zip(CROSSING, locale="de")
PLAIN = synth.crossing(100, 180, seed=32)
CSV = synth.physics_toolbox_csv(PLAIN)


def _upload(client, vessel_id, data=ZIP, name="crossing.zip", **fields):
    form = {"seat_row": "row 1", "hs_m": "1.0", **fields}
    form = {k: v for k, v in form.items() if v is not None}
    return client.post(f"/api/v1/vessels/{vessel_id}/recordings", files={"file": (name, data, "application/octet-stream")},
                       data=form)


def _counts(db) -> tuple[int, ...]:
    return tuple(db.scalar(select(func.count()).select_from(model)) for model in (Recording, RecordingFile, RecordingLeg, AuditEntry))


def test_upload_analyses_stores_and_answers_the_results(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = _upload(operator, vessel["id"])
    assert response.status_code == 201, response.text
    body = response.json()
    assert body["format"] == "phyphox-zip" and body["seat_row"] == "row 1" and body["ss"] == 7.6
    assert body["sample_rate_hz"] == pytest.approx(100, rel=1e-3)
    assert [round(leg["speed_kn"]) for leg in body["legs"]] == [20, 28]
    results = body["results"]
    assert results["recording"]["accel_unit"] == "m/s^2" and results["recording"]["time_base"]
    for leg, stored in zip(results["legs"], body["legs"]):
        accel = vertical_acceleration(Hull(20.0, 4.0, 12.5), 7.6, leg["speed_kn"], 1.0)
        assert leg["prediction"]["down"]["max_1000_g"] == pytest.approx(float(accel.down.max_1000_g), rel=1e-4)
        assert stored["down"]["significant_g"] == leg["down"]["significant_g"]
        assert stored["down"]["max_1000_interval_g"] == leg["down"]["max_1000_interval_g"]
        assert stored["beyond_1g"] == leg["beyond_1g"]
        assert stored["measured_over_predicted"]["max_1000"] == leg["prediction"]["measured_over_predicted"]["max_1000"]
        assert leg["verdict"].startswith("1/1000 downward measured")
    listed = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings").json()
    assert listed["total"] == 1 and listed["items"][0]["id"] == body["id"] and "results" not in listed["items"][0]
    one = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{body['id']}").json()
    assert one["results"]["legs"] == results["legs"]
    raw = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{body['id']}/file")
    assert raw.status_code == 200 and raw.content == ZIP
    stored = db.scalar(select(RecordingFile))
    assert stored.compression == "gzip" and gzip.decompress(stored.data) == ZIP
    audit = operator.get("/api/v1/audit", params={"entity_id": body["id"]}).json()
    assert [e["action"] for e in audit["items"]] == ["recording.create"]
    # The upload's event, in the operator's feed (issue 16's recording.added), naming ids and the digest only.
    events = [e for e in operator.get("/api/v1/events").json()["items"] if e["type"] == "recording.added"]
    assert [e["data"] for e in events] == [{"recording_id": body["id"], "vessel_id": vessel["id"], "sha256": body["sha256"]}]


def test_station_given_as_ss_and_speed_when_the_file_has_none(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = _upload(operator, vessel["id"], CSV, "toolbox.csv", seat_row=None, ss="6.0", speed_kn="25", t1_s="4.2",
                       heading_deg="170")
    assert response.status_code == 201, response.text
    (leg,) = response.json()["results"]["legs"]
    assert leg["speed_source"] == "given" and leg["speed_kn"] == 25.0
    accel = vertical_acceleration(Hull(20.0, 4.0, 12.5), 6.0, 25.0, 1.0, 4.2)
    assert leg["prediction"]["down"]["significant_g"] == pytest.approx(float(accel.down.significant_g), rel=1e-4)


@pytest.mark.parametrize("data,fields,field,words", [
    (b"t,az\n0,1\n0.01,1\n0.02,1\n", {}, "file", "lasts"),
    (b"time,pressure\n0,1013\n1,1014\n", {}, "file", "no usable acceleration columns"),
    (b"t,az\n" + b"".join(f"{i / 10:.1f},1.0\n".encode() for i in range(1000)), {}, "file", "under 20 Hz"),
    (ZIP, {"hs_m": "-1"}, "hs_m", "out of range"),
    (ZIP, {"ss": "7"}, "seat_row", "one of the two"),
    (ZIP, {"seat_row": "row 99"}, "seat_row", "no seat row"),
    (ZIP, {"speed_kn": "fast"}, "speed_kn", "not a number"),
])
def test_bad_uploads_are_422_naming_the_problem_and_store_nothing(factory, db, data, fields, field, words):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    before = _counts(db)
    response = _upload(operator, vessel["id"], data, "bad.csv", **fields)
    assert response.status_code == 422, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    (error,) = response.json()["errors"]
    assert error["field"] == field and words in error["message"] + response.json()["detail"]
    assert _counts(db) == before
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/recordings").json()["total"] == 0


def test_missing_file_is_422(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.post(f"/api/v1/vessels/{vessel['id']}/recordings", data={"seat_row": "row 1"})
    assert response.status_code == 422 and response.json()["errors"][0]["field"] == "file"


def test_tenancy_and_roles(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    recording = _upload(operator, vessel["id"]).json()
    base = f"/api/v1/vessels/{vessel['id']}/recordings"
    stranger = factory.operator()
    assert stranger.get(base).status_code == 404
    assert stranger.get(f"{base}/{recording['id']}").status_code == 404
    assert _upload(stranger, vessel["id"]).status_code == 404
    assert stranger.delete(f"{base}/{recording['id']}").status_code == 404
    viewer = factory.operator(role="viewer", organisation=_org_of(db, vessel))
    assert viewer.get(base).json()["total"] == 1
    before = _counts(db)
    # authorisation before validation: a viewer's bad upload is 403, not 422
    assert _upload(viewer, vessel["id"], b"junk", hs_m="-5").status_code == 403
    assert viewer.delete(f"{base}/{recording['id']}").status_code == 403
    assert _counts(db) == before
    token = factory.token_client(_org_of(db, vessel), "viewer")
    assert token.get(f"{base}/{recording['id']}").status_code == 200


def _org_of(db, vessel):
    from safespeed.accounts.models import Organisation
    from safespeed.vessels.models import Vessel

    return db.get(Organisation, db.get(Vessel, uuid.UUID(vessel["id"])).organisation_id)


def test_attached_to_a_submission_the_reviewer_sees_it_and_it_cannot_be_deleted(factory, db):
    operator = factory.operator()
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    base = f"/api/v1/vessels/{vessel['id']}/recordings"
    kept = _upload(operator, vessel["id"]).json()
    spare = _upload(operator, vessel["id"], CSV, "toolbox.csv", speed_kn="24").json()
    submission = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    # before attaching, the inspection body sees none of the operator's recordings
    assert reviewer.get(base).json()["total"] == 0
    assert reviewer.get(f"{base}/{kept['id']}").status_code == 404
    assert reviewer.post(f"/api/v1/submissions/{submission['id']}/recordings", json={"recording_id": kept["id"]}).status_code == 403
    attached = operator.post(f"/api/v1/submissions/{submission['id']}/recordings", json={"recording_id": kept["id"]})
    assert attached.status_code == 201, attached.text
    assert [r["id"] for r in attached.json()] == [kept["id"]]
    seen = reviewer.get(f"/api/v1/submissions/{submission['id']}/recordings").json()
    assert [r["id"] for r in seen] == [kept["id"]] and seen[0]["submission_ids"] == [submission["id"]]
    assert reviewer.get(base).json()["total"] == 1
    assert reviewer.get(f"{base}/{kept['id']}").json()["results"]["legs"]
    assert reviewer.delete(f"{base}/{kept['id']}").status_code == 403
    assert operator.delete(f"{base}/{kept['id']}").status_code == 409
    assert operator.delete(f"{base}/{spare['id']}").status_code == 204
    assert operator.get(f"{base}/{spare['id']}").status_code == 404
    assert db.scalar(select(func.count()).select_from(RecordingLeg).where(RecordingLeg.recording_id == uuid.UUID(spare["id"]))) == 0
    # another vessel's recording cannot be attached
    other = factory.vessel(operator)
    foreign = _upload(operator, other["id"], CSV, "toolbox.csv", speed_kn="24").json()
    refused = operator.post(f"/api/v1/submissions/{submission['id']}/recordings", json={"recording_id": foreign["id"]})
    assert refused.status_code == 422 and refused.json()["errors"][0]["field"] == "recording_id"
    # decided: no more attachments, and the evidence stays
    assert reviewer.post(f"/api/v1/submissions/{submission['id']}/approve", json={}).status_code == 200
    late = operator.post(f"/api/v1/submissions/{submission['id']}/recordings", json={"recording_id": foreign["id"]})
    assert late.status_code == 409
    assert db.scalar(select(func.count()).select_from(SubmissionRecording)) == 1


def test_evidence_summary_per_station(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    first = _upload(operator, vessel["id"]).json()
    _upload(operator, vessel["id"], CSV, "toolbox.csv", seat_row="row 6", speed_kn="24")
    summary = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/summary").json()
    assert summary["recordings"] == 2 and summary["legs"] == 3
    front, back = summary["stations"]
    assert front["ss"] == 7.6 and front["seat_rows"] == ["row 1"] and back["ss"] == 5.6
    assert front["encounters"] == sum(leg["encounters"] for leg in first["legs"])
    assert front["beyond_1g_count"] == sum(leg["beyond_1g"]["count"] for leg in first["legs"])
    ratios = [leg["measured_over_predicted"]["max_1000"] for leg in first["legs"]]
    assert front["ratio_max_1000_max"] == max(ratios)
    assert back["ratio_max_1000_max"] is not None


def test_evidence_of_a_withdrawn_submission_is_no_longer_the_reviewers(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, _ = factory.approved_vessel(operator, reviewer)  # stays visible to the reviewer through revision 1
    vid = vessel["id"]
    etag = operator.get(f"/api/v1/vessels/{vid}").headers["ETag"]
    assert operator.patch(f"/api/v1/vessels/{vid}", json={"name": "Exship Two"}, headers={"If-Match": etag}).status_code == 200
    recording = _upload(operator, vid, CSV, "toolbox.csv", speed_kn="24").json()
    submission = operator.post(f"/api/v1/vessels/{vid}/submissions", json={}).json()
    assert operator.post(f"/api/v1/submissions/{submission['id']}/recordings", json={"recording_id": recording["id"]}).status_code == 201
    base = f"/api/v1/vessels/{vid}/recordings"
    assert reviewer.get(base).json()["total"] == 1
    assert operator.post(f"/api/v1/submissions/{submission['id']}/withdraw", json={}).status_code == 200
    assert reviewer.get(base).json()["total"] == 0
    assert reviewer.get(f"{base}/{recording['id']}").status_code == 404
    assert reviewer.get(f"{base}/{recording['id']}/file").status_code == 404
    assert reviewer.get(f"{base}/summary").json()["recordings"] == 0
    assert reviewer.get(f"/api/v1/submissions/{submission['id']}/recordings").json() == []
    assert operator.get(base).json()["total"] == 1


def test_another_organisation_attaching_gets_404_whatever_the_body(factory):
    """Tenancy before validation: the submission is looked up for the caller before its body is read."""
    operator, stranger = factory.operator(), factory.operator("editor")
    vessel = factory.vessel(operator)
    recording = _upload(operator, vessel["id"], CSV, "toolbox.csv", speed_kn="24").json()
    submission = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    url = f"/api/v1/submissions/{submission['id']}/recordings"
    for body in ({}, {"recording_id": "not a uuid"}, {"recording_id": recording["id"]}):
        response = stranger.post(url, json=body)
        assert response.status_code == 404, (body, response.status_code, response.text)
    assert operator.get(url).json() == []
