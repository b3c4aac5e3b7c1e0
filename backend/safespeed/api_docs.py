"""The interactive API documentation at /api/docs: swagger-ui from the pinned swagger-ui-dist package
(frontend/package.json; `npm run build` copies it to static/app/api-docs/), served by the application
itself, never from a CDN, under a Content-Security-Policy that allows this origin's scripts only (the
page's own start-up code is a file too, so no inline script is needed)."""

from __future__ import annotations

import logging
from pathlib import Path

from fastapi import FastAPI
from starlette.responses import FileResponse, HTMLResponse, Response

from .spa import BUILD_DIR

log = logging.getLogger("safespeed.api_docs")

DOCS_PATH = "/api/docs"
ASSETS_PATH = f"{DOCS_PATH}/assets"
ASSETS = {"swagger-ui-bundle.js": "text/javascript", "swagger-ui.css": "text/css"}
CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
    "font-src 'self' data:; connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>safespeed API</title>
<link rel="stylesheet" href="{assets}/swagger-ui.css">
</head>
<body>
<div id="swagger-ui"></div>
<script src="{assets}/swagger-ui-bundle.js"></script>
<script src="{assets}/init.js"></script>
</body>
</html>
"""
INIT_JS = """window.ui = SwaggerUIBundle({{ url: "{openapi_url}", dom_id: "#swagger-ui", deepLinking: true }});
"""


def install(app: FastAPI, directory: Path = BUILD_DIR / "api-docs") -> None:
    """Adds /api/docs and its assets (created with docs_url=None). Without the built assets the page
    says how to build them rather than loading anything from elsewhere."""
    headers = {"Content-Security-Policy": CONTENT_SECURITY_POLICY, "Cache-Control": "no-cache"}
    openapi_url = app.openapi_url

    @app.get(DOCS_PATH, include_in_schema=False)
    async def docs() -> Response:
        if not (directory / "swagger-ui-bundle.js").is_file():
            return HTMLResponse(
                "<p>API docs not built: run <code>make install</code>. The OpenAPI document is at "
                f'<a href="{openapi_url}">{openapi_url}</a>.</p>',
                status_code=503,
                headers=headers,
            )
        return HTMLResponse(PAGE.format(assets=ASSETS_PATH), headers=headers)

    @app.get(f"{ASSETS_PATH}/init.js", include_in_schema=False)
    async def init_js() -> Response:
        return Response(INIT_JS.format(openapi_url=openapi_url), media_type="text/javascript", headers=headers)

    @app.get(ASSETS_PATH + "/{name}", include_in_schema=False)
    async def asset(name: str) -> Response:
        if name not in ASSETS or not (directory / name).is_file():
            return Response("Not Found", status_code=404, media_type="text/plain")
        return FileResponse(directory / name, media_type=ASSETS[name], headers=headers)
