"""Serves the browser app (built by `npm run build` in frontend/ into static/app/) at `/`.

Any GET outside the API that names no built file gets index.html, so deep links such as
/vessels/<id> or /verify/<number> load the app, which routes them itself. The API, /healthz and
/readyz are never answered here: their unknown paths keep the API's own 404/405 problem+json."""

from __future__ import annotations

import logging
from pathlib import Path

from fastapi import FastAPI
from starlette.requests import Request
from starlette.responses import FileResponse, Response
from starlette.routing import Match, Route
from starlette.types import Scope

log = logging.getLogger("safespeed.spa")

BUILD_DIR = Path(__file__).resolve().parent / "static" / "app"
RESERVED_PATHS = ("/healthz", "/readyz")

# Vite names built assets by content hash, so they can be cached for good; index.html must not be,
# or a browser would keep asking for the hashes of an old build.
IMMUTABLE = "public, max-age=31536000, immutable"
NO_CACHE = "no-cache"
# Plotly injects <style> elements and inline styles; scripts come only from this origin.
CONTENT_SECURITY_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; "
    "font-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'; "
    "frame-ancestors 'none'"
)


def is_reserved(path: str) -> bool:
    # rstrip: the router's slash redirect tries "/readyz/" too, which must not reach the app either.
    return path == "/api" or path.startswith("/api/") or path.rstrip("/") in RESERVED_PATHS


class _AppRoute(Route):
    """A catch-all that declines reserved paths outright (Match.NONE, not a 405 partial match)."""

    def matches(self, scope: Scope) -> tuple[Match, Scope]:
        if scope["type"] == "http" and is_reserved(scope.get("path", "")):
            return Match.NONE, {}
        return super().matches(scope)


def _file_in(root: Path, relative: str) -> Path | None:
    """The built file at `relative`, or None; never a path outside root."""
    if not relative:
        return None
    candidate = (root / relative).resolve()
    if root not in candidate.parents or not candidate.is_file():
        return None
    return candidate


def install(app: FastAPI, directory: Path = BUILD_DIR) -> bool:
    """Adds the app's catch-all route last. Without a build, logs it and leaves the API alone."""
    root = directory.resolve()
    index = root / "index.html"
    if not index.is_file():
        log.warning("browser app not built (%s missing): serving the API only; `make install` builds it", index)
        return False

    async def serve(request: Request) -> Response:
        relative = request.path_params["path"]
        found = _file_in(root, relative)
        headers = {"Content-Security-Policy": CONTENT_SECURITY_POLICY}
        if found is not None:
            cache = IMMUTABLE if relative.startswith("assets/") else NO_CACHE
            return FileResponse(found, headers={**headers, "Cache-Control": cache})
        if relative.startswith("assets/"):
            # A missing asset must fail as such, not come back as HTML the browser cannot run.
            return Response("Not Found", status_code=404, media_type="text/plain")
        return FileResponse(index, headers={**headers, "Cache-Control": NO_CACHE})

    app.router.routes.append(_AppRoute("/{path:path}", serve, methods=["GET"], include_in_schema=False))
    log.info("serving the browser app from %s", root)
    return True
