"""SPA serving: deep links get index.html, built files are served as such, and the API's own paths
are never answered by the app (unknown ones keep the API's 404 problem+json)."""

from __future__ import annotations

import logging
from pathlib import Path

from fastapi import FastAPI
from fastapi.testclient import TestClient

from safespeed import spa
from safespeed.problems import install_handlers


def _app(build: Path) -> FastAPI:
    app = FastAPI()
    install_handlers(app)

    @app.get("/api/v1/ping")
    def ping() -> dict:
        return {"pong": True}

    @app.get("/healthz")
    def healthz() -> dict:
        return {"status": "ok"}

    spa.install(app, build)
    return app


def _build(tmp_path: Path) -> Path:
    build = tmp_path / "app"
    (build / "assets").mkdir(parents=True)
    (build / "index.html").write_text("<!doctype html><title>app</title>")
    (build / "assets" / "index-abc.js").write_text("console.log(1)")
    (tmp_path / "secret.txt").write_text("outside")
    return build


def test_deep_links_get_index_html(tmp_path: Path) -> None:
    client = TestClient(_app(_build(tmp_path)))
    for path in ("/", "/vessels/123", "/verify/JCI-2026-000001", "/review"):
        r = client.get(path)
        assert r.status_code == 200, path
        assert "<title>app</title>" in r.text
        assert r.headers["cache-control"] == "no-cache"
        assert "script-src 'self'" in r.headers["content-security-policy"]


def test_built_assets_are_served_and_cached(tmp_path: Path) -> None:
    client = TestClient(_app(_build(tmp_path)))
    r = client.get("/assets/index-abc.js")
    assert r.status_code == 200 and r.text == "console.log(1)"
    assert "immutable" in r.headers["cache-control"]
    assert client.get("/assets/missing.js").status_code == 404


def test_api_paths_are_never_shadowed(tmp_path: Path) -> None:
    client = TestClient(_app(_build(tmp_path)))
    assert client.get("/api/v1/ping").json() == {"pong": True}
    assert client.get("/healthz").json() == {"status": "ok"}
    for path in ("/api/v1/nothing", "/api", "/readyz"):
        r = client.get(path)
        assert r.status_code == 404, path
        assert r.headers["content-type"].startswith("application/problem+json"), path
    assert client.post("/api/v1/nothing").status_code == 404


def test_no_path_escapes_the_build(tmp_path: Path) -> None:
    client = TestClient(_app(_build(tmp_path)))
    r = client.get("/..%2Fsecret.txt")
    assert "outside" not in r.text


def test_missing_build_leaves_the_api_and_says_so(tmp_path: Path, caplog) -> None:
    with caplog.at_level(logging.WARNING, logger="safespeed.spa"):
        client = TestClient(_app(tmp_path / "not-built"))
    assert "browser app not built" in caplog.text
    assert client.get("/api/v1/ping").json() == {"pong": True}
    assert client.get("/vessels/1").status_code == 404


def test_the_service_serves_the_app() -> None:
    from safespeed.app import EXTENSION_MODULES

    assert "safespeed.spa" in EXTENSION_MODULES
