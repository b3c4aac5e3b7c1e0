"""Cross-tenant, for every operation of the published API (read from /api/v1/openapi.json, so a new
endpoint is covered or fails here): organisation A, by cookie session and by token, gets the very
answer it gets for an id that does not exist (404) for each of B's objects, B's ids never show in
A's lists, and B's records are unchanged afterwards."""

from __future__ import annotations

import json
import re
import uuid

import pytest

API = "/api/v1"
# Public by design: the verification page shows an approval to whoever holds the sheet.
PUBLIC = {("GET", "/api/v1/verify/{number}")}
# Bodies valid enough to get past validation, so that the tenancy check is what answers.
BODIES = {
    ("PATCH", "/api/v1/vessels/{vessel_id}"): {"name": "hijacked"},
    ("PATCH", "/api/v1/users/{user_id}"): {"active": False},
    ("POST", "/api/v1/vessels/{vessel_id}/submissions"): {},
    ("POST", "/api/v1/submissions/{submission_id}/approve"): {},
    ("POST", "/api/v1/submissions/{submission_id}/reject"): {"comment": "hijacked"},
    ("POST", "/api/v1/approvals/{number}/revoke"): {"reason": "hijacked"},
    ("POST", "/api/v1/vessels/{vessel_id}/routes"): {"name": "hijacked", "length_km": 10.0},
    ("PATCH", "/api/v1/users/{user_id}"): {"active": False},
    ("POST", "/api/v1/submissions/{submission_id}/recordings"): {"recording_id": str(uuid.uuid4())},
}
# A small recording B keeps (generic CSV, 70 s at 50 Hz).
RECORDING_CSV = "t,az\n" + "".join(f"{i / 50:.2f},{1 + 0.3 * ((i // 30) % 2 * 2 - 1):.3f}\n" for i in range(3500))
NOT_FOUND_NUMBER = "JCI-1999-999999"


@pytest.fixture
def tenants(factory):
    org_a, org_b = factory.organisation("operator"), factory.organisation("operator")
    a, b = factory.operator(organisation=org_a), factory.operator(organisation=org_b)
    reviewer = factory.reviewer()
    vessel_a = factory.vessel(a, name="A's own ferry")
    route_a = a.post(f"{API}/vessels/{vessel_a['id']}/routes", json={"name": "A's route", "length_km": 20.0})
    assert route_a.status_code == 201
    vessel_b1, approved = factory.approved_vessel(b, reviewer)
    vessel_b2 = factory.vessel(b, name="B's second ferry")
    webhook_b = b.post(f"{API}/webhooks", json={"url": "https://sms.example.test/b", "event_types": ["submission.submitted"]})
    assert webhook_b.status_code == 201
    pending = b.post(f"{API}/vessels/{vessel_b2['id']}/submissions", json={})
    assert pending.status_code == 201
    token_b = b.post(f"{API}/tokens", json={"name": "B's SMS", "role": "editor"})
    assert token_b.status_code == 201
    route_b = b.post(f"{API}/vessels/{vessel_b1['id']}/routes", json={"name": "B's route", "length_km": 30.0})
    assert route_b.status_code == 201
    users_b = [u["id"] for u in b.get(f"{API}/users").json()["items"]]
    deliveries_b = [d["id"] for d in b.get(f"{API}/webhooks/{webhook_b.json()['id']}/deliveries").json()["items"]]
    assert deliveries_b, "B's webhook has no delivery to try"
    recording_b = b.post(f"{API}/vessels/{vessel_b1['id']}/recordings", files={"file": ("b.csv", RECORDING_CSV.encode())},
                         data={"seat_row": "row 1", "speed_kn": "20"})
    assert recording_b.status_code == 201, recording_b.text
    return {
        "a_cookie": a,
        "a_token": factory.token_client(org_a, "editor"),
        "a_editor": factory.operator("editor", organisation=org_a),
        "a_viewer": factory.operator("viewer", organisation=org_a),
        "a_token_viewer": factory.token_client(org_a, "viewer"),
        "a_vessel_id": vessel_a["id"],
        "a_route_id": route_a.json()["id"],
        "b_organisation_id": str(org_b.id),
        "b": b,
        "ids": {
            "vessel_id": [vessel_b1["id"], vessel_b2["id"]],
            "submission_id": [approved["id"], pending.json()["id"]],
            "token_id": [token_b.json()["id"]],
            "route_id": [route_b.json()["id"]],
            "recording_id": [recording_b.json()["id"]],
            "user_id": users_b,
            "webhook_id": [webhook_b.json()["id"]],
            "delivery_id": deliveries_b,
            "number": [approved["approval"]["number"] if approved.get("approval") else None],
        },
        "b_ids": {vessel_b1["id"], vessel_b2["id"], approved["id"], pending.json()["id"], token_b.json()["id"],
                  route_b.json()["id"], recording_b.json()["id"], *users_b, webhook_b.json()["id"], *deliveries_b},
    }


def _operations(client) -> list[tuple[str, str, list[str]]]:
    spec = client.get(f"{API}/openapi.json").json()
    operations = []
    for path, item in spec["paths"].items():
        for method in item:
            if method in ("get", "post", "put", "patch", "delete"):
                operations.append((method.upper(), path, re.findall(r"{(\w+)}", path)))
    return operations


def _b_state(ctx) -> str:
    """Everything B can read about its records, as one text to compare before/after."""
    b = ctx["b"]
    parts = []
    for vessel_id in ctx["ids"]["vessel_id"]:
        parts += [b.get(f"{API}/vessels/{vessel_id}").text, b.get(f"{API}/vessels/{vessel_id}/revisions").text]
    for submission_id in ctx["ids"]["submission_id"]:
        parts.append(b.get(f"{API}/submissions/{submission_id}").text)
    parts.append(json.dumps([{k: v for k, v in t.items() if k != "last_used_at"} for t in b.get(f"{API}/tokens").json()["items"]]))
    for webhook_id in ctx["ids"]["webhook_id"]:
        parts += [b.get(f"{API}/webhooks/{webhook_id}").text, b.get(f"{API}/webhooks/{webhook_id}/deliveries").text]
    return "\n".join(parts)


def _fill(path: str, params: list[str], values: dict[str, str]) -> str:
    for name in params:
        path = path.replace("{" + name + "}", str(values[name]))
    return path


def _revision_number_param(path: str, name: str) -> bool:
    return name == "number" and "/revisions/" in path


ROLES = ["a_cookie", "a_token", "a_editor", "a_viewer", "a_token_viewer"]
"""Organisation A as its admin, an editor and a viewer by cookie session, and by an editor's and a viewer's
token."""


@pytest.mark.parametrize("who", ROLES)
def test_every_operation_on_bs_objects_answers_as_for_a_missing_one(tenants, who):
    client = tenants[who]
    approval_number = tenants["ids"]["number"][0]
    assert approval_number, "the fixture's approval has no number"
    before = _b_state(tenants)
    checked = 0
    for method, path, params in _operations(client):
        if not params or (method, path) in PUBLIC:
            continue
        body = BODIES.get((method, path))
        headers = {"If-Match": "*"} if method == "PATCH" else {}
        # Every combination of B's objects against a freshly made-up id of the same kind.
        candidates: list[tuple[dict[str, str], dict[str, str]]] = [({}, {})]
        for name in params:
            if _revision_number_param(path, name):
                values, missing = ["1"], ["1"]
            elif name == "number":
                values, missing = [approval_number], [NOT_FOUND_NUMBER]
            else:
                values, missing = tenants["ids"][name], [str(uuid.uuid4())]
            candidates = [({**b, name: v}, {**m, name: missing[0]}) for b, m in candidates for v in values]
        for b_values, missing_values in candidates:
            if all(_revision_number_param(path, n) for n in params):
                continue
            theirs = client.request(method, _fill(path, params, b_values), json=body, headers=headers)
            nowhere = client.request(method, _fill(path, params, missing_values), json=body, headers=headers)
            context = (who, method, path, b_values, theirs.status_code, theirs.text[:300])
            assert theirs.status_code != 422, context  # BODIES must get this operation past validation
            assert theirs.status_code < 500, context
            assert (theirs.status_code, theirs.json()) == (nowhere.status_code, nowhere.json()), context
            # 404, or a role refusal that is the same whether the object exists or not.
            assert theirs.status_code in (404, 403), context
            assert theirs.headers["content-type"] == "application/problem+json", context
            for b_id in tenants["b_ids"]:
                assert b_id not in theirs.text, context
            checked += 1
    assert checked >= 20, checked
    assert _b_state(tenants) == before


@pytest.mark.parametrize("who", ROLES)
def test_no_list_or_filter_shows_bs_ids(tenants, who):
    client = tenants[who]
    lists = [path for method, path, params in _operations(client) if method == "GET" and not params and path.startswith(API)]
    assert {f"{API}/vessels", f"{API}/submissions", f"{API}/tokens"} <= set(lists)
    vessel_b = tenants["ids"]["vessel_id"][0]
    queries = ["", "?archived=true", f"?vessel_id={vessel_b}", f"?entity_id={vessel_b}", "?limit=200"]
    for path in lists:
        if path.endswith("openapi.json"):
            continue
        for query in queries:
            response = client.get(path + query)
            assert response.status_code in (200, 403, 422), (path, query, response.status_code)
            for b_id in tenants["b_ids"]:
                assert b_id not in response.text, (who, path, query)
    own = client.get(f"{API}/vessels").json()
    assert [v["name"] for v in own["items"]] == ["A's own ferry"]


def _object_queries(client) -> list[tuple[str, str, list[str], list[str]]]:
    """Each GET whose query names an object by id (a uuid parameter: `route=`, `vessel_id=`, …)."""
    spec = client.get(f"{API}/openapi.json").json()
    found = []
    for path, item in spec["paths"].items():
        operation = item.get("get")
        if operation is None:
            continue
        parameters = operation.get("parameters", [])
        named = [p["name"] for p in parameters if p["in"] == "query" and "uuid" in json.dumps(p.get("schema", {}))]
        if named:
            found.append(("GET", path, re.findall(r"{(\w+)}", path), named))
    return found


# The other objects a query may name, by parameter: B's, and a made-up one of the same kind.
QUERY_OBJECTS = {"route": "route_id", "vessel_id": "vessel_id", "organisation_id": None, "after": None}


@pytest.mark.parametrize("who", ROLES)
def test_every_query_that_names_bs_object_answers_as_for_a_missing_one(tenants, who):
    """A's own vessel with B's route in `route=` (issue 26 showed a reviewer B's route through the chart),
    the submissions filtered by B's vessel or organisation: the same answer as for ids that exist nowhere,
    and none of B's ids in it."""
    client = tenants[who]
    required = {"hs": "1.0"}  # the briefing's sea
    queries = _object_queries(client)
    assert {path for _, path, _, _ in queries} >= {f"{API}/vessels/{{vessel_id}}/chart", f"{API}/submissions"}
    checked = 0
    for method, path, params, named in queries:
        filled = _fill(path, params, {"vessel_id": tenants["a_vessel_id"]})
        for name in named:
            kind = QUERY_OBJECTS[name]
            if name == "after":  # the events feed's cursor: an event id, not an object of B's
                continue
            theirs_ids = tenants["ids"][kind] if kind else [tenants["b_organisation_id"]]
            for theirs_id in theirs_ids:
                query = {**required, name: theirs_id}
                theirs = client.request(method, filled, params=query)
                nowhere = client.request(method, filled, params={**query, name: str(uuid.uuid4())})
                context = (who, path, name, theirs.status_code, theirs.text[:300])
                assert theirs.status_code < 500, context
                assert theirs.status_code == nowhere.status_code, context
                if theirs.headers["content-type"].startswith("application/"):
                    assert theirs.content == nowhere.content or theirs.json() == nowhere.json(), context
                for b_id in tenants["b_ids"]:
                    assert b_id not in theirs.text, context
                checked += 1
    assert checked >= 6, checked
