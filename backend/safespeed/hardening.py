"""The request-hardening stack around the application, installed by `create_app()` through `install()`.

Outermost first: the trusted proxy's X-Forwarded-Proto/-For (so that HSTS and the login rate limit
see the real scheme and client, and nobody else can claim them), the security headers (on every
response, the 413 and depth refusals included), the body size limit, the JSON depth limit."""

from __future__ import annotations

import json
import re

from fastapi import FastAPI
from starlette.types import ASGIApp, Receive, Scope, Send
from uvicorn.middleware.proxy_headers import ProxyHeadersMiddleware

from .settings import Settings
from .web import BodySizeLimit, SecurityHeaders, replaying

# The deepest a real request goes is ~5 (vessel → seat_rows → row → position → value); 32 leaves room
# for clients' wrappers while refusing the bracket bombs that exhaust the parser.
MAX_JSON_DEPTH = 32
# The largest valid body (100 seat rows of 5 members, particulars, options) has about 600 object members, and
# the hostile-input tests send 1,000 rows to see them refused at seat_rows;
# 75,000 unknown keys in 1 MB took pydantic 1.6 s to list, for a 6.6 MB answer.
MAX_JSON_MEMBERS = 20_000
_TOKENS = re.compile(rb'"(?:[^"\\]|\\.)*"|[\[\]{}:]', re.DOTALL)


def json_shape(body: bytes) -> tuple[int, int]:
    """Deepest nesting of brackets and the number of object members (colons), both outside string
    literals, in one pass (the body need not be valid JSON)."""
    depth = deepest = members = 0
    for match in _TOKENS.finditer(body):
        token = match.group()
        if token in (b"[", b"{"):
            depth += 1
            deepest = max(deepest, depth)
        elif token in (b"]", b"}"):
            depth -= 1
        elif token == b":":
            members += 1
    return deepest, members


def json_depth(body: bytes) -> int:
    return json_shape(body)[0]


async def _send_problem(send: Send, status: int, title: str, detail: str, field: str, message: str, allowed: str,
                        code: str = "invalid", params: dict | None = None) -> None:
    problem = {"type": "/problems/invalid-input", "title": title, "status": status, "detail": detail,
               "errors": [{"field": field, "message": message, "allowed": allowed, "code": code, "params": params or {}}]}
    encoded = json.dumps(problem).encode()
    await send({"type": "http.response.start", "status": status, "headers": [
        (b"content-type", b"application/problem+json"), (b"content-length", str(len(encoded)).encode())]})
    await send({"type": "http.response.body", "body": encoded})


class NoNulInUrl:
    """400 for a NUL character in the path or query: no id, number or option has one, and PostgreSQL
    cannot even compare text containing it (a 500 otherwise)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            for where, raw in (("path", scope.get("raw_path") or scope["path"].encode()), ("query", scope.get("query_string", b""))):
                if b"%00" in raw or b"\x00" in raw or (where == "path" and "\x00" in scope["path"]):
                    await _send_problem(send, 400, "Bad Request", f"The {where} contains a NUL character.",
                                        where, "NUL characters are not allowed", "text without U+0000",
                                        "invalid_format", {"forbidden": "U+0000"})
                    return
        await self.app(scope, receive, send)


class JsonDepthLimit:
    """400 problem+json, naming the body and the allowed depth, for JSON nested deeper than max_depth."""

    def __init__(self, app: ASGIApp, max_depth: int = MAX_JSON_DEPTH) -> None:
        self.app = app
        self.max_depth = max_depth

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["method"] in ("GET", "HEAD", "OPTIONS", "DELETE"):
            await self.app(scope, receive, send)
            return
        content_type = dict(scope.get("headers", [])).get(b"content-type", b"").split(b";")[0].strip().lower()
        if not (content_type == b"application/json" or content_type.endswith(b"+json")):
            await self.app(scope, receive, send)
            return
        # The body size limit runs outside this one, so what is buffered here is bounded.
        chunks: list[bytes] = []
        while True:
            message = await receive()
            if message["type"] != "http.request":
                break
            chunks.append(message.get("body", b""))
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        depth, members = json_shape(body)
        if depth > self.max_depth:
            allowed = f"at most {self.max_depth} levels of nesting"
            await _send_problem(send, 400, "Bad Request", f"The JSON body is nested too deeply ({allowed}).",
                                "body", "JSON nested too deeply", allowed, "too_long", {"max_depth": self.max_depth})
            return
        if members > MAX_JSON_MEMBERS:
            allowed = f"at most {MAX_JSON_MEMBERS} object members"
            await _send_problem(send, 422, "Unprocessable Content", f"The JSON body has too many members ({allowed}).",
                                "body", "too many object members", allowed, "too_long", {"max_members": MAX_JSON_MEMBERS})
            return
        await self.app(scope, replaying(body, receive), send)


def install(app: FastAPI, settings: Settings, api_prefix: str) -> None:
    # add_middleware wraps what is there, so the innermost goes first.
    app.add_middleware(JsonDepthLimit)
    app.add_middleware(NoNulInUrl)
    app.add_middleware(BodySizeLimit, max_bytes=settings.max_request_body_bytes)
    app.add_middleware(SecurityHeaders, api_prefix=api_prefix)
    if settings.forwarded_allow_ips:
        app.add_middleware(ProxyHeadersMiddleware, trusted_hosts=settings.forwarded_allow_ips)
