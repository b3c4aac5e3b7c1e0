"""Events through the API, on SQLite and PostgreSQL: the outbox written with each approval step, the
feed (order, cursor, tenancy), webhook management (admins only, 403 before validation, URL checks),
and delivery to a real loopback receiver that verifies the signatures with the standardwebhooks
library, with the delivery log, "send again", disabling and re-enabling."""

from __future__ import annotations

import json
import socket
import time
import uuid

import pytest

from tests.conftest import exship1_vessel_body, service_settings
from tests.events.conftest import FAST, in_own_thread

API = "/api/v1"
SUBMISSION_KEYS = {"submission_id", "vessel_id", "revision", "chart_digest", "approval_number"}
APPROVAL_KEYS = {"approval_number", "submission_id", "vessel_id", "revision", "chart_digest", "superseded_by"}


def feed(client, **params) -> dict:
    response = client.get(f"{API}/events", params=params)
    assert response.status_code == 200, response.text
    return response.json()


def all_events(client) -> list[dict]:
    items, after = [], None
    while True:
        page = feed(client, limit=2, **({"after": after} if after else {}))
        if not page["items"]:
            return items
        items += page["items"]
        after = page["next_cursor"]


def run_passes(session_factory, settings, until, timeout_s: float = 20.0) -> None:
    """A delivery worker on the test's transaction, run until idle again and again until `until()`."""
    from safespeed.events.delivery import DeliveryWorker

    worker = DeliveryWorker(settings, session_factory)
    deadline = time.monotonic() + timeout_s
    while not until():
        assert time.monotonic() < deadline, "delivery did not reach the expected state in time"
        in_own_thread(worker.run, until_idle=True)


def test_every_step_of_a_submission_is_an_event_in_order_for_the_operator_and_the_inspectors(factory):
    operator = factory.operator("org_admin")
    reviewer = factory.reviewer()
    vessel, first = factory.approved_vessel(operator, reviewer)
    number_1 = first["approval"]["number"]
    # A new revision: submitted, withdrawn, submitted again, rejected, submitted, approved (supersedes), revoked.
    patched = operator.patch(f"{API}/vessels/{vessel['id']}", json=exship1_vessel_body(name="Exship One B"),
                             headers={"If-Match": operator.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]})
    assert patched.status_code == 200, patched.text
    s2 = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    assert operator.post(f"{API}/submissions/{s2['id']}/withdraw").status_code == 200
    s3 = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    assert reviewer.post(f"{API}/submissions/{s3['id']}/reject", json={"comment": "seat row 3 position unclear"}).status_code == 200
    s4 = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    approved = reviewer.post(f"{API}/submissions/{s4['id']}/approve", json={}).json()
    number_2 = approved["approval"]["number"]
    assert reviewer.post(f"{API}/approvals/{number_2}/revoke", json={"reason": "wrong hull"}).status_code == 200

    events = all_events(operator)
    assert [e["type"] for e in events] == [
        "submission.submitted", "submission.approved", "submission.submitted", "submission.withdrawn",
        "submission.submitted", "submission.rejected", "submission.submitted", "approval.superseded",
        "submission.approved", "approval.revoked",
    ]
    assert len({e["id"] for e in events}) == len(events)
    assert all(e["data"]["vessel_id"] == vessel["id"] for e in events)
    for e in events:
        assert set(e["data"]) == (APPROVAL_KEYS if e["type"].startswith("approval.") else SUBMISSION_KEYS), e
    assert events[1]["data"] == {"submission_id": first["id"], "vessel_id": vessel["id"], "revision": 1,
                                 "chart_digest": first["chart_digest"], "approval_number": number_1}
    assert events[7]["data"] | {} == {"approval_number": number_1, "submission_id": first["id"], "vessel_id": vessel["id"],
                                      "revision": 1, "chart_digest": first["chart_digest"], "superseded_by": number_2}
    assert events[8]["data"]["revision"] == 2 and events[8]["data"]["chart_digest"] == s4["chart_digest"]
    assert events[9]["data"]["approval_number"] == number_2
    # Ids, numbers and digests only: no names, comments, reasons or e-mail addresses.
    text = json.dumps(events, ensure_ascii=False)
    for private in ("Exship", "seat row 3", "wrong hull", "@", operator.get(f"{API}/me").json()["organisation"]["name"]):
        assert private not in text
    # The inspection body sees the same events; another operator sees none of them.
    assert [e["id"] for e in all_events(reviewer)][-len(events):] == [e["id"] for e in events]
    assert all_events(factory.operator("org_admin")) == []


def test_the_feed_cursor_pages_in_order_and_refuses_cursors_that_are_not_yours(factory):
    operator = factory.operator("org_admin")
    reviewer = factory.reviewer()
    factory.approved_vessel(operator, reviewer)
    factory.approved_vessel(operator, reviewer)
    whole = feed(operator, limit=500)["items"]
    assert len(whole) == 4
    assert all_events(operator) == whole
    # A token (a safety-management system) reads the same feed.
    token = factory.token_client(_organisation_of(factory, operator))
    assert feed(token)["items"] == whole
    last = feed(operator, after=whole[-1]["id"])
    assert last == {"items": [], "next_cursor": whole[-1]["id"]}
    other = factory.operator("org_admin")
    for cursor in (whole[0]["id"], str(uuid.uuid4())):
        refused = other.get(f"{API}/events", params={"after": cursor})
        assert refused.status_code == 422 and refused.json()["errors"][0]["field"] == "after", refused.text
    for bad in ({"limit": 0}, {"limit": 501}, {"after": "not-a-uuid"}):
        assert operator.get(f"{API}/events", params=bad).status_code == 422
    assert factory.anonymous().get(f"{API}/events").status_code == 401


def _organisation_of(factory, client):
    from safespeed.accounts.models import Organisation

    return factory.db.get(Organisation, uuid.UUID(client.get(f"{API}/me").json()["organisation"]["id"]))


def test_only_organisation_administrators_manage_webhooks_and_are_refused_before_validation(factory, receiver):
    admin = factory.operator("org_admin")
    organisation = _organisation_of(factory, admin)
    created = admin.post(f"{API}/webhooks", json={"url": receiver.url("/a"), "event_types": ["submission.approved"]})
    assert created.status_code == 201, created.text
    hook = created.json()
    assert hook["secret"].startswith("whsec_") and hook["enabled"] is True
    listed = admin.get(f"{API}/webhooks").json()
    assert listed["total"] == 1 and "secret" not in listed["items"][0]
    assert "secret" not in admin.get(f"{API}/webhooks/{hook['id']}").json()

    editor = factory.operator("editor", organisation=organisation)
    viewer = factory.operator("viewer", organisation=organisation)
    token = factory.token_client(organisation, "editor")
    invalid_body = {"url": 5, "event_types": "everything", "extra": True}
    for client in (editor, viewer, token):
        assert client.post(f"{API}/webhooks", json=invalid_body).status_code == 403
        assert client.get(f"{API}/webhooks").status_code == 403
        assert client.delete(f"{API}/webhooks/{hook['id']}").status_code == 403
        assert client.get(f"{API}/webhooks/{hook['id']}/deliveries").status_code == 403
    # Another organisation's administrator sees nothing of it.
    stranger = factory.operator("org_admin")
    assert stranger.get(f"{API}/webhooks").json()["total"] == 0
    for call in (stranger.get(f"{API}/webhooks/{hook['id']}"), stranger.delete(f"{API}/webhooks/{hook['id']}"),
                 stranger.get(f"{API}/webhooks/{hook['id']}/deliveries"), stranger.post(f"{API}/webhooks/{hook['id']}/enable")):
        assert call.status_code == 404
    assert admin.get(f"{API}/webhooks").json()["total"] == 1
    # Bad bodies from an administrator: 422 at the field, nothing stored.
    for body, field in (({"url": "ftp://example.test/x", "event_types": ["chart.reissued"]}, "url"),
                        ({"url": "https://user:pw@example.test/x", "event_types": ["chart.reissued"]}, "url"),
                        ({"url": "https://example.test/x#frag", "event_types": ["chart.reissued"]}, "url"),
                        ({"url": "https:///x", "event_types": ["chart.reissued"]}, "url"),
                        ({"url": "https://example.test/x", "event_types": []}, "event_types"),
                        ({"url": "https://example.test/x", "event_types": ["vessel.sunk"]}, "event_types.0")):
        refused = admin.post(f"{API}/webhooks", json=body)
        assert refused.status_code == 422, (body, refused.text)
        assert refused.json()["errors"][0]["field"] == field, refused.text
    assert admin.get(f"{API}/webhooks").json()["total"] == 1
    assert admin.delete(f"{API}/webhooks/{hook['id']}").status_code == 204
    assert admin.get(f"{API}/webhooks").json()["total"] == 0
    assert admin.get(f"{API}/webhooks/{hook['id']}").status_code == 404


@pytest.mark.parametrize("url", [
    "http://127.0.0.1:8000/x", "http://localhost/x", "http://api.localhost/x", "http://10.1.2.3/x", "http://192.168.0.5/x",
    "http://169.254.169.254/latest/meta-data", "http://[::1]/x", "http://[::ffff:127.0.0.1]/x", "http://100.64.0.1/x",
    "http://0.0.0.0/x", "http://224.0.0.1/x",
    # 127.0.0.1 (and 0.0.0.0) as a resolver also reads it, the machine's own name, and IPv6 forms carrying it
    "http://2130706433/x", "http://0x7f000001/x", "http://017700000001/x", "http://127.1/x", "http://0/x",
    "http://１２７．０．０．１/x", f"http://{socket.gethostname()}/x", "http://localhost./x", "http://LocalHost/x",
    "http://[::127.0.0.1]/x", "http://[64:ff9b::7f00:1]/x", "http://[2002:7f00:1::]/x",
])
def test_webhook_urls_to_private_networks_are_refused_unless_allowed(url):
    from safespeed.events.service import check_url
    from safespeed.problems import Problem

    with pytest.raises(Problem) as refused:
        check_url(url, allow_private=False)
    assert refused.value.status == 422 and refused.value.errors[0].field == "url"
    assert check_url(url, allow_private=True) == url
    assert check_url("https://sms.example.org:8443/hooks/safespeed?x=1", allow_private=False)


def test_delivery_to_a_loopback_receiver_signed_logged_sent_again_disabled_and_enabled(factory, receiver, session_factory, settings):
    admin = factory.operator("org_admin")
    hook = admin.post(f"{API}/webhooks", json={"url": receiver.url("/sms"),
                                               "event_types": ["submission.submitted", "submission.approved"]}).json()
    receiver.secrets["/sms"] = hook["secret"]
    vessel, approved = factory.approved_vessel(admin, factory.reviewer())
    run_passes(session_factory, settings, lambda: len(receiver.processed) == 2)
    assert all(valid for _path, _id, valid in receiver.requests)
    payloads = [p for _path, p in receiver.processed]
    assert [p["type"] for p in payloads] == ["submission.submitted", "submission.approved"]
    assert payloads == feed(admin)["items"]  # the feed's payloads are the webhook bodies
    log = admin.get(f"{API}/webhooks/{hook['id']}/deliveries").json()
    assert log["total"] == 2
    assert [(d["event_type"], d["status"], d["attempts"], d["last_status_code"]) for d in log["items"]] == [
        ("submission.approved", "delivered", 1, 204), ("submission.submitted", "delivered", 1, 204)]

    # Send again: the same webhook-id reaches the receiver once more, which does not process it twice.
    delivery = log["items"][0]
    again = admin.post(f"{API}/webhooks/{hook['id']}/deliveries/{delivery['id']}/retry")
    assert again.status_code == 200 and again.json()["status"] == "pending", again.text
    run_passes(session_factory, settings, lambda: len(receiver.requests) == 3)
    assert receiver.requests[-1][1] == delivery["event_id"] and len(receiver.processed) == 2
    assert admin.get(f"{API}/webhooks/{hook['id']}/deliveries").json()["items"][0]["attempts"] == 2
    stranger = factory.operator("org_admin")
    assert stranger.post(f"{API}/webhooks/{hook['id']}/deliveries/{delivery['id']}/retry").status_code == 404

    # The receiver goes down: retries with backoff, then the endpoint is disabled and the admin told.
    receiver.fail_first = 10_000
    strict = service_settings(settings.database_url, **{**FAST, "webhook_disable_after_failures": 3, "webhook_disable_after_s": 0})
    patched = admin.patch(f"{API}/vessels/{vessel['id']}", json=exship1_vessel_body(name="B"),
                          headers={"If-Match": admin.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]})
    assert patched.status_code == 200
    assert admin.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).status_code == 201

    def disabled() -> bool:
        return admin.get(f"{API}/webhooks/{hook['id']}").json()["enabled"] is False

    run_passes(session_factory, strict, disabled)
    shown = admin.get(f"{API}/webhooks/{hook['id']}").json()
    assert shown["consecutive_failures"] >= 3 and "503" in shown["disabled_reason"]
    pending = admin.get(f"{API}/webhooks/{hook['id']}/deliveries", params={"status": "pending"}).json()["items"]
    assert len(pending) == 1 and pending[0]["attempts"] == 3 and pending[0]["last_error"].startswith("HTTP 503")
    audit = admin.get(f"{API}/audit", params={"entity_id": hook["id"]}).json()["items"]
    assert [a["action"] for a in audit][:1] == ["webhook.disable"] and audit[0]["actor"] == "system"
    assert admin.post(f"{API}/webhooks/{hook['id']}/deliveries/{pending[0]['id']}/retry").status_code == 409
    # Recovered and re-enabled: the queued event goes out.
    receiver.fail_first = 0
    assert admin.post(f"{API}/webhooks/{hook['id']}/enable").json()["enabled"] is True
    run_passes(session_factory, settings, lambda: len(receiver.processed) == 3)
    assert receiver.processed[-1][1]["type"] == "submission.submitted"
    assert admin.get(f"{API}/webhooks/{hook['id']}").json()["consecutive_failures"] == 0


def test_inspection_body_webhooks_receive_submission_events_of_every_operator(factory, receiver, session_factory, settings):
    inspector = factory.organisation("inspector")
    jci_admin = factory.login(factory.user(inspector, "org_admin"))
    hook = jci_admin.post(f"{API}/webhooks", json={"url": receiver.url("/jci"), "event_types": ["submission.submitted"]}).json()
    receiver.secrets["/jci"] = hook["secret"]
    operator = factory.operator("org_admin")
    vessel = factory.vessel(operator)
    submitted = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    run_passes(session_factory, settings, lambda: len(receiver.processed) == 1)
    assert receiver.processed[0][1]["data"]["submission_id"] == submitted["id"]
    # An operator's webhook gets nothing of another operator's.
    other = factory.operator("org_admin")
    other_hook = other.post(f"{API}/webhooks", json={"url": receiver.url("/other"), "event_types": ["submission.submitted"]}).json()
    assert other.get(f"{API}/webhooks/{other_hook['id']}/deliveries").json()["total"] == 0


def test_the_events_are_typed_in_openapi(factory):
    schema = factory.anonymous().get(f"{API}/openapi.json").json()
    page = schema["components"]["schemas"]["EventPage"]
    union = page["properties"]["items"]["items"]
    assert union["discriminator"]["propertyName"] == "type"
    assert set(union["discriminator"]["mapping"]) == {
        "submission.submitted", "submission.approved", "submission.rejected", "submission.withdrawn",
        "approval.revoked", "approval.superseded", "chart.reissued", "recording.added"}
    assert "/api/v1/webhooks/{webhook_id}/deliveries/{delivery_id}/retry" in schema["paths"]


def test_reissuing_charts_for_a_new_engine_version_is_an_event_per_new_chart_for_its_operator_only(factory, db):
    from safespeed.vessels.stored_charts import reissue_charts

    operator = factory.operator("org_admin")
    vessels = [factory.vessel(operator, name=f"Ferry {i}") for i in range(2)]
    reviewer = factory.reviewer()
    before = {e["id"] for e in all_events(reviewer)}
    made = reissue_charts(db)
    assert made >= 2
    reissued = [e for e in all_events(operator) if e["type"] == "chart.reissued"]
    assert {e["data"]["vessel_id"] for e in reissued} == {v["id"] for v in vessels}
    for event in reissued:
        chart = operator.get(f"{API}/vessels/{event['data']['vessel_id']}/chart").json()
        assert event["data"] == {"vessel_id": event["data"]["vessel_id"], "revision": 1, "chart_digest": chart["digest"],
                                 "engine_version": chart["engine_version"]}
    assert reissue_charts(db) == 0
    assert len([e for e in all_events(operator) if e["type"] == "chart.reissued"]) == len(reissued)  # nothing new, no event
    # Not the inspection body's (these vessels were never submitted), nor another operator's.
    assert {e["id"] for e in all_events(reviewer)} == before
    assert all_events(factory.operator("org_admin")) == []


def test_recording_added_is_the_operators_event_only(factory, db):
    from safespeed.events.service import recording_added

    operator = factory.operator("org_admin")
    vessel = factory.vessel(operator)
    organisation = _organisation_of(factory, operator)
    recording_id = uuid.uuid4()
    event_id = recording_added(db, organisation_id=organisation.id, vessel_id=uuid.UUID(vessel["id"]),
                               recording_id=recording_id, sha256="ab" * 32)
    db.commit()
    assert feed(operator)["items"] == [{"type": "recording.added", "id": str(event_id), "at": feed(operator)["items"][0]["at"],
                                        "data": {"recording_id": str(recording_id), "vessel_id": vessel["id"], "sha256": "ab" * 32}}]
    assert str(event_id) not in {e["id"] for e in all_events(factory.reviewer())}
    with pytest.raises(ValueError):  # the data is checked against the type's model
        recording_added(db, organisation_id=organisation.id, vessel_id=uuid.UUID(vessel["id"]), recording_id=recording_id, sha256="x")


def test_send_again_during_an_attempt_is_kept_and_a_deletion_during_one_is_not_undone(factory, receiver, session_factory, settings):
    """The attempt in flight holds a lease, not a lock: "send again" and deleting the endpoint answer at
    once, and the attempt's outcome, recorded afterwards, does not overwrite what they asked for."""
    from safespeed.db import utcnow
    from safespeed.events.delivery import Outcome, claim, record_outcomes
    from safespeed.events.models import WebhookDelivery

    def lease():
        with session_factory() as worker:
            jobs = claim(worker, settings, 10)
            worker.commit()
            return jobs

    def record(job):
        with session_factory() as worker:
            record_outcomes(worker, settings, [Outcome(job, utcnow(), True, 204, None)])
            worker.commit()

    admin = factory.operator("org_admin")
    hook = admin.post(f"{API}/webhooks", json={"url": receiver.url("/sms"),
                                               "event_types": ["submission.submitted", "submission.approved"]}).json()
    factory.approved_vessel(admin, factory.reviewer())
    [job] = lease()  # the submission; its approval waits behind it (one vessel, in order)
    assert lease() == []  # leased: no one else's
    again = admin.post(f"{API}/webhooks/{hook['id']}/deliveries/{job.delivery_id}/retry")
    assert again.status_code == 200 and again.json()["status"] == "pending", again.text
    record(job)
    shown = {d["id"]: d for d in admin.get(f"{API}/webhooks/{hook['id']}/deliveries").json()["items"]}[str(job.delivery_id)]
    assert (shown["status"], shown["attempts"], shown["last_status_code"]) == ("pending", 1, 204)
    [second] = lease()  # sent again, before the approval
    assert (second.delivery_id, second.attempts) == (job.delivery_id, 1)
    assert admin.delete(f"{API}/webhooks/{hook['id']}").status_code == 204
    record(second)
    factory.db.expire_all()
    assert factory.db.get(WebhookDelivery, job.delivery_id).status == "cancelled"
