"""Schemathesis against /api/v1/openapi.json, in-process (ASGI), on SQLite and PostgreSQL: every
operation, as an operator administrator (cookie + CSRF), an editor token (bearer) and a JCI reviewer
(cookie + CSRF), with valid and invalid data. No answer is a 5xx, and every answer matches the
schema documented for its status. Path ids point at real seeded objects, so that the handlers behind
the 404 are fuzzed too.

Bounded for CI: FUZZ_EXAMPLES examples per operation and principal, derandomised (the same cases on
every run), no shrinking. SAFESPEED_FUZZ_EXAMPLES raises it for a longer local run.

The engine's outputs (chart, estimates, briefing, validation) have closed schemas (their response
models forbid unknown fields), so the check is real only if real 2xx bodies reach it: each engine
operation must get some as the operator, and a body with a field renamed must fail the same check."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import dataclass

import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from schemathesis.checks import not_a_server_error
from schemathesis.core.failures import FailureGroup
from schemathesis.core.transport import Response
from schemathesis.generation import GenerationMode
from schemathesis.specs.openapi.checks import response_schema_conformance

from safespeed.app import create_app
from safespeed.db import migrate
from tests.conftest import TEST_PASSWORD, exship1_vessel_body, private_postgres_database, service_settings

FUZZ_EXAMPLES = int(os.environ.get("SAFESPEED_FUZZ_EXAMPLES", "12"))
API = "/api/v1"
PRINCIPALS = ("operator_cookie", "editor_token", "reviewer_cookie")
# The engine's outputs: the operator must get real 200 bodies of each for the schema check to mean anything.
ENGINE_OPERATIONS = {
    ("GET", f"{API}/vessels/{{vessel_id}}/chart"),
    ("POST", f"{API}/estimate/chart"),
    ("POST", f"{API}/estimate/acceleration"),
    ("POST", f"{API}/estimate/limit-speed"),
    ("GET", f"{API}/vessels/{{vessel_id}}/briefing"),
    ("GET", f"{API}/validation"),
}


def _operations() -> list[tuple[str, str]]:
    # The spec alone: an app on an unused SQLite URL never opens it.
    spec = create_app(service_settings("sqlite:///unused-fuzz.db")).openapi()
    return [(m.upper(), p) for p, item in spec["paths"].items() for m in item if m in ("get", "post", "put", "patch", "delete")]


@dataclass
class Target:
    app: object
    schema: object
    client: TestClient
    auth: dict[str, dict]
    ids: dict[str, str]


def _login(client: TestClient, email: str) -> dict:
    response = client.post(f"{API}/auth/login", json={"email": email, "password": TEST_PASSWORD})
    assert response.status_code == 200, response.text
    client.cookies.clear()  # else the next login would end this session (rotation)
    return {"cookies": {"safespeed_session": response.cookies["safespeed_session"]},
            "headers": {"X-CSRF-Token": response.json()["csrf_token"]}}


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def target(request, tmp_path_factory) -> Iterator[Target]:
    from safespeed.accounts.service import create_organisation, create_token, create_user

    if request.param == "sqlite":
        url = f"sqlite:///{tmp_path_factory.mktemp('fuzz') / 'fuzz.db'}"
        yield from _target(url, create_organisation, create_user, create_token)
    else:
        with private_postgres_database() as url:
            yield from _target(url, create_organisation, create_user, create_token)


def _target(url, create_organisation, create_user, create_token) -> Iterator[Target]:
    settings_ = service_settings(url, login_max_failures_per_email=10_000, login_max_failures_per_client=10_000)
    migrate(settings_)
    app = create_app(settings_)
    with app.state.session_factory() as db:
        operator = create_organisation(db, "Fuzz Ferry", "operator")
        inspector = create_organisation(db, "Fuzz JCI", "inspector")
        create_user(db, operator, "admin@fuzz.example", "org_admin", TEST_PASSWORD)
        create_user(db, inspector, "reviewer@fuzz.example", "reviewer", TEST_PASSWORD)
        _, secret = create_token(db, None, operator, "fuzz editor", "editor")
        db.commit()
    client = TestClient(app)
    auth = {
        "operator_cookie": _login(client, "admin@fuzz.example"),
        "editor_token": {"cookies": {}, "headers": {"Authorization": f"Bearer {secret}"}},
        "reviewer_cookie": _login(client, "reviewer@fuzz.example"),
    }
    admin = auth["operator_cookie"]
    draft = client.post(f"{API}/vessels", json=exship1_vessel_body(), **admin).json()
    submitted = client.post(f"{API}/vessels", json=exship1_vessel_body(name="Submitted"), **admin).json()
    submission = client.post(f"{API}/vessels/{submitted['id']}/submissions", json={}, **admin).json()
    approved = client.post(f"{API}/submissions/{submission['id']}/approve", json={}, **auth["reviewer_cookie"]).json()
    ids = {"vessel_id": draft["id"], "submission_id": submission["id"], "number": approved["approval"]["number"]}
    schema = schemathesis.openapi.from_asgi(f"{API}/openapi.json", app)
    yield Target(app, schema, client, auth, ids)
    client.close()
    app.state.engine.dispose()


def _fixed_path_parameters(target: Target, method: str, path: str) -> dict[str, object]:
    fixed = {}
    for name in ("vessel_id", "submission_id", "number"):
        if "{" + name + "}" not in path:
            continue
        if name == "number" and "/revisions/" in path:
            fixed[name] = 1
        elif not (method == "DELETE" and name == "vessel_id"):  # deleting the seeded vessel would end the run
            fixed[name] = target.ids[name]
    return fixed  # {token_id} stays generated: revoking the fuzzing token would end the run too


@pytest.mark.parametrize("principal", PRINCIPALS)
@pytest.mark.parametrize("method, path", _operations())
def test_no_5xx_and_every_response_matches_its_schema(target, principal, method, path):
    operation = target.schema[path][method]
    fixed = _fixed_path_parameters(target, method, path)
    # The document's own examples too (the estimates': a real craft), so that real bodies reach the check.
    strategy = st.one_of(
        operation.as_strategy(GenerationMode.POSITIVE, path_parameters=fixed or None),
        operation.as_strategy(GenerationMode.NEGATIVE, path_parameters=fixed or None),
        *operation.get_strategies_from_examples(path_parameters=fixed or None),
    )
    # Logging in or out ends the session it is sent with; those two get a session of their own.
    session_ending = path in (f"{API}/auth/login", f"{API}/auth/logout") and principal != "editor_token"
    email = "reviewer@fuzz.example" if principal == "reviewer_cookie" else "admin@fuzz.example"
    statuses: list[int] = []

    @settings(max_examples=FUZZ_EXAMPLES, derandomize=True, deadline=None, database=None,
              phases=[Phase.explicit, Phase.generate], suppress_health_check=list(HealthCheck))
    @given(case=strategy)
    def run(case) -> None:
        credentials = _login(target.client, email) if session_ending else target.auth[principal]
        headers = dict(credentials["headers"])
        if method == "PATCH" and "vessel_id" in fixed:
            # Mostly the current ETag, so that the body is what gets examined, not the precondition.
            headers["If-Match"] = target.client.get(f"{API}/vessels/{fixed['vessel_id']}", **target.auth["operator_cookie"]).headers["ETag"]
        response = case.call(headers=headers, cookies=credentials["cookies"])
        statuses.append(response.status_code)
        case.validate_response(response, checks=[not_a_server_error, response_schema_conformance])

    run()
    if (method, path) in ENGINE_OPERATIONS and principal == "operator_cookie":
        assert any(200 <= status < 300 for status in statuses), f"no 2xx body of {method} {path} was checked: {statuses}"


def _valid_requests(target: Target) -> dict[tuple[str, str], dict]:
    """A known-good request per engine operation (what the schema check must pass, before the rename)."""
    vessel = exship1_vessel_body()
    particulars, rows = vessel["particulars"], vessel["seat_rows"]
    fixed = {"path_parameters": {"vessel_id": target.ids["vessel_id"]}}
    return {
        ("GET", f"{API}/vessels/{{vessel_id}}/chart"): {**fixed, "query": {"bands": "0.5,1,2,3"}},
        ("POST", f"{API}/estimate/chart"): {"body": {"particulars": particulars, "seat_rows": rows}},
        ("POST", f"{API}/estimate/acceleration"): {"body": {"particulars": particulars, "ss": [5.0, 7.0], "speed_kn": 30.0, "hs_m": 1.0}},
        ("POST", f"{API}/estimate/limit-speed"): {"body": {"particulars": particulars, "ss": [6.0], "hs_m": [1.0, 2.5]}},
        ("GET", f"{API}/vessels/{{vessel_id}}/briefing"): {**fixed, "query": {"hs": 1.4}},
        ("GET", f"{API}/validation"): {},
    }


def _holds_an_object(value) -> bool:
    return isinstance(value, dict) and bool(value) or isinstance(value, list) and any(_holds_an_object(v) for v in value)


def _renamed_deepest_first_key(value):
    """The document with the first key of its first innermost object renamed (a typo in the engine)."""
    if isinstance(value, list):
        index = next(i for i, inner in enumerate(value) if _holds_an_object(inner))
        return [*value[:index], _renamed_deepest_first_key(value[index]), *value[index + 1:]]
    for key, inner in value.items():
        if isinstance(inner, (dict, list)) and _holds_an_object(inner):
            return {**value, key: _renamed_deepest_first_key(inner)}
    first = next(iter(value))
    return {(f"{first}_renamed" if key == first else key): inner for key, inner in value.items()}


@pytest.mark.parametrize("method, path", sorted(ENGINE_OPERATIONS))
def test_the_schema_check_refuses_a_renamed_field(target, method, path):
    """A real body passes the check; the same body with one field renamed, at the top or deep inside,
    fails it: the engine endpoints' schemas are not `{}`."""
    case = target.schema[path][method].Case(**_valid_requests(target)[(method, path)])
    credentials = target.auth["operator_cookie"]
    response = case.call(headers=dict(credentials["headers"]), cookies=credentials["cookies"])
    assert response.status_code == 200, response.text
    case.validate_response(response, checks=[response_schema_conformance])
    body = json.loads(response.content)
    first = next(iter(body))
    for doctored in (_renamed_deepest_first_key(body), {(f"{first}_renamed" if k == first else k): v for k, v in body.items()}):
        assert doctored != body
        renamed = Response(status_code=200, headers=response.headers, content=json.dumps(doctored).encode(),
                           request=response.request, elapsed=response.elapsed, verify=response.verify)
        with pytest.raises(FailureGroup):
            case.validate_response(renamed, checks=[response_schema_conformance])
