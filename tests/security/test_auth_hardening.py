"""Sessions, CSRF, roles and secrets, beyond the service's own auth tests: every unsafe operation of
the published API needs the CSRF header of *this* session; a planted session id is never adopted;
no role gets more than it has through any operation that takes a role; no secret (password, session,
token) is ever logged, audited or stored in the clear; brute force is limited however the e-mail is
spelled."""

from __future__ import annotations

import logging
import re
import uuid

import pytest
from sqlalchemy import select

from fastapi.testclient import TestClient

from safespeed.app import create_app
from safespeed.db import Base
from safespeed.settings import Settings
from tests.conftest import TEST_PASSWORD, TEST_SECRET_KEY, exship1_vessel_body

API = "/api/v1"
UNSAFE = ("post", "put", "patch", "delete")


# Not JSON at all: FastAPI decodes a JSON body before a route's dependencies run (hardening.AuthorisedFirstRoute).
MALFORMED = b'{"name": [1, 2'


def test_malformed_json_is_refused_after_authentication_and_roles(factory):
    anonymous, editor = factory.anonymous(), factory.operator("editor")
    headers = {"Content-Type": "application/json"}
    for path in ("/vessels", "/webhooks", "/users", "/estimate/chart"):
        assert anonymous.post(f"{API}{path}", content=MALFORMED, headers=headers).status_code == 401, path
    refused = editor.post(f"{API}/vessels", content=MALFORMED, headers=headers)
    assert refused.status_code == 422
    (error,) = refused.json()["errors"]
    assert error["field"] == "body" and error["code"] == "invalid_format" and error["params"] == {"position": len(MALFORMED)}
    assert "not valid JSON" in error["message"]
    assert editor.post(f"{API}/users", content=MALFORMED, headers=headers).status_code == 403  # an editor is no admin
    token = factory.token_client(factory.organisation("operator"), "editor")
    for body in (MALFORMED, b'{"current_password": "x", "new_password": "long enough password"}'):
        assert token.post(f"{API}/me/password", content=body, headers=headers).status_code == 403  # a token has no password
    # A body model of optional fields only must not take a broken body for an empty one (nothing changes).
    admin = factory.operator("org_admin")
    vessel = factory.vessel(admin)
    user = admin.get(f"{API}/users").json()["items"][0]
    etag = admin.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]
    for broken in (MALFORMED, b"\xff\xfe\x00garbage", b"{", b"nul"):
        for url, extra in ((f"/users/{user['id']}", {}), (f"/vessels/{vessel['id']}", {"If-Match": etag})):
            response = admin.patch(f"{API}{url}", content=broken, headers={**headers, **extra})
            assert response.status_code in (400, 422), (url, broken, response.status_code, response.text)
            assert response.json()["errors"][0]["field"] == "body", response.text
    assert admin.get(f"{API}/vessels/{vessel['id']}").headers["ETag"] == etag


def _unsafe_operations(client) -> list[tuple[str, str]]:
    spec = client.get(f"{API}/openapi.json").json()
    return [(m.upper(), p) for p, item in spec["paths"].items() for m in item if m in UNSAFE]


# A minimal generic recording (t in s, az in G): 70 s at 50 Hz of ±0.3 G square waves.
RECORDING_CSV = "t,az\n" + "".join(f"{i / 50:.2f},{1 + 0.3 * ((i // 30) % 2 * 2 - 1):.3f}\n" for i in range(3500))


def _a_route() -> dict:
    return {"name": "Harbour to island", "length_km": 40.0, "band_periods": []}


def _concrete(path: str, ids: dict[str, str]) -> str:
    """The path with the given ids put in; any other id is the zero UUID."""
    for name, value in ids.items():
        path = path.replace(f"{{{name}}}", value)
    return re.sub(r"{(\w+)}", "00000000-0000-4000-8000-000000000000", path)


def test_every_unsafe_operation_needs_this_sessions_csrf_token(factory):
    account = factory.user(factory.organisation("operator"), "org_admin")
    client = factory.login(account)
    other_session = factory.login(account)  # same user, second browser: its token is not this session's
    vessel = factory.vessel(client)
    good = client.headers.pop("X-CSRF-Token")
    before = client.get(f"{API}/vessels/{vessel['id']}").text
    operations = _unsafe_operations(client)
    assert len(operations) >= 10
    for method, path in operations:
        if path == f"{API}/auth/login":
            continue
        url = _concrete(path, {"vessel_id": vessel["id"]})
        for csrf in (None, "", "0" * 64, good.upper(), other_session.headers["X-CSRF-Token"]):
            headers = {} if csrf is None else {"X-CSRF-Token": csrf}
            response = client.request(method, url, headers={**headers, "If-Match": "*"}, json={})
            assert response.status_code == 403, (method, path, csrf, response.status_code, response.text[:200])
            assert "X-CSRF-Token" in response.json()["detail"]
    client.headers["X-CSRF-Token"] = good
    assert client.get(f"{API}/vessels/{vessel['id']}").text == before
    assert client.get(f"{API}/me").status_code == 200  # logout without the token did not log out


def test_a_planted_session_id_is_never_adopted_and_the_cookie_is_hardened(factory, settings):
    account = factory.user(factory.organisation("operator"))
    client = factory.anonymous()
    client.cookies.set("safespeed_session", "attacker-chosen-session-id")
    response = client.post(f"{API}/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
    assert response.status_code == 200
    issued = response.cookies.get("safespeed_session")
    assert issued != "attacker-chosen-session-id" and len(issued) >= 40
    attributes = {part.strip().split("=")[0].lower() for part in response.headers["set-cookie"].split(";")}
    assert {"httponly", "samesite", "path", "max-age"} <= attributes
    assert "secure" not in attributes  # the test settings turn Secure off for plain-http TestClient

    # Outside development the cookie is Secure unless told otherwise.
    production_like = Settings(environment="test", secret_key=TEST_SECRET_KEY, database_url=settings.database_url)
    secure_app = create_app(production_like, session_factory=factory.app.state.session_factory)
    with TestClient(secure_app, base_url="https://testserver") as https_client:
        secure = https_client.post(f"{API}/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
        assert secure.status_code == 200
        assert "secure" in {p.strip().lower() for p in secure.headers["set-cookie"].split(";")}


def test_logout_ends_the_session_for_every_copy_of_the_cookie(factory):
    account = factory.user(factory.organisation("operator"))
    client = factory.login(account)
    cookie = client.cookies.get("safespeed_session")
    csrf = client.headers["X-CSRF-Token"]
    assert client.post(f"{API}/auth/logout").status_code == 204
    stolen = factory.anonymous()
    stolen.cookies.set("safespeed_session", cookie)
    stolen.headers["X-CSRF-Token"] = csrf
    assert stolen.get(f"{API}/me").status_code == 401
    assert stolen.post(f"{API}/vessels", json=exship1_vessel_body()).status_code == 401
    assert stolen.post(f"{API}/auth/logout").status_code == 401


def _role_taking_operations(client) -> list[tuple[str, set[str]]]:
    """POST operations whose request body has a `role` property (tokens, users, …), with their fields."""
    spec = client.get(f"{API}/openapi.json").json()
    schemas = spec["components"]["schemas"]
    found = []
    for path, item in spec["paths"].items():
        body = item.get("post", {}).get("requestBody", {}).get("content", {}).get("application/json", {}).get("schema", {})
        ref = body.get("$ref", "").rsplit("/", 1)[-1]
        properties = schemas.get(ref, {}).get("properties", {}) if ref else {}
        if "role" in properties:
            found.append((path, set(properties)))
    return found


def test_no_operation_that_takes_a_role_lets_anyone_rise_above_their_own(factory):
    org = factory.organisation("operator")
    admin, editor = factory.operator("org_admin", organisation=org), factory.operator("editor", organisation=org)
    editor_token = factory.token_client(org, "editor")
    operations = _role_taking_operations(admin)
    assert f"{API}/tokens" in {path for path, _ in operations}
    candidates = {"name": "x", "email": "new-admin@example.test", "password": "long enough password"}
    for path, fields in operations:
        body = {k: v for k, v in candidates.items() if k in fields}
        for role in ("org_admin", "system_admin", "reviewer", "editor"):
            for client in (editor, editor_token):
                response = client.post(path, json={**body, "role": role})
                # A role that does not exist there may be refused by validation first; refused either way.
                expected = (403,) if role == "editor" else (403, 422)
                assert response.status_code in expected, (path, role, response.status_code, response.text)
        for role in ("system_admin", "reviewer", "superuser"):
            response = admin.post(path, json={**body, "role": role})
            assert response.status_code in (403, 422), (path, role, response.status_code, response.text)
            if response.status_code == 422:
                assert any(e["field"] == "role" for e in response.json()["errors"])
        # Nor may anyone name another organisation to act for.
        smuggled = admin.post(path, json={**body, "role": "viewer", "organisation_id": "00000000-0000-4000-8000-000000000000"})
        assert smuggled.status_code == 422 and smuggled.json()["errors"][0]["field"] == "organisation_id"
    assert editor.get(f"{API}/me").json()["role"] == "editor"


def test_a_viewer_changes_nothing_through_any_operation(factory):
    """Every unsafe operation on real objects of the viewer's own organisation (a vessel, its
    route, an open submission, a token, a user) is 403, whatever the body: the role is checked
    before the body is validated and before anything is looked up."""
    org = factory.organisation("operator")
    admin = factory.operator("org_admin", organisation=org)
    editor = factory.operator("editor", organisation=org)
    vessel = factory.vessel(editor)
    webhook = admin.post(f"{API}/webhooks", json={"url": "https://sms.example.test/hook", "event_types": ["submission.submitted"]})
    assert webhook.status_code == 201, webhook.text
    submission = editor.post(f"{API}/vessels/{vessel['id']}/submissions", json={})
    assert submission.status_code == 201
    (delivery,) = admin.get(f"{API}/webhooks/{webhook.json()['id']}/deliveries").json()["items"]
    recording = editor.post(f"{API}/vessels/{vessel['id']}/recordings", files={"file": ("r.csv", RECORDING_CSV.encode())},
                            data={"seat_row": vessel["current_revision"]["seat_rows"][0]["label"], "speed_kn": "20"})
    assert recording.status_code == 201, recording.text
    route = editor.post(f"{API}/vessels/{vessel['id']}/routes", json=_a_route())
    assert route.status_code == 201, route.text
    token = admin.post(f"{API}/tokens", json={"name": "kept"}).json()
    user = admin.post(f"{API}/users", json={"email": f"kept-{uuid.uuid4().hex[:6]}@example.test", "role": "viewer",
                                             "password": "long enough password"}).json()
    ids = {"vessel_id": vessel["id"], "submission_id": submission.json()["id"], "route_id": route.json()["id"],
           "token_id": token["id"], "user_id": user["id"], "number": "JCI-2026-00001",
           "webhook_id": webhook.json()["id"], "delivery_id": delivery["id"], "recording_id": recording.json()["id"]}
    viewers = (factory.operator("viewer", organisation=org), factory.token_client(org, "viewer"))

    def state() -> list:
        tokens = [{k: v for k, v in t.items() if k != "last_used_at"} for t in admin.get(f"{API}/tokens").json()["items"]]
        return [editor.get(f"{API}/vessels/{vessel['id']}").text, tokens, admin.get(f"{API}/users").text,
                editor.get(f"{API}/vessels/{vessel['id']}/routes").text, editor.get(f"{API}/submissions").text,
                editor.get(f"{API}/vessels/{vessel['id']}/recordings").text, admin.get(f"{API}/webhooks").text]

    before = state()
    # Their own session and password, and the stateless estimates (which store nothing).
    allowed = {f"{API}/auth/login", f"{API}/auth/logout", f"{API}/me/password"}
    bodies = ({"name": "viewer was here"}, {}, {"seat_rows": []}, {"name": 1, "role": "nonsense", "comment": None}, MALFORMED)
    probed = 0
    for viewer in viewers:
        for method, path in _unsafe_operations(viewer):
            if path in allowed or path.startswith(f"{API}/estimate/"):
                continue
            url = _concrete(path, ids)
            assert "00000000-0000-4000-8000-000000000000" not in url, f"no real object for {path}"
            for body in bodies:
                response = (viewer.request(method, url, content=body, headers={"If-Match": "*", "Content-Type": "application/json"})
                            if body is MALFORMED else viewer.request(method, url, json=body, headers={"If-Match": "*"}))
                assert response.status_code == 403, (method, path, body, response.status_code, response.text[:200])
                probed += 1
    assert probed >= 2 * 5 * 14
    assert state() == before  # the viewers' own token may have its last use recorded, nothing else


def test_brute_force_is_limited_however_the_email_is_spelled_and_from_many_emails(factory, settings):
    account = factory.user(factory.organisation("operator"))
    client = factory.anonymous()
    spellings = [account.email, account.email.upper(), f"  {account.email} ", account.email.title()]
    for i in range(settings.login_max_failures_per_email):
        wrong = client.post(f"{API}/auth/login", json={"email": spellings[i % len(spellings)], "password": f"guess {i}"})
        assert wrong.status_code == 401
    for spelling in spellings:
        assert client.post(f"{API}/auth/login", json={"email": spelling, "password": TEST_PASSWORD}).status_code == 429

    # Spraying one password over many accounts from one client hits the per-client limit.
    sprayer_target = factory.user(factory.organisation("operator"))
    for i in range(settings.login_max_failures_per_client - settings.login_max_failures_per_email):
        assert client.post(f"{API}/auth/login", json={"email": f"victim{i}@example.test", "password": "Winter2026!"}).status_code == 401
    blocked = client.post(f"{API}/auth/login", json={"email": sprayer_target.email, "password": TEST_PASSWORD})
    assert blocked.status_code == 429 and blocked.headers["content-type"] == "application/problem+json"


def _all_rows_as_text(db) -> str:
    db.expire_all()
    texts = []
    for table in Base.metadata.sorted_tables:
        for row in db.execute(select(table)).all():
            texts.append(repr(tuple(row)))
    return "\n".join(texts)


def test_no_secret_is_logged_audited_or_stored_in_the_clear(factory, db, caplog):
    from safespeed.accounts.models import ApiToken, User

    caplog.set_level(logging.DEBUG)  # every logger, every level: what a verbose production log would hold
    org = factory.organisation("operator")
    account = factory.user(org, "org_admin")
    client = factory.anonymous()
    assert client.post(f"{API}/auth/login", json={"email": account.email, "password": "a wrong password"}).status_code == 401
    login = client.post(f"{API}/auth/login", json={"email": account.email, "password": TEST_PASSWORD})
    session_id, csrf = client.cookies.get("safespeed_session"), login.json()["csrf_token"]
    client.headers["X-CSRF-Token"] = csrf
    created = client.post(f"{API}/tokens", json={"name": "SMS", "role": "editor"})
    secret = created.json()["token"]
    sms = factory.anonymous()
    sms.headers["Authorization"] = f"Bearer {secret}"
    assert sms.post(f"{API}/vessels", json=exship1_vessel_body()).status_code == 201
    assert client.delete(f"{API}/tokens/{created.json()['id']}").status_code == 204
    assert sms.get(f"{API}/vessels").status_code == 401

    # Shown once: no later answer carries it, not even to its administrator.
    later = client.get(f"{API}/tokens").text + client.get(f"{API}/tokens/{created.json()['id']}").text
    later += client.get(f"{API}/audit?limit=200").text + client.get(f"{API}/me").text
    for value in (secret, session_id, TEST_PASSWORD, "a wrong password"):
        assert value not in later
        assert value not in caplog.text, f"a secret reached the log: {value[:6]}…"
    stored = _all_rows_as_text(db)
    for value in (secret, session_id, TEST_PASSWORD, "a wrong password", secret[len("sst_"):]):
        assert value not in stored, f"a secret is stored in the clear: {value[:6]}…"
    user = db.scalar(select(User).where(User.email == account.email))
    assert user.password_hash.startswith("$argon2id$")
    token = db.scalar(select(ApiToken).where(ApiToken.name == "SMS"))
    assert re.fullmatch(r"[0-9a-f]{64}", token.token_hash)
    logging.getLogger("safespeed.canary").debug("capture-is-live")
    assert "capture-is-live" in caplog.text


@pytest.mark.parametrize("database", ["sqlite"], indirect=True)
def test_a_second_token_with_the_same_name_is_a_new_secret(factory):
    admin = factory.operator("org_admin")
    first = admin.post(f"{API}/tokens", json={"name": "same"}).json()
    second = admin.post(f"{API}/tokens", json={"name": "same"}).json()
    assert first["token"] != second["token"] and first["id"] != second["id"]
    assert admin.delete(f"{API}/tokens/{first['id']}").status_code == 204
    survivor = admin.__class__(admin.app)
    survivor.headers["Authorization"] = f"Bearer {second['token']}"
    assert survivor.get(f"{API}/vessels").status_code == 200
    survivor.headers["Authorization"] = f"Bearer {first['token']}"
    assert survivor.get(f"{API}/vessels").status_code == 401
    survivor.close()
