"""Browser sessions (HTTP-only cookie + CSRF header), login rate limit, bearer tokens."""

from __future__ import annotations

from tests.conftest import TEST_PASSWORD, exship1_vessel_body


def test_login_sets_an_http_only_cookie_and_me_answers(factory):
    account = factory.user(factory.organisation("operator"), "editor")
    client = factory.anonymous()
    assert client.get("/api/v1/me").status_code == 401
    response = client.post("/api/v1/auth/login", json={"email": account.email.upper(), "password": TEST_PASSWORD})
    assert response.status_code == 200
    cookie = response.headers["set-cookie"]
    assert cookie.startswith("safespeed_session=") and "HttpOnly" in cookie and "SameSite=lax" in cookie
    me = client.get("/api/v1/me").json()
    assert me["email"] == account.email and me["role"] == "editor"
    assert me["organisation"]["kind"] == "operator" and me["csrf_token"] == response.json()["csrf_token"]


def test_unsafe_requests_with_the_cookie_need_the_csrf_header(factory):
    client = factory.operator()
    csrf = client.headers.pop("X-CSRF-Token")
    refused = client.post("/api/v1/vessels", json=exship1_vessel_body())
    assert refused.status_code == 403 and refused.headers["content-type"] == "application/problem+json"
    wrong = client.post("/api/v1/vessels", json=exship1_vessel_body(), headers={"X-CSRF-Token": "0" * 64})
    assert wrong.status_code == 403
    assert client.get("/api/v1/vessels").json()["total"] == 0
    assert client.post("/api/v1/vessels", json=exship1_vessel_body(), headers={"X-CSRF-Token": csrf}).status_code == 201


def test_login_rotates_the_session_and_logout_ends_it(factory):
    account = factory.user(factory.organisation("operator"))
    client = factory.login(account)
    first_cookie = client.cookies.get("safespeed_session")
    again = client.post("/api/v1/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
    assert again.status_code == 200
    second_cookie = client.cookies.get("safespeed_session")
    assert second_cookie != first_cookie

    old = factory.anonymous()
    old.cookies.set("safespeed_session", first_cookie)
    assert old.get("/api/v1/me").status_code == 401

    client.headers["X-CSRF-Token"] = again.json()["csrf_token"]
    assert client.post("/api/v1/auth/logout").status_code == 204
    replay = factory.anonymous()
    replay.cookies.set("safespeed_session", second_cookie)
    assert replay.get("/api/v1/me").status_code == 401


def test_wrong_passwords_are_rate_limited_per_email(factory, settings):
    account = factory.user(factory.organisation("operator"))
    client = factory.anonymous()
    for _ in range(settings.login_max_failures_per_email):
        assert client.post("/api/v1/auth/login", json={"email": account.email, "password": "wrong password"}).status_code == 401
    limited = client.post("/api/v1/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
    assert limited.status_code == 429 and int(limited.headers["Retry-After"]) > 0
    assert limited.headers["content-type"] == "application/problem+json"
    # Another account from the same client is not locked by these few failures.
    other = factory.user(factory.organisation("operator"))
    assert client.post("/api/v1/auth/login", json={"email": other.email, "password": TEST_PASSWORD}).status_code == 200


def test_unknown_email_and_wrong_password_look_the_same(factory):
    account = factory.user(factory.organisation("operator"))
    client = factory.anonymous()
    unknown = client.post("/api/v1/auth/login", json={"email": "nobody@example.test", "password": TEST_PASSWORD})
    wrong = client.post("/api/v1/auth/login", json={"email": account.email, "password": "not it"})
    assert unknown.status_code == wrong.status_code == 401
    assert unknown.json() == wrong.json()


def test_a_token_is_shown_once_and_revoking_stops_it_at_once(factory):
    admin = factory.operator("org_admin")
    created = admin.post("/api/v1/tokens", json={"name": "safety management system", "role": "viewer"})
    assert created.status_code == 201
    secret = created.json()["token"]
    listed = admin.get("/api/v1/tokens").json()["items"]
    assert [t["name"] for t in listed] == ["safety management system"]
    assert all("token" not in t for t in listed) and secret not in admin.get("/api/v1/tokens").text
    assert secret.startswith(listed[0]["prefix"])

    sms = factory.anonymous()
    sms.headers["Authorization"] = f"Bearer {secret}"
    assert sms.get("/api/v1/vessels").status_code == 200
    assert admin.get(f"/api/v1/tokens/{created.json()['id']}").json()["last_used_at"] is not None

    assert admin.delete(f"/api/v1/tokens/{created.json()['id']}").status_code == 204
    refused = sms.get("/api/v1/vessels")
    assert refused.status_code == 401 and refused.headers["content-type"] == "application/problem+json"
    assert admin.get(f"/api/v1/tokens/{created.json()['id']}").json()["revoked_at"] is not None


def test_garbage_credentials_are_401(factory):
    client = factory.anonymous()
    assert client.get("/api/v1/vessels", headers={"Authorization": "Bearer nonsense"}).status_code == 401
    assert client.get("/api/v1/vessels", headers={"Authorization": "Basic dXNlcjpwYXNz"}).status_code == 401
    client.cookies.set("safespeed_session", "forged")
    assert client.get("/api/v1/vessels").status_code == 401


def test_an_administrator_manages_the_users_of_its_own_organisation(factory):
    org = factory.organisation("operator")
    admin = factory.operator("org_admin", organisation=org)
    added = admin.post("/api/v1/users", json={"email": "deckhand@ferry.example", "password": TEST_PASSWORD, "role": "viewer"})
    assert added.status_code == 201 and added.json()["role"] == "viewer" and "password" not in added.text
    assert "deckhand@ferry.example" in [u["email"] for u in admin.get("/api/v1/users").json()["items"]]
    deckhand = factory.anonymous()
    assert deckhand.post("/api/v1/auth/login", json={"email": "deckhand@ferry.example", "password": TEST_PASSWORD}).status_code == 200

    refused = [
        {"email": "r@ferry.example", "password": TEST_PASSWORD, "role": "reviewer"},  # not a role of an operator
        {"email": "s@ferry.example", "password": TEST_PASSWORD, "role": "system_admin"},  # above the admin
        {"email": "short@ferry.example", "password": "short", "role": "viewer"},
        {"email": "deckhand@ferry.example", "password": TEST_PASSWORD, "role": "viewer"},  # exists
    ]
    assert [admin.post("/api/v1/users", json=body).status_code for body in refused] == [422, 403, 422, 409]

    editor = factory.operator("editor", organisation=org)
    assert editor.get("/api/v1/users").status_code == 403
    assert editor.post("/api/v1/users", json={"email": "e2@ferry.example", "password": TEST_PASSWORD, "role": "org_admin"}).status_code == 403

    other_admin = factory.operator("org_admin")
    assert added.json()["id"] not in [u["id"] for u in other_admin.get("/api/v1/users").json()["items"]]
    assert other_admin.delete(f"/api/v1/users/{added.json()['id']}").status_code == 404

    assert admin.delete(f"/api/v1/users/{added.json()['id']}").status_code == 204
    assert deckhand.get("/api/v1/me").status_code == 401  # deactivation ends the session at once
    assert deckhand.post("/api/v1/auth/login", json={"email": "deckhand@ferry.example", "password": TEST_PASSWORD}).status_code == 401


def test_another_organisations_address_is_no_oracle(factory):
    """Issue 26 item 11: adding a user whose address has an account elsewhere answers as for a new
    address (201); the two accounts are apart, each opened by its own password, and an address whose one
    password opens both asks for the organisation (422 naming the field) rather than pick one."""
    first, second = factory.organisation("operator"), factory.organisation("operator")
    elsewhere = factory.user(first, "editor", email="master@ferry.example")
    admin = factory.operator("org_admin", organisation=second)
    body = {"email": "Master@Ferry.example", "password": "another password 1", "role": "viewer"}
    new = admin.post("/api/v1/users", json=body)
    assert new.status_code == 201, new.text
    fresh = admin.post("/api/v1/users", json={**body, "email": "nobody@ferry.example"})
    assert fresh.status_code == 201
    assert set(new.json()) == set(fresh.json()) and new.json()["email"] == "master@ferry.example"
    assert admin.post("/api/v1/users", json=body).status_code == 409  # in its own organisation it exists

    def me(password: str, **extra: str):
        client = factory.anonymous()
        answer = client.post("/api/v1/auth/login", json={"email": "master@ferry.example", "password": password, **extra})
        return answer, (client.get("/api/v1/me").json() if answer.status_code == 200 else None)

    (opened, who) = me(TEST_PASSWORD)
    assert opened.status_code == 200 and who["organisation"]["id"] == str(first.id) and who["role"] == "editor"
    (opened, who) = me("another password 1")
    assert opened.status_code == 200 and who["organisation"]["id"] == str(second.id) and who["role"] == "viewer"
    assert me("wrong password 1")[0].status_code == 401

    # The same password in both: name the organisation.
    factory.login(elsewhere).post("/api/v1/me/password", json={"current_password": TEST_PASSWORD,
                                                                "new_password": "another password 1"})
    (ambiguous, _) = me("another password 1")
    assert ambiguous.status_code == 422 and ambiguous.json()["errors"][0]["field"] == "organisation"
    (opened, who) = me("another password 1", organisation=first.name)
    assert opened.status_code == 200 and who["organisation"]["id"] == str(first.id)
    assert me("another password 1", organisation="no such organisation")[0].status_code == 401


def test_logins_and_logouts_are_in_the_audit_log(factory):
    account = factory.user(factory.organisation("operator"), "org_admin")
    client = factory.login(account)
    me = client.get("/api/v1/me").json()
    assert client.post("/api/v1/auth/logout").status_code == 204
    admin = factory.login(account)
    actions = [e["action"] for e in admin.get("/api/v1/audit", params={"entity_id": me["id"]}).json()["items"]]
    assert actions.count("session.login") == 2 and actions.count("session.logout") == 1
