"""The rest of account life (issue 13 item 9) on SQLite and PostgreSQL: the start-up session check,
changing one's own password, an administrator changing roles and (de)activating users, the
organisation's time zone, the queue filtered by organisation, the audit log filtered and paged."""

from __future__ import annotations

from tests.conftest import TEST_PASSWORD, exship1_vessel_body


def test_session_check_answers_200_logged_out_and_names_the_user_logged_in(factory):
    anonymous = factory.anonymous()
    r = anonymous.get("/api/v1/auth/session")
    assert r.status_code == 200 and r.json() == {"user": None}
    admin = factory.operator()
    me = admin.get("/api/v1/auth/session").json()["user"]
    assert me["role"] == "org_admin" and me["csrf_token"]
    assert me["organisation"]["time_zone"] == "Asia/Tokyo"


def test_change_own_password_ends_other_sessions_and_keeps_this_one(factory):
    account = factory.user(factory.organisation(), "editor")
    here, elsewhere = factory.login(account), factory.login(account)
    wrong = here.post("/api/v1/me/password", json={"current_password": "not it at all", "new_password": "a-new-password-1"})
    assert wrong.status_code == 422 and wrong.json()["errors"][0]["field"] == "current_password"
    short = here.post("/api/v1/me/password", json={"current_password": TEST_PASSWORD, "new_password": "short"})
    assert short.status_code == 422
    ok = here.post("/api/v1/me/password", json={"current_password": TEST_PASSWORD, "new_password": "a-new-password-1"})
    assert ok.status_code == 204, ok.text
    assert here.get("/api/v1/me").status_code == 200
    assert elsewhere.get("/api/v1/me").status_code == 401
    client = factory.anonymous()
    assert client.post("/api/v1/auth/login", json={"email": account.email, "password": TEST_PASSWORD}).status_code == 401
    assert client.post("/api/v1/auth/login", json={"email": account.email, "password": "a-new-password-1"}).status_code == 200


def test_wrong_current_passwords_are_limited_like_failed_logins(factory, settings):
    """A stolen session must not make the password change an unlimited oracle: wrong current passwords
    count with failed logins for the e-mail, and past the limit even the right one is refused (429)."""
    account = factory.user(factory.organisation(), "editor")
    session = factory.login(account)
    guesses = [
        session.post("/api/v1/me/password", json={"current_password": f"guess-{i}-wrong", "new_password": "a-new-password-1"})
        for i in range(settings.login_max_failures_per_email)
    ]
    assert [g.status_code for g in guesses] == [422] * settings.login_max_failures_per_email
    right = session.post("/api/v1/me/password", json={"current_password": TEST_PASSWORD, "new_password": "a-new-password-1"})
    assert right.status_code == 429 and int(right.headers["Retry-After"]) > 0
    assert right.headers["content-type"] == "application/problem+json"
    login = factory.anonymous().post("/api/v1/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
    assert login.status_code == 429


def test_admin_changes_a_role_and_deactivates_and_reactivates(factory):
    org = factory.organisation()
    admin = factory.operator("org_admin", organisation=org)
    viewer_account = factory.user(org, "viewer")
    viewer = factory.login(viewer_account)
    users = {u["email"]: u for u in admin.get("/api/v1/users").json()["items"]}
    uid = users[viewer_account.email]["id"]
    assert viewer.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 403

    r = admin.patch(f"/api/v1/users/{uid}", json={"role": "editor"})
    assert r.status_code == 200 and r.json()["role"] == "editor"
    assert viewer.get("/api/v1/me").json()["role"] == "editor"  # at once, same session
    assert viewer.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 201
    assert admin.patch(f"/api/v1/users/{uid}", json={"role": "reviewer"}).status_code == 422  # not in an operator
    assert admin.patch(f"/api/v1/users/{uid}", json={"role": "system_admin"}).status_code in (403, 422)

    assert admin.patch(f"/api/v1/users/{uid}", json={"active": False}).json()["active"] is False
    assert viewer.get("/api/v1/me").status_code == 401
    assert admin.patch(f"/api/v1/users/{uid}", json={"active": True}).json()["active"] is True
    viewer = factory.login(viewer_account)  # deactivation ended the old session; a new login works again
    assert admin.patch(f"/api/v1/users/{uid}", json={"role": "viewer"}).status_code == 200
    me_id = admin.get("/api/v1/me").json()["id"]
    assert admin.patch(f"/api/v1/users/{me_id}", json={"role": "viewer"}).status_code == 409
    # Only administrators, and only in their own organisation.
    assert viewer.patch(f"/api/v1/users/{me_id}", json={"role": "viewer"}).status_code in (403, 404)
    other = factory.operator()
    assert other.patch(f"/api/v1/users/{uid}", json={"role": "viewer"}).status_code == 404
    actions = [e["action"] for e in admin.get("/api/v1/audit", params={"entity_id": uid}).json()["items"]]
    assert {"user.role", "user.deactivate", "user.activate"} <= set(actions)


def test_organisation_time_zone_is_set_by_its_admin_and_validated(factory):
    org = factory.organisation()
    admin = factory.operator("org_admin", organisation=org)
    editor = factory.operator("editor", organisation=org)
    assert editor.patch("/api/v1/organisation", json={"time_zone": "UTC"}).status_code == 403
    bad = admin.patch("/api/v1/organisation", json={"time_zone": "Mars/Olympus"})
    assert bad.status_code == 422 and bad.json()["errors"][0]["field"] == "time_zone"
    assert admin.patch("/api/v1/organisation", json={"time_zone": "Pacific/Guam"}).json()["time_zone"] == "Pacific/Guam"
    assert editor.get("/api/v1/me").json()["organisation"]["time_zone"] == "Pacific/Guam"


def test_reviewer_filters_the_queue_by_organisation_and_pages_the_audit_log(factory):
    reviewer = factory.reviewer()
    a, b = factory.operator(), factory.operator()
    va, vb = factory.vessel(a), factory.vessel(b, name="Other Maru")
    for client, v in ((a, va), (b, vb)):
        assert client.post(f"/api/v1/vessels/{v['id']}/submissions", json={}).status_code == 201
    org_a = a.get("/api/v1/me").json()["organisation"]["id"]
    only_a = reviewer.get("/api/v1/submissions", params={"organisation_id": org_a}).json()
    assert only_a["total"] == 1 and only_a["items"][0]["vessel_id"] == va["id"]

    page1 = reviewer.get("/api/v1/audit", params={"action": "submission.", "limit": 1}).json()
    page2 = reviewer.get("/api/v1/audit", params={"action": "submission.", "limit": 1, "offset": 1}).json()
    assert page1["total"] >= 2 and page1["items"][0]["id"] != page2["items"][0]["id"]
    assert all(e["action"].startswith("submission.") for e in page1["items"] + page2["items"])
    by_type = reviewer.get("/api/v1/audit", params={"entity_type": "submission"}).json()
    assert by_type["items"] and all(e["entity_type"] == "submission" for e in by_type["items"])


def test_revision_list_carries_the_inputs_on_request(factory):
    """The vessel page's history in one request, whatever the number of revisions (issue 13 item 10)."""
    admin = factory.operator()
    vessel = factory.vessel(admin)
    url = f"/api/v1/vessels/{vessel['id']}"
    etag = admin.get(url).headers["ETag"]
    body = {"particulars": {**vessel["current_revision"]["particulars"], "service_speed_kn": 30}}
    assert admin.patch(url, json=body, headers={"If-Match": etag}).status_code == 200
    plain = admin.get(f"{url}/revisions").json()["items"]
    assert all(r["seat_rows"] is None for r in plain)
    full = admin.get(f"{url}/revisions", params={"include": "inputs"}).json()["items"]
    by_number = {r["number"]: r for r in full}
    assert by_number[2]["particulars"]["service_speed_kn"] == 30 and by_number[1]["particulars"]["service_speed_kn"] == 34.5
    assert by_number[2]["seat_rows"] == admin.get(f"{url}/revisions/2").json()["seat_rows"]
    assert admin.get(f"{url}/revisions", params={"include": "everything"}).status_code == 422


def test_validation_notes_and_errata_come_in_japanese_too(factory):
    """Issue 13 item 6: the public /validation page has no English inside its Japanese view."""
    import re

    report = factory.anonymous().get("/api/v1/validation").json()
    cjk = re.compile(r"[ぁ-んァ-ン一-龥]")
    notes = [c for c in report["cases"] if c["note"]]
    assert notes and all(cjk.search(c["note_ja"]) for c in notes), [c["note"] for c in notes if not cjk.search(c["note_ja"])]
    assert all(cjk.search(e["where_ja"]) and cjk.search(e["used_ja"]) for e in report["errata"]), \
        [e["where"] for e in report["errata"] if not cjk.search(e["used_ja"])]


def test_deactivating_an_admin_revokes_the_tokens_they_made_audited(factory):
    """They have seen those tokens' secrets: a deactivation ends them with the sessions, for good, and the
    audit log says why. Other admins' tokens keep working."""
    org = factory.organisation()
    admin = factory.operator("org_admin", organisation=org)
    leaver_account = factory.user(org, "org_admin")
    leaver = factory.login(leaver_account)
    made = leaver.post("/api/v1/tokens", json={"name": "sms", "role": "editor"})
    assert made.status_code == 201, made.text
    kept = admin.post("/api/v1/tokens", json={"name": "kept", "role": "editor"}).json()["token"]
    leavers_token, others_token = factory.anonymous(), factory.anonymous()
    leavers_token.headers["Authorization"] = f"Bearer {made.json()['token']}"
    others_token.headers["Authorization"] = f"Bearer {kept}"
    assert leavers_token.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 201

    uid = next(u["id"] for u in admin.get("/api/v1/users").json()["items"] if u["email"] == leaver_account.email)
    assert admin.patch(f"/api/v1/users/{uid}", json={"active": False}).status_code == 200
    assert leavers_token.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 401
    second = factory.user(org, "org_admin")
    seconds_token = factory.anonymous()
    seconds_token.headers["Authorization"] = "Bearer " + factory.login(second).post(
        "/api/v1/tokens", json={"name": "sms 2", "role": "editor"}
    ).json()["token"]
    second_id = next(u["id"] for u in admin.get("/api/v1/users").json()["items"] if u["email"] == second.email)
    assert admin.delete(f"/api/v1/users/{second_id}").status_code == 204  # the other way to deactivate
    assert seconds_token.get("/api/v1/vessels").status_code == 401
    assert others_token.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 201
    assert admin.patch(f"/api/v1/users/{uid}", json={"active": True}).status_code == 200
    assert leavers_token.get("/api/v1/vessels").status_code == 401  # not brought back
    revocations = admin.get("/api/v1/audit", params={"action": "token.revoke"}).json()["items"]
    assert {e["after"]["reason"] for e in revocations} == {"its maker was deactivated"} and len(revocations) == 2
    assert made.json()["id"] in {e["entity_id"] for e in revocations}
