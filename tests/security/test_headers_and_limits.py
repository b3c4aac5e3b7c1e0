"""Response headers (CSP, nosniff, framing, referrer, HSTS only behind TLS) and the request limits
(413 for a big body, 400 for deeply nested JSON), each refusal problem+json and nothing stored."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient

from safespeed.app import create_app
from safespeed.hardening import MAX_JSON_DEPTH, MAX_JSON_MEMBERS, json_depth, json_shape_if_near
from safespeed.spa import BUILD_DIR
from tests.conftest import exship1_vessel_body, service_settings

# Middleware behaviour does not depend on the database; one backend is enough here.
sqlite_only = pytest.mark.parametrize("database", ["sqlite"], indirect=True)

COMMON = {"x-content-type-options": "nosniff", "x-frame-options": "DENY", "referrer-policy": "no-referrer"}


def _assert_common(response) -> None:
    for name, value in COMMON.items():
        assert response.headers.get(name) == value, (response.request.url, name, response.headers)


@sqlite_only
def test_api_responses_are_unframeable_nosniff_uncached(factory):
    client = factory.operator()
    for response in (client.get("/api/v1/me"), client.get("/api/v1/vessels/not-a-uuid"), factory.anonymous().get("/api/v1/me")):
        _assert_common(response)
        assert response.headers["content-security-policy"] == "default-src 'none'; frame-ancestors 'none'"
        assert response.headers["cache-control"] == "no-store"
        assert "strict-transport-security" not in response.headers


@sqlite_only
def test_the_browser_app_has_a_strict_csp(factory):
    assert (BUILD_DIR / "index.html").is_file(), "the browser app is not built; `make install` builds it"
    client = factory.anonymous()
    for path in ("/", "/vessels/some-deep-link"):
        response = client.get(path)
        assert response.status_code == 200 and response.headers["content-type"].startswith("text/html")
        _assert_common(response)
        directives = dict(
            (part.strip().split(" ", 1) + [""])[:2] for part in response.headers["content-security-policy"].split(";")
        )
        assert directives["script-src"] == "'self'", directives  # no inline or eval'd script
        assert directives["frame-ancestors"] == "'none'"
        assert directives["object-src"] == "'none'"
        assert directives["default-src"] == "'self'"


@sqlite_only
def test_hsts_only_behind_tls(settings, session_factory):
    def hsts(app, base_url: str, headers: dict | None = None) -> str | None:
        with TestClient(app, base_url=base_url) as client:
            return client.get("/healthz", headers=headers or {}).headers.get("strict-transport-security")

    app = create_app(settings, session_factory=session_factory)
    assert hsts(app, "http://testserver") is None
    assert hsts(app, "https://testserver") == "max-age=31536000; includeSubDomains"
    # A client that is not a trusted proxy cannot claim TLS for itself.
    assert hsts(app, "http://testserver", {"X-Forwarded-Proto": "https"}) is None
    # The TestClient connects from "testclient"; trusted as the proxy, its X-Forwarded-Proto counts.
    behind_proxy = create_app(
        service_settings(settings.database_url, forwarded_allow_ips="testclient"), session_factory=session_factory
    )
    assert hsts(behind_proxy, "http://testserver", {"X-Forwarded-Proto": "https"}) is not None
    assert hsts(behind_proxy, "http://testserver", {"X-Forwarded-Proto": "http"}) is None


@sqlite_only
def test_a_10_mb_body_is_413_problem_json_and_nothing_is_stored(factory):
    client = factory.operator()
    body = json.dumps(exship1_vessel_body(hull_type_note="x" * 10_000_000)).encode()
    response = client.post("/api/v1/vessels", content=body, headers={"content-type": "application/json"})
    assert response.status_code == 413
    assert response.headers["content-type"] == "application/problem+json"
    assert response.json()["status"] == 413 and "1000000 bytes" in response.json()["detail"]
    _assert_common(response)  # the refusal carries the security headers too

    def chunked():
        for _ in range(160):
            yield b" " * 65536

    streamed = client.post("/api/v1/estimate/chart", content=chunked(), headers={"content-type": "application/json"})
    assert streamed.status_code == 413 and streamed.headers["content-type"] == "application/problem+json"
    assert client.get("/api/v1/vessels").json()["total"] == 0


def _nested(depth: int) -> bytes:
    return b"[" * depth + b"1" + b"]" * depth


@sqlite_only
@pytest.mark.parametrize("path", ["/api/v1/vessels", "/api/v1/estimate/chart", "/api/v1/auth/login", "/api/v1/tokens"])
def test_json_deeper_than_the_limit_is_400_naming_the_body(factory, path):
    client = factory.operator()
    for body in (_nested(MAX_JSON_DEPTH + 1), _nested(200_000), b'{"name":' + _nested(MAX_JSON_DEPTH) + b"}"):
        response = client.post(path, content=body, headers={"content-type": "application/json"})
        assert response.status_code == 400, (path, response.status_code, response.text[:200])
        problem = response.json()
        assert response.headers["content-type"] == "application/problem+json"
        assert problem["errors"] == [
            {"field": "body", "message": "JSON nested too deeply", "allowed": f"at most {MAX_JSON_DEPTH} levels of nesting",
             "code": "too_long", "params": {"max_depth": MAX_JSON_DEPTH}}
        ]
    # At the limit the request reaches the API, which answers with its own validation error.
    within = client.post(path, content=_nested(MAX_JSON_DEPTH), headers={"content-type": "application/json"})
    assert within.status_code == 422, within.text[:200]
    assert client.get("/api/v1/vessels").json()["total"] == 0


def test_the_exact_scan_runs_only_for_a_body_that_might_pass_a_limit():
    assert json_shape_if_near(b'{"a": [1, {"b": 2}]}', MAX_JSON_DEPTH, MAX_JSON_MEMBERS) is None
    in_strings = b'{"label": "' + b"[" * 40 + b'"}'
    assert json_shape_if_near(in_strings, MAX_JSON_DEPTH, MAX_JSON_MEMBERS) == (1, 1)
    assert json_shape_if_near(_nested(MAX_JSON_DEPTH + 1), MAX_JSON_DEPTH, MAX_JSON_MEMBERS)[0] == MAX_JSON_DEPTH + 1
    colons = b'{"label": "' + b":" * (MAX_JSON_MEMBERS + 1) + b'"}'
    assert json_shape_if_near(colons, MAX_JSON_DEPTH, MAX_JSON_MEMBERS) == (1, 1)
    assert json_shape_if_near(_nested(MAX_JSON_DEPTH), MAX_JSON_DEPTH, MAX_JSON_MEMBERS) is None


def test_json_depth_counts_brackets_outside_strings_only():
    assert json_depth(b"{}") == 1
    assert json_depth(b'{"a":[{"b":[1,2]},[3]]}') == 4
    assert json_depth(b'{"label":"[[[[[[[[[[{{{{{{{{\\"[[["}') == 1
    assert json_depth(b'"\\\\"' + b"[[]]") == 2  # an escaped backslash ends its string
    assert json_depth(b"") == 0
    assert json_depth(_nested(MAX_JSON_DEPTH + 1)) == MAX_JSON_DEPTH + 1


@pytest.mark.parametrize("database", ["sqlite", "postgres"], indirect=True)
def test_a_nul_character_in_the_url_is_400_naming_where(factory):
    client = factory.operator()
    for url, where in (("/api/v1/verify/JCI-2026-%00", "path"), ("/api/v1/approvals/%00/revoke", "path"),
                       ("/api/v1/audit?entity_id=a%00b", "query"), ("/api/v1/vessels?archived=%00", "query")):
        response = client.request("POST" if url.endswith("revoke") else "GET", url, json={"reason": "x"})
        assert response.status_code == 400, (url, response.status_code, response.text)
        assert response.json()["errors"] == [{"field": where, "message": "NUL characters are not allowed", "allowed": "text without U+0000",
                                             "code": "invalid_format", "params": {"forbidden": "U+0000"}}]
        _assert_common(response)
    # The same lookups without the NUL answer normally (here: nothing found).
    assert factory.anonymous().get("/api/v1/verify/JCI-2026-000000").status_code == 404
