"""The recordings API on SQLite and PostgreSQL (the `factory` fixture): upload, list, one, file,
delete, attach to a submission; refusals that store nothing; tenancy and roles."""

from __future__ import annotations

import gzip
import io
import uuid
import zipfile

import pytest
from sqlalchemy import func, select

from safespeed.audit.models import AuditEntry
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


def _generic(rows: list[str], header: str = "t,az") -> bytes:
    return (header + "\n" + "\n".join(rows) + "\n").encode()


def _zip(members: dict[str, bytes]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return buffer.getvalue()


GOOD_ROWS = [f"{i / 50:.2f},{1.0 + 0.3 * (-1) ** (i // 25):.2f}" for i in range(50 * 70)]  # 70 s at 50 Hz


@pytest.mark.parametrize("data,fields,field,words,code,params", [
    (b"t,az\n0,1\n0.01,1\n0.02,1\n", {}, "file", "lasts", "file_too_short", {"duration_s": 0.02, "min_s": 60.0}),
    (b"time,pressure\n0,1013\n1,1014\n", {}, "file", "no usable acceleration columns", "file_no_axis",
     {"header": ["time", "pressure"]}),
    (b"t,az\n" + b"".join(f"{i / 10:.1f},1.0\n".encode() for i in range(1000)), {}, "file", "under 20 Hz",
     "file_rate_too_low", {"column": "t", "rate_hz": 10.0, "min_hz": 20.0}),
    (_generic(GOOD_ROWS[:40] + ["0.80,abc"] + GOOD_ROWS[41:]), {}, "file", "row 42", "file_not_a_number",
     {"file": "bad.csv", "column": "az", "row": 42, "value": "abc", "decimal_comma": False}),
    (_generic(GOOD_ROWS[:500] + [GOOD_ROWS[498]] + GOOD_ROWS[501:]), {}, "file", "does not follow",
     "file_time_not_increasing", {"column": "t", "row": 502, "value": 9.96, "previous": 9.98}),
    (_generic(GOOD_ROWS[:1000] + GOOD_ROWS[1010:]), {}, "file", "gap", "file_gap",
     {"column": "t", "row": 1002, "gap_s": 0.22, "after": 19.98, "max_gap_s": 0.1, "min_s": 60.0}),
    (_generic([f"{i / 50:.2f},{0.3 * (-1) ** (i // 25):.2f}" for i in range(50 * 70)]), {}, "file", "not about 1 G",
     "file_no_gravity", {"columns": ["az"], "gravity_g": 0.0, "min_g": 0.8, "max_g": 1.2}),
    (b"", {}, "file", "empty", "file_empty", {}),
    (_zip({"Linear Acceleration.csv": b'"Time (s)","Linear Acceleration x (m/s^2)","Linear Acceleration y (m/s^2)",'
                                      b'"Linear Acceleration z (m/s^2)"\n0,0,0,0\n0.01,0,0,0\n'}),
     {}, "file", "gravity removed", "file_linear_acceleration", {"file": "Linear Acceleration.csv"}),
    (_zip({"meta/device.csv": b"property,value\n"}), {}, "file", "no accelerometer CSV", "file_zip_no_accelerometer",
     {"files": ["meta/device.csv"]}),
    (ZIP, {"hs_m": "-1"}, "hs_m", "out of range", "out_of_range", {"gt": 0.0, "le": 20.0}),
    (ZIP, {"ss": "7"}, "seat_row", "one of the two", "exclusive", {"with": "ss"}),
    (ZIP, {"seat_row": None}, "seat_row", "one of the two", "required", {"or": "ss"}),
    (ZIP, {"seat_row": "row 99"}, "seat_row", "no seat row", "not_one_of", None),
    (ZIP, {"speed_kn": "fast"}, "speed_kn", "not a number", "invalid_type", {"type": "number"}),
])
def test_bad_uploads_are_422_naming_the_problem_and_store_nothing(factory, db, data, fields, field, words, code, params):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    before = _counts(db)
    response = _upload(operator, vessel["id"], data, "bad.csv", **fields)
    assert response.status_code == 422, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    (error,) = response.json()["errors"]
    assert error["field"] == field and words in error["message"] + response.json()["detail"]
    # the stable code and its parameters, for the app to say the same in the user's language
    assert error["code"] == code
    if params is not None:
        assert error["params"] == params
    else:
        assert "row 1" in error["params"]["allowed"]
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


def test_results_follow_their_schema_in_the_openapi_document(factory, db):
    """GET one answers RecordingResultsOut: the analysis of a real recording, as stored, validates against
    it and dumps back to the same JSON (no key the schema does not know, none it expects missing), and GET
    answers it whole."""
    import json

    from safespeed.recordings.schemas import RecordingResultsOut

    operator = factory.operator()
    vessel = factory.vessel(operator)
    with_prediction = _upload(operator, vessel["id"]).json()
    without = _upload(operator, vessel["id"], CSV, "toolbox.csv", hs_m=None, speed_kn="24").json()  # no H1/3: no prediction
    for recording in (with_prediction, without):
        body = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{recording['id']}").json()
        stored = json.loads(db.get(Recording, uuid.UUID(recording["id"])).results_json)
        assert RecordingResultsOut.model_validate(stored).model_dump(mode="json") == stored
        assert body["results"] == stored
    legs = [leg for r in (with_prediction, without) for leg in r["results"]["legs"]]
    assert {leg["prediction"] is None for leg in legs} == {True, False}
    assert {leg["prediction_missing"] for leg in legs} == {None, "no_hs"}
    assert with_prediction["results"]["recording"]["time_base"] == "experiment_time_s"
    assert without["results"]["recording"]["time_base"] == "seconds"

    schemas = operator.get("/api/v1/openapi.json").json()
    one = schemas["paths"]["/api/v1/vessels/{vessel_id}/recordings/{recording_id}"]["get"]
    assert one["responses"]["200"]["content"]["application/json"]["schema"]["$ref"].endswith("/RecordingDetailOut")
    components = schemas["components"]["schemas"]
    assert components["RecordingDetailOut"]["properties"]["results"]["$ref"].endswith("/RecordingResultsOut")
    leg = components["LegResultOut"]["properties"]
    assert {"down", "up", "beyond_1g", "prediction", "prediction_missing", "seat_impact"} <= set(leg)
    down = components["AmplitudeStatisticsOut"]["properties"]
    assert {"significant_g", "max_1000_g", "max_1000_interval_g"} <= set(down)
    assert set(components["BeyondOneGOut"]["properties"]) == {"count", "per_minute"}
    assert "measured_over_predicted" in components["PredictionOut"]["properties"]
    assert components["RecordingDescriptionOut"]["properties"]["time_base"]["enum"] == [
        "experiment_time_s", "time_of_day", "date_time", "epoch_ns", "elapsed_ms", "seconds"]
    codes = components["FieldErrorOut"]["properties"]["code"]["enum"]
    assert {"file_not_a_number", "file_gap", "file_rate_too_low", "file_too_large", "exclusive"} <= set(codes)


def test_detach_from_a_submission_under_review(factory, db):
    operator = factory.operator()
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    organisation = _org_of(db, vessel)
    recording = _upload(operator, vessel["id"]).json()
    submission = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    attach = f"/api/v1/submissions/{submission['id']}/recordings"
    detach = f"{attach}/{recording['id']}"
    assert operator.post(attach, json={"recording_id": recording["id"]}).status_code == 201
    links = lambda: db.scalar(select(func.count()).select_from(SubmissionRecording))  # noqa: E731
    # Only an editor of the submitting organisation: a viewer of it, the reviewer, another operator are refused.
    viewer = factory.operator(role="viewer", organisation=organisation)
    assert viewer.delete(detach).status_code == 403
    assert reviewer.delete(detach).status_code == 403
    assert factory.operator().delete(detach).status_code == 404
    assert factory.token_client(organisation, "viewer").delete(detach).status_code == 403
    assert links() == 1
    response = operator.delete(detach)
    assert response.status_code == 200, response.text
    assert response.json() == []
    assert links() == 0 and reviewer.get(attach).json() == []
    # the recording stays with the vessel, no longer visible to the inspection body
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{recording['id']}").json()["submission_ids"] == []
    assert reviewer.get(f"/api/v1/vessels/{vessel['id']}/recordings/{recording['id']}").status_code == 404
    audit = operator.get("/api/v1/audit", params={"entity_id": submission["id"]}).json()["items"]
    detached = [e for e in audit if e["action"] == "recording.detach"]
    assert len(detached) == 1 and detached[0]["before"] == {"recording_id": recording["id"]}
    assert operator.delete(detach).status_code == 404  # not attached any more
    # decided: the evidence stays as it was decided on (the rule attach keeps)
    assert operator.post(attach, json={"recording_id": recording["id"]}).status_code == 201
    assert reviewer.post(f"/api/v1/submissions/{submission['id']}/approve", json={}).status_code == 200
    assert operator.delete(detach).status_code == 409
    assert links() == 1


def test_every_refusal_code_has_a_message_in_the_app():
    """The app says each file_… code (and exclusive) in Japanese and English (frontend/src/i18n_recordings.ts;
    its completeness test checks both languages and their placeholders)."""
    import re
    from pathlib import Path

    from safespeed.analysis import RECORDING_ERROR_CODES

    text = (Path(__file__).resolve().parents[2] / "frontend" / "src" / "i18n_recordings.ts").read_text()
    keys = set(re.findall(r"^  (code_\w+): \{", text, re.MULTILINE))
    assert {f"code_{code}" for code in (*RECORDING_ERROR_CODES, "exclusive")} <= keys


def test_two_detaching_at_once_detach_once(empty_database_url):
    """Real concurrent clients on a database of their own (5 rounds of 2 clients, joined within 60 s): one
    detaches (200), the other finds nothing left to detach (404); one audit entry per round."""
    import threading

    from fastapi.testclient import TestClient

    from safespeed.accounts.service import create_organisation, create_token
    from safespeed.app import create_app
    from safespeed.db import migrate
    from tests.conftest import exship1_vessel_body, service_settings

    settings = service_settings(empty_database_url)
    migrate(settings)
    app = create_app(settings)
    with app.state.session_factory() as session:
        org = create_organisation(session, "Detaching Ferry", "operator")
        secrets = [create_token(session, None, org, f"editor {i}", "editor")[1] for i in range(2)]
        session.commit()
    headers = [{"Authorization": f"Bearer {secret}"} for secret in secrets]
    rounds = 5
    with TestClient(app) as setup:
        vessel = setup.post("/api/v1/vessels", json=exship1_vessel_body(), headers=headers[0]).json()
        recording = setup.post(f"/api/v1/vessels/{vessel['id']}/recordings", headers=headers[0],
                               files={"file": ("crossing.zip", ZIP, "application/zip")},
                               data={"seat_row": "row 1", "hs_m": "1.0"}).json()
        submission = setup.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}, headers=headers[0])
        assert submission.status_code == 201, submission.text
        attach = f"/api/v1/submissions/{submission.json()['id']}/recordings"
        for _ in range(rounds):
            assert setup.post(attach, json={"recording_id": recording["id"]}, headers=headers[0]).status_code == 201
            barrier = threading.Barrier(2, timeout=30)
            statuses: list[int] = []

            def detach(auth: dict[str, str]) -> None:
                with TestClient(app) as client:
                    barrier.wait()
                    statuses.append(client.delete(f"{attach}/{recording['id']}", headers=auth).status_code)

            threads = [threading.Thread(target=detach, args=(auth,)) for auth in headers]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join(timeout=60)
            assert sorted(statuses) == [200, 404], statuses
    with app.state.session_factory() as session:
        assert session.scalar(select(func.count()).select_from(AuditEntry).where(AuditEntry.action == "recording.detach")) == rounds
    app.state.engine.dispose()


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


def test_evidence_with_formulas_is_served_byte_identical_but_never_as_a_spreadsheet(factory):
    """A cell like =HYPERLINK(...) in an unused column is kept (the evidence is the upload, byte for byte)
    but the download's name does not open in a spreadsheet by default, and the hash comes with it."""
    import base64
    import hashlib

    operator = factory.operator()
    vessel = factory.vessel(operator)
    lines = CSV.decode().splitlines()
    lines[0] += ",note"
    lines[1:] = [line + ',"=HYPERLINK(""http://127.0.0.1/x"",""open"")"' for line in lines[1:]]
    data = ("\n".join(lines) + "\n").encode()
    made = _upload(operator, vessel["id"], data=data, name="evidence.csv")
    assert made.status_code == 201, made.text
    raw = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{made.json()['id']}/file")
    assert raw.status_code == 200 and raw.content == data
    assert raw.headers["content-type"] == "application/octet-stream"
    assert raw.headers["content-disposition"] == 'attachment; filename="evidence.csv.evidence"'
    digest = hashlib.sha256(data).digest()
    assert raw.headers["repr-digest"] == f"sha-256=:{base64.b64encode(digest).decode()}:"
    assert made.json()["sha256"] == digest.hex()
    zipped = operator.get(f"/api/v1/vessels/{vessel['id']}/recordings/{_upload(operator, vessel['id']).json()['id']}/file")
    assert zipped.headers["content-disposition"] == 'attachment; filename="crossing.zip"'
