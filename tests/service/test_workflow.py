"""The whole life of a chart: create → chart → submit → approve → verify → edit → approve again →
the first approval superseded → revoke; and what stays fixed on the way."""

from __future__ import annotations

import re

from safespeed.method import Criterion, Hull, SeatRow, build_chart

APPROVAL_NUMBER = re.compile(r"^JCI-(\d{4})-(\d{6})$")


def test_whole_workflow(factory):
    operator = factory.operator()
    reviewer = factory.reviewer()

    vessel = factory.vessel(operator)
    vessel_id = vessel["id"]
    assert vessel["status"] == "draft" and vessel["approval"] is None
    assert vessel["current_revision"]["number"] == 1

    chart = operator.get(f"/api/v1/vessels/{vessel_id}/chart")
    assert chart.status_code == 200
    assert len(chart.json()["rows"]) == 6 and len(chart.json()["digest"]) == 64

    submitted = operator.post(f"/api/v1/vessels/{vessel_id}/submissions", json={"comment": "first chart"})
    assert submitted.status_code == 201, submitted.text
    first = submitted.json()
    assert first["status"] == "submitted" and first["revision"] == 1
    assert first["chart_digest"] == chart.json()["digest"]
    assert operator.get(f"/api/v1/vessels/{vessel_id}").json()["status"] == "submitted"

    queue = reviewer.get("/api/v1/submissions", params={"status": "submitted"}).json()
    assert first["id"] in [s["id"] for s in queue["items"]]

    approved = reviewer.post(f"/api/v1/submissions/{first['id']}/approve", json={"comment": "ok"})
    assert approved.status_code == 200, approved.text
    first_number = approved.json()["approval"]["number"]
    assert APPROVAL_NUMBER.match(first_number)
    assert approved.json()["approval"]["status"] == "valid"

    public = factory.anonymous()
    verified = public.get(f"/api/v1/verify/{first_number}").json()
    assert verified["status"] == "valid"
    assert verified["vessel_name"] == "Exship One" and verified["revision"] == 1
    assert verified["chart_digest"] == first["chart_digest"]
    assert verified["approving_organisation"] == reviewer.get("/api/v1/me").json()["organisation"]["name"]

    current = operator.get(f"/api/v1/vessels/{vessel_id}")
    assert current.json()["status"] == "approved"
    edited = operator.patch(
        f"/api/v1/vessels/{vessel_id}",
        json={"particulars": {"service_speed_kn": 30.0}},
        headers={"If-Match": current.headers["ETag"]},
    )
    assert edited.status_code == 200, edited.text
    assert edited.json()["current_revision"]["number"] == 2
    assert edited.json()["current_revision"]["particulars"]["service_speed_kn"] == 30.0
    assert edited.json()["status"] == "draft"
    assert edited.json()["approval"]["number"] == first_number  # revision 1 still holds until replaced
    assert edited.headers["ETag"] != current.headers["ETag"]
    revisions = operator.get(f"/api/v1/vessels/{vessel_id}/revisions").json()
    assert [r["number"] for r in revisions["items"]] == [1, 2] and revisions["items"][0]["locked"]

    second = operator.post(f"/api/v1/vessels/{vessel_id}/submissions", json={}).json()
    assert second["revision"] == 2 and second["chart_digest"] != first["chart_digest"]
    second_number = reviewer.post(f"/api/v1/submissions/{second['id']}/approve").json()["approval"]["number"]
    year1, seq1 = APPROVAL_NUMBER.match(first_number).groups()
    year2, seq2 = APPROVAL_NUMBER.match(second_number).groups()
    assert int(seq2) == int(seq1) + 1 and year1 == year2

    old = public.get(f"/api/v1/verify/{first_number}").json()
    assert old["status"] == "superseded" and old["superseded_by"] == second_number
    assert public.get(f"/api/v1/verify/{second_number}").json()["status"] == "valid"
    assert operator.get(f"/api/v1/vessels/{vessel_id}").json()["status"] == "approved"

    revoked = reviewer.post(f"/api/v1/approvals/{second_number}/revoke", json={"reason": "wrong seat plan"})
    assert revoked.status_code == 200, revoked.text
    assert public.get(f"/api/v1/verify/{second_number}").json()["status"] == "revoked"
    after = operator.get(f"/api/v1/vessels/{vessel_id}").json()
    assert after["status"] == "revoked" and after["approval"] == {
        "number": second_number, "approved_at": after["approval"]["approved_at"], "status": "revoked", "revision": 2
    }
    assert public.get("/api/v1/verify/JCI-1999-000001").status_code == 404
    assert public.get(f"/api/v1/verify/{first_number.lower()}").json()["approval_number"] == first_number

    audit = operator.get("/api/v1/audit", params={"entity_id": vessel_id}).json()
    assert {e["action"] for e in audit["items"]} == {"vessel.create", "vessel.update"}
    review_log = reviewer.get("/api/v1/audit", params={"entity_id": second_number}).json()
    assert [e["action"] for e in review_log["items"]] == ["approval.revoke"]
    assert review_log["items"][0]["before"] == {"status": "valid"}


def test_reject_withdraw_and_resubmit(factory):
    operator = factory.operator()
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    first = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    assert operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).status_code == 409
    rejected = reviewer.post(f"/api/v1/submissions/{first['id']}/reject", json={"comment": "seat rows missing"})
    assert rejected.json()["status"] == "rejected" and rejected.json()["review_comment"] == "seat rows missing"
    assert operator.get(f"/api/v1/vessels/{vessel['id']}").json()["status"] == "rejected"
    assert reviewer.post(f"/api/v1/submissions/{first['id']}/approve").status_code == 409

    second = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    withdrawn = operator.post(f"/api/v1/submissions/{second['id']}/withdraw")
    assert withdrawn.json()["status"] == "withdrawn"
    assert operator.get(f"/api/v1/vessels/{vessel['id']}").json()["status"] == "draft"
    assert reviewer.post(f"/api/v1/submissions/{second['id']}/approve").status_code == 409


def test_approved_revision_stays_byte_identical_after_edits(factory):
    operator = factory.operator()
    reviewer = factory.reviewer()
    vessel, approved = factory.approved_vessel(operator, reviewer)
    vessel_id = vessel["id"]
    number = approved["approval"]["number"]

    def snapshot() -> tuple[bytes, bytes, bytes]:
        revision = operator.get(f"/api/v1/vessels/{vessel_id}/revisions/1")
        chart = operator.get(f"/api/v1/vessels/{vessel_id}/chart", params={"revision": 1})
        submission = operator.get(f"/api/v1/submissions/{approved['id']}")
        assert revision.status_code == chart.status_code == submission.status_code == 200
        return revision.content, chart.content, submission.json()["chart_digest"].encode()

    before = snapshot()
    etag = operator.get(f"/api/v1/vessels/{vessel_id}").headers["ETag"]
    for change in (
        {"name": "Renamed", "particulars": {"lpp_m": 21.0}},
        {"seat_rows": [{"label": "only", "seats": 2, "position": {"ref": "from_fp_m", "value": 5.0}}]},
    ):
        response = operator.patch(f"/api/v1/vessels/{vessel_id}", json=change, headers={"If-Match": etag})
        assert response.status_code == 200, response.text
        etag = response.headers["ETag"]
    assert snapshot() == before
    assert factory.anonymous().get(f"/api/v1/verify/{number}").json()["vessel_name"] == "Exship One"
    assert operator.get(f"/api/v1/vessels/{vessel_id}/revisions/3").json()["name"] == "Renamed"


def test_patch_needs_a_fresh_if_match(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}"
    etag = operator.get(url).headers["ETag"]

    missing = operator.patch(url, json={"name": "B"})
    assert missing.status_code == 428 and missing.headers["content-type"] == "application/problem+json"
    assert operator.patch(url, json={"name": "B"}, headers={"If-Match": etag}).status_code == 200
    stale = operator.patch(url, json={"name": "C"}, headers={"If-Match": etag})
    assert stale.status_code == 412 and stale.headers["content-type"] == "application/problem+json"
    current = operator.get(url)
    assert current.json()["name"] == "B" and current.json()["current_revision"]["number"] == 2


def test_seat_positions_in_metres_are_kept_and_converted(factory):
    operator = factory.operator()
    rows = [
        {"label": "fore", "seats": 4, "position": {"ref": "from_fp_m", "value": 4.0}},
        {"label": "mid", "seats": 4, "position": {"ref": "from_ap_m", "value": 12.0}},
        {"label": "aft", "seats": 4, "position": {"ref": "ss", "value": 5.0}},
    ]
    vessel = factory.vessel(operator, seat_rows=rows)
    stored = vessel["current_revision"]["seat_rows"]
    assert [r["position"] for r in stored] == [r["position"] for r in rows]
    assert [r["ss"] for r in stored] == [8.0, 6.0, 5.0]  # Lpp 20 m: 10·(20−4)/20, 10·12/20

    # A longer hull moves the rows entered in metres, not the one entered as ss.
    etag = operator.get(f"/api/v1/vessels/{vessel['id']}").headers["ETag"]
    longer = operator.patch(f"/api/v1/vessels/{vessel['id']}", json={"particulars": {"lpp_m": 25.0}}, headers={"If-Match": etag})
    assert [r["ss"] for r in longer.json()["current_revision"]["seat_rows"]] == [8.4, 4.8, 5.0]


def test_archive_instead_of_delete_once_submitted(factory):
    operator = factory.operator()
    draft = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{draft['id']}/routes", json={"name": "Hakata–Iki", "length_km": 70.0})
    assert route.status_code == 201, route.text
    assert operator.delete(f"/api/v1/vessels/{draft['id']}").status_code == 204
    assert operator.get(f"/api/v1/vessels/{draft['id']}").status_code == 404

    submitted = factory.vessel(operator)
    operator.post(f"/api/v1/vessels/{submitted['id']}/submissions", json={})
    assert operator.delete(f"/api/v1/vessels/{submitted['id']}").status_code == 204
    kept = operator.get(f"/api/v1/vessels/{submitted['id']}")
    assert kept.status_code == 200 and kept.json()["archived"] is True
    assert submitted["id"] not in [v["id"] for v in operator.get("/api/v1/vessels").json()["items"]]
    assert submitted["id"] in [v["id"] for v in operator.get("/api/v1/vessels", params={"archived": True}).json()["items"]]
    etag = kept.headers["ETag"]
    assert operator.patch(f"/api/v1/vessels/{submitted['id']}", json={"name": "x"}, headers={"If-Match": etag}).status_code == 409


def test_demo_vessel_chart_is_the_engines_chart(app, db):
    from fastapi.testclient import TestClient

    from safespeed.service_cli import DEMO_OPERATOR_EMAIL, seed_demo

    logins = seed_demo(db, app.state.settings.model_copy(update={"demo_password": "demo password for tests"}))
    seed_demo(db, app.state.settings.model_copy(update={"demo_password": "demo password for tests"}))  # idempotent
    with TestClient(app) as client:
        client.post("/api/v1/auth/login", json={"email": DEMO_OPERATOR_EMAIL, "password": logins[DEMO_OPERATOR_EMAIL]})
        vessels = client.get("/api/v1/vessels").json()
        assert vessels["total"] == 1
        chart = client.get(f"/api/v1/vessels/{vessels['items'][0]['id']}/chart").json()
        jci = client.get(f"/api/v1/vessels/{vessels['items'][0]['id']}/chart", params={"mode": "jci2014"}).json()

    seats = [SeatRow(ss, str(i + 1)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))]
    for response, mode in ((chart, "exact"), (jci, "jci2014")):
        expected = build_chart(Hull(20.0, 4.0, 12.5), seats, 34.5, mode=mode, criterion=Criterion()).as_dict()
        assert {key: response[key] for key in expected} == expected
    assert [cell["speed_kn"] for cell in jci["rows"][0]["cells"]][1] == 10.6


def test_the_current_chart_follows_an_edit(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}"
    first = operator.get(f"{url}/chart")
    assert operator.get(f"{url}/chart").content == first.content  # served again from the store/cache
    etag = operator.get(url).headers["ETag"]
    operator.patch(url, json={"particulars": {"service_speed_kn": 25.0}}, headers={"If-Match": etag})
    second = operator.get(f"{url}/chart")
    assert second.json()["service_speed_kn"] == 25.0 and second.json()["digest"] != first.json()["digest"]
    assert second.headers["ETag"] != first.headers["ETag"]
    assert operator.get(f"{url}/chart", params={"revision": 1}).content == first.content


def test_an_empty_or_same_patch_makes_no_revision_and_charts_revalidate(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}"
    etag = operator.get(url).headers["ETag"]
    for same in ({}, {"name": "Exship One", "particulars": {"lpp_m": 20.0}}):
        response = operator.patch(url, json=same, headers={"If-Match": etag})
        assert response.status_code == 200 and response.headers["ETag"] == etag
    assert operator.get(f"{url}/revisions").json()["total"] == 1

    chart = operator.get(f"{url}/chart")
    again = operator.get(f"{url}/chart", headers={"If-None-Match": chart.headers["ETag"]})
    assert again.status_code == 304 and again.content == b""
