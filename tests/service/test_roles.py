"""What each role may do: no operator approves, no reviewer edits vessels, viewers only read,
tokens never mint tokens."""

from __future__ import annotations

from tests.conftest import exship1_vessel_body


def test_an_operator_cannot_approve_reject_or_revoke(factory):
    admin = factory.operator("org_admin")
    reviewer = factory.reviewer()
    vessel = factory.vessel(admin)
    submission = admin.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    assert admin.post(f"/api/v1/submissions/{submission['id']}/approve").status_code == 403
    assert admin.post(f"/api/v1/submissions/{submission['id']}/reject", json={"comment": "no"}).status_code == 403
    assert admin.get(f"/api/v1/submissions/{submission['id']}").json()["status"] == "submitted"

    number = reviewer.post(f"/api/v1/submissions/{submission['id']}/approve").json()["approval"]["number"]
    assert admin.post(f"/api/v1/approvals/{number}/revoke", json={"reason": "mine"}).status_code == 403
    assert factory.anonymous().get(f"/api/v1/verify/{number}").json()["status"] == "valid"


def test_a_reviewer_cannot_edit_vessels(factory):
    operator = factory.operator()
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    submission = operator.post(f"/api/v1/vessels/{vessel['id']}/submissions", json={}).json()
    url = f"/api/v1/vessels/{vessel['id']}"
    etag = reviewer.get(url).headers["ETag"]
    assert reviewer.patch(url, json={"name": "reviewer's"}, headers={"If-Match": etag}).status_code == 403
    assert reviewer.delete(url).status_code == 403
    assert reviewer.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 403
    assert reviewer.post(f"/api/v1/submissions/{submission['id']}/withdraw").status_code == 403
    assert operator.get(url).json()["name"] == "Exship One"


def test_a_viewer_only_reads(factory):
    org = factory.organisation("operator")
    editor = factory.operator("editor", organisation=org)
    viewer = factory.operator("viewer", organisation=org)
    vessel = factory.vessel(editor)
    url = f"/api/v1/vessels/{vessel['id']}"
    assert viewer.get(url).status_code == 200
    assert viewer.get(f"{url}/chart").status_code == 200
    assert viewer.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 403
    assert viewer.patch(url, json={"name": "x"}, headers={"If-Match": viewer.get(url).headers["ETag"]}).status_code == 403
    assert viewer.post(f"{url}/submissions", json={}).status_code == 403
    assert viewer.get("/api/v1/tokens").status_code == 403
    assert editor.get("/api/v1/tokens").status_code == 403
    assert editor.post("/api/v1/tokens", json={"name": "mine"}).status_code == 403


def test_tokens_act_within_their_role_and_never_mint_tokens(factory):
    org = factory.organisation("operator")
    viewer_token = factory.token_client(org, "viewer")
    editor_token = factory.token_client(org, "editor")
    assert viewer_token.post("/api/v1/vessels", json=exship1_vessel_body()).status_code == 403
    created = editor_token.post("/api/v1/vessels", json=exship1_vessel_body())
    assert created.status_code == 201  # bearer requests need no CSRF header
    assert viewer_token.get(f"/api/v1/vessels/{created.json()['id']}").status_code == 200
    assert editor_token.post("/api/v1/tokens", json={"name": "more"}).status_code == 403
    assert factory.operator("org_admin", organisation=org).post(
        "/api/v1/tokens", json={"name": "admin token", "role": "org_admin"}
    ).status_code == 422
