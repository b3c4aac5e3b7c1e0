"""Tenancy is absolute: another organisation's vessels, submissions and tokens do not exist for you
(404 by id, absent from lists), whether you come with a session or a token."""

from __future__ import annotations

import uuid

import pytest


@pytest.fixture
def two_operators(factory):
    org_a, org_b = factory.organisation("operator"), factory.organisation("operator")
    a, b = factory.operator(organisation=org_a), factory.operator(organisation=org_b)
    vessel_b = factory.vessel(b, name="B's ferry")
    submission_b = b.post(f"/api/v1/vessels/{vessel_b['id']}/submissions", json={}).json()
    token_b = b.post("/api/v1/tokens", json={"name": "B's SMS"}).json()
    return {"a": a, "b": b, "org_a": org_a, "org_b": org_b, "vessel_b": vessel_b, "submission_b": submission_b, "token_b": token_b}


def _cross_tenant_requests(ctx) -> list[tuple[str, str, dict | None]]:
    vessel = f"/api/v1/vessels/{ctx['vessel_b']['id']}"
    submission = f"/api/v1/submissions/{ctx['submission_b']['id']}"
    token = f"/api/v1/tokens/{ctx['token_b']['id']}"
    return [
        ("GET", vessel, None),
        ("PATCH", vessel, {"name": "hijacked"}),
        ("DELETE", vessel, None),
        ("GET", f"{vessel}/revisions", None),
        ("GET", f"{vessel}/revisions/1", None),
        ("GET", f"{vessel}/chart", None),
        ("POST", f"{vessel}/submissions", {}),
        ("GET", submission, None),
        ("POST", f"{submission}/withdraw", None),
        ("GET", token, None),
        ("DELETE", token, None),
    ]


def _assert_invisible(client, ctx, role_forbids: tuple[str, ...] = ()) -> None:
    """404 for every request on B's objects; or, for operations the caller's role forbids outright
    (role_forbids: URL prefixes), 403, the same for B's object as for an id that exists nowhere."""
    for method, url, body in _cross_tenant_requests(ctx):
        headers = {"If-Match": f'"{ctx["vessel_b"]["id"]}.1"'} if method == "PATCH" else {}
        response = client.request(method, url, json=body, headers=headers)
        if any(url.startswith(prefix) for prefix in role_forbids) and method != "GET":
            nowhere = client.request(method, url.rsplit("/", 1)[0] + f"/{uuid.uuid4()}", json=body, headers=headers)
            assert response.status_code == nowhere.status_code == 403, (method, url, response.status_code, nowhere.status_code)
        else:
            assert response.status_code == 404, (method, url, response.status_code, response.text)
        assert response.headers["content-type"] == "application/problem+json"


def _assert_b_unchanged(ctx) -> None:
    b = ctx["b"]
    vessel = b.get(f"/api/v1/vessels/{ctx['vessel_b']['id']}").json()
    assert vessel["name"] == "B's ferry" and vessel["current_revision"]["number"] == 1 and not vessel["archived"]
    assert b.get(f"/api/v1/submissions/{ctx['submission_b']['id']}").json()["status"] == "submitted"
    assert b.get(f"/api/v1/tokens/{ctx['token_b']['id']}").json()["revoked_at"] is None


def test_operator_a_cannot_see_or_touch_b_by_id(two_operators):
    _assert_invisible(two_operators["a"], two_operators)
    _assert_b_unchanged(two_operators)


def test_operator_a_lists_only_its_own(factory, two_operators):
    a = two_operators["a"]
    own = factory.vessel(a, name="A's ferry")
    vessels = a.get("/api/v1/vessels", params={"archived": True}).json()
    assert [v["id"] for v in vessels["items"]] == [own["id"]] and vessels["total"] == 1
    assert a.get("/api/v1/submissions").json() == {"items": [], "total": 0, "limit": 50, "offset": 0}
    assert a.get("/api/v1/tokens").json()["total"] == 0
    assert a.get("/api/v1/submissions", params={"vessel_id": two_operators["vessel_b"]["id"]}).json()["total"] == 0
    audit = a.get("/api/v1/audit").json()
    assert all(e["entity_id"] != two_operators["vessel_b"]["id"] for e in audit["items"])


def test_a_token_of_a_cannot_reach_b(factory, two_operators):
    token_a = factory.token_client(two_operators["org_a"], "editor")
    _assert_invisible(token_a, two_operators, role_forbids=("/api/v1/tokens/", "/api/v1/users/"))  # tokens never manage tokens
    assert token_a.get("/api/v1/vessels").json()["total"] == 0
    _assert_b_unchanged(two_operators)


def test_unknown_ids_are_404_too(factory):
    client = factory.operator()
    assert client.get(f"/api/v1/vessels/{uuid.uuid4()}").status_code == 404
    assert client.get("/api/v1/vessels/not-a-uuid").status_code == 422


def test_reviewers_see_submitted_vessels_only(factory, two_operators):
    reviewer = factory.reviewer()
    draft_only = factory.vessel(two_operators["a"], name="never submitted")
    assert reviewer.get(f"/api/v1/vessels/{draft_only['id']}").status_code == 404
    listed = reviewer.get("/api/v1/vessels").json()["items"]
    assert two_operators["vessel_b"]["id"] in [v["id"] for v in listed]
    assert draft_only["id"] not in [v["id"] for v in listed]
    assert reviewer.get(f"/api/v1/vessels/{two_operators['vessel_b']['id']}/chart").status_code == 200
    # The inspection body has no business with an operator's tokens.
    assert reviewer.get(f"/api/v1/tokens/{two_operators['token_b']['id']}").status_code == 404
