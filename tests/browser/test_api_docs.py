"""/api/docs in Chromium: swagger-ui renders the OpenAPI document from this origin only (the pinned
swagger-ui-dist package, served by the app), under a CSP that its own page does not violate."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from playwright.sync_api import expect

pytestmark = pytest.mark.browser
PINNED = json.loads((Path(__file__).resolve().parents[2] / "frontend" / "package.json").read_text())["dependencies"]["swagger-ui-dist"]


def test_api_docs_render_from_this_origin_under_a_csp(page, server) -> None:
    requested: list[str] = []
    console: list[str] = []
    page.on("request", lambda r: requested.append(r.url))
    page.on("console", lambda m: console.append(m.text) if m.type == "error" else None)
    response = page.goto(f"{server.url}/api/docs")
    csp = response.headers["content-security-policy"]
    assert "script-src 'self'" in csp and "default-src 'none'" in csp and "frame-ancestors 'none'" in csp
    expect(page.locator(".swagger-ui .info .title")).to_contain_text("safespeed")
    expect(page.locator(".opblock-tag-section").first).to_be_visible()
    assert requested and all(url.startswith(server.url) or url.startswith("data:") for url in requested), requested
    assert f"{server.url}/api/v1/openapi.json" in requested
    assert not [c for c in console if "Content Security Policy" in c], console
    # The served bundle is the pinned package's own file.
    bundle = page.request.get(f"{server.url}/api/docs/assets/swagger-ui-bundle.js")
    assert bundle.status == 200 and bundle.headers["content-type"].startswith("text/javascript")
    installed = Path(__file__).resolve().parents[2] / "frontend" / "node_modules" / "swagger-ui-dist"
    assert json.loads((installed / "package.json").read_text())["version"] == PINNED
    assert bundle.body() == (installed / "swagger-ui-bundle.js").read_bytes()
    assert page.request.get(f"{server.url}/api/docs/assets/..%2Fsettings.py").status == 404
