"""Archiving a vessel withdraws its open submission, and an archived vessel's submission is never
approved or rejected, also when the archive and the decision race on PostgreSQL."""

from __future__ import annotations

import json
import threading
import uuid

from fastapi.testclient import TestClient
from sqlalchemy import select

from safespeed.accounts.service import create_organisation, create_token
from safespeed.app import create_app
from safespeed.audit.models import AuditEntry
from safespeed.vessels.models import Approval, Submission
from safespeed.db import migrate
from tests.conftest import exship1_vessel_body, private_postgres_database, service_settings

API = "/api/v1"
ROUNDS = 6


def test_archiving_withdraws_the_open_submission_and_nothing_is_decided_after(factory, db):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel = factory.vessel(operator)
    submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    assert operator.delete(f"{API}/vessels/{vessel['id']}").status_code == 204
    assert reviewer.get(f"{API}/submissions/{submission['id']}").json()["status"] == "withdrawn"
    for decision, body in (("approve", {}), ("reject", {"comment": "late"})):
        refused = reviewer.post(f"{API}/submissions/{submission['id']}/{decision}", json=body)
        assert refused.status_code == 409 and refused.headers["content-type"] == "application/problem+json"
    assert db.scalar(select(Approval).where(Approval.submission_id == uuid.UUID(submission["id"]))) is None
    reasons = [json.loads(e.after_json) for e in db.scalars(select(AuditEntry).where(AuditEntry.action == "submission.withdraw"))]
    assert {"status": "withdrawn", "reason": "vessel archived"} in reasons


def test_an_archived_vessel_whose_submission_stayed_open_is_not_approved(factory, db):
    """Data from before archiving withdrew submissions: the archive flag alone refuses the decision."""
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, _ = factory.approved_vessel(operator, reviewer)
    operator.patch(f"{API}/vessels/{vessel['id']}", json={"name": "Renamed"},
                   headers={"If-Match": operator.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]})
    submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    from safespeed.vessels.models import Vessel

    db.get(Vessel, uuid.UUID(vessel["id"])).archived = True
    db.commit()
    refused = reviewer.post(f"{API}/submissions/{submission['id']}/approve", json={})
    assert refused.status_code == 409 and "archived" in refused.json()["detail"]


def test_archive_and_approve_racing_on_postgres_never_approve_an_archived_vessel():
    with private_postgres_database() as url:
        settings = service_settings(url)
        migrate(settings)
        app = create_app(settings)
        try:
            with app.state.session_factory() as db:
                operator_org = create_organisation(db, "Racing Ferry", "operator")
                inspector_org = create_organisation(db, "Racing JCI", "inspector")
                _, editor = create_token(db, None, operator_org, "editor", "editor")
                db.commit()
            reviewer = factory_reviewer(app, inspector_org)
            outcomes = []
            with TestClient(app) as setup:
                editor_headers = {"Authorization": f"Bearer {editor}"}
                for _ in range(ROUNDS):
                    vessel = setup.post(f"{API}/vessels", json=exship1_vessel_body(), headers=editor_headers).json()
                    submission = setup.post(f"{API}/vessels/{vessel['id']}/submissions", json={}, headers=editor_headers).json()
                    barrier = threading.Barrier(2, timeout=30)
                    statuses: dict[str, int] = {}

                    def archive() -> None:
                        with TestClient(app) as client:
                            barrier.wait()
                            statuses["archive"] = client.delete(f"{API}/vessels/{vessel['id']}", headers=editor_headers).status_code

                    def approve() -> None:
                        with TestClient(app, cookies=reviewer.cookies, headers=reviewer.headers) as client:
                            barrier.wait()
                            statuses["approve"] = client.post(f"{API}/submissions/{submission['id']}/approve", json={}).status_code

                    threads = [threading.Thread(target=archive), threading.Thread(target=approve)]
                    for thread in threads:
                        thread.start()
                    for thread in threads:
                        thread.join(timeout=60)
                    assert statuses["archive"] == 204 and statuses["approve"] in (200, 409), statuses
                    with app.state.session_factory() as db:
                        final = db.get(Submission, uuid.UUID(submission["id"]))
                        approval = db.scalar(select(Approval).where(Approval.submission_id == final.id))
                        # Approved first (then archived, records kept), or withdrawn by the archive: never both.
                        assert (final.status, approval is not None) in (("approved", True), ("withdrawn", False)), final.status
                        assert (statuses["approve"] == 200) == (final.status == "approved")
                    outcomes.append(final.status)
            reviewer.close()
        finally:
            app.state.engine.dispose()


def factory_reviewer(app, inspector_org) -> TestClient:
    from safespeed.accounts.service import create_user
    from tests.conftest import TEST_PASSWORD

    with app.state.session_factory() as db:
        create_user(db, db.merge(inspector_org), "racing-reviewer@jci.example", "reviewer", TEST_PASSWORD)
        db.commit()
    client = TestClient(app)
    login = client.post(f"{API}/auth/login", json={"email": "racing-reviewer@jci.example", "password": TEST_PASSWORD})
    assert login.status_code == 200, login.text
    client.headers["X-CSRF-Token"] = login.json()["csrf_token"]
    return client
