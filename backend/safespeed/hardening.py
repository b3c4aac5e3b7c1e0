"""The request-hardening stack around the application, installed by `create_app()` through `install()`.

Outermost first: the trusted proxy's X-Forwarded-Proto/-For (so that HSTS and the login rate limit
see the real scheme and client, and nobody else can claim them), the security headers (on every
response, the refusals included), and the request limits (NUL in the URL, one Content-Type, body
size, JSON depth) in one layer that reads the body once."""

from __future__ import annotations

import json
import re

from fastapi import FastAPI
from starlette.types import ASGIApp, Receive, Scope, Send
from uvicorn.middleware.proxy_headers import ProxyHeadersMiddleware

from .settings import Settings
from .web import SecurityHeaders, replaying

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


def json_shape_if_near(body: bytes, max_depth: int, max_members: int) -> tuple[int, int] | None:
    """json_shape() of a body that might pass a limit; None for one that cannot: brackets and colons
    counted anywhere (strings included) bound the depth and the members from above, and counting is
    C-fast where the scan is Python (a tenth of a small POST's CPU)."""
    if body.count(b"{") + body.count(b"[") <= max_depth and body.count(b":") <= max_members:
        return None
    return json_shape(body)


async def _send_plain_problem(send: Send, status: int, title: str, detail: str) -> None:
    encoded = json.dumps({"type": "about:blank", "title": title, "status": status, "detail": detail}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/problem+json"),
                (b"content-length", str(len(encoded)).encode()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": encoded})


async def _send_problem(
    send: Send,
    status: int,
    title: str,
    detail: str,
    field: str,
    message: str,
    allowed: str,
    code: str = "invalid",
    params: dict | None = None,
) -> None:
    problem = {
        "type": "/problems/invalid-input",
        "title": title,
        "status": status,
        "detail": detail,
        "errors": [{"field": field, "message": message, "allowed": allowed, "code": code, "params": params or {}}],
    }
    encoded = json.dumps(problem).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/problem+json"),
                (b"content-length", str(len(encoded)).encode()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": encoded})


class RequestLimits:
    """The one layer that looks at a request before the application, reading its head once and its
    body at most once:
    - 400 for a NUL character in the path or query: no id, number or option has one, and PostgreSQL
      cannot even compare text containing it (a 500 otherwise);
    - 400 for more than one Content-Type header: layers that read different ones of two disagree
      about what the body is;
    - 413 for a body over max_bytes, whether it says its length or streams chunked;
    - 400 for a body nested deeper than max_depth, whatever its Content-Type says (a bracket bomb
      exhausts the JSON parser's recursion; no body of this API is anything but JSON), and 422 for
      one of more than MAX_JSON_MEMBERS object members.
    The body, once read, is handed on whole. `uploads`: POST paths (regular expressions) whose bodies are
    files, not JSON (a recording or forecast upload): a limit of their own, and a body that states its length
    within it is passed on as it streams — never buffered or scanned here, so a 50 MB upload does not
    hold the event loop."""

    def __init__(
        self,
        app: ASGIApp,
        max_bytes: int,
        max_depth: int = MAX_JSON_DEPTH,
        uploads: tuple[tuple[re.Pattern[str], int], ...] = (),
    ) -> None:
        self.app = app
        self.max_bytes = max_bytes
        self.max_depth = max_depth
        self.uploads = uploads

    def _upload_limit(self, scope: Scope) -> int | None:
        if scope.get("method") == "POST":
            for pattern, limit in self.uploads:
                if pattern.match(scope["path"]):
                    return limit
        return None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for where, raw in (
            ("path", scope.get("raw_path") or scope["path"].encode()),
            ("query", scope.get("query_string", b"")),
        ):
            if b"%00" in raw or b"\x00" in raw or (where == "path" and "\x00" in scope["path"]):
                await _send_problem(
                    send,
                    400,
                    "Bad Request",
                    f"The {where} contains a NUL character.",
                    where,
                    "NUL characters are not allowed",
                    "text without U+0000",
                    "invalid_format",
                    {"forbidden": "U+0000"},
                )
                return
        content_types = declared = 0
        length: bytes | None = None
        for name, value in scope["headers"]:
            if name == b"content-type":
                content_types += 1
            elif name == b"content-length":
                declared += 1
                length = value
            elif name == b"transfer-encoding":
                declared += 1
        if content_types > 1:
            await _send_problem(
                send,
                400,
                "Bad Request",
                "The request has more than one Content-Type header.",
                "Content-Type",
                "more than one Content-Type header",
                "one Content-Type header",
                "invalid",
                {"max_count": 1},
            )
            return
        if not declared or length == b"0":  # no body
            await self.app(scope, receive, send)
            return
        upload_limit = self._upload_limit(scope)
        max_bytes = self.max_bytes if upload_limit is None else upload_limit
        too_large = f"The request body is limited to {max_bytes} bytes."
        if length is not None and (not length.isdigit() or int(length) > max_bytes):
            await _send_plain_problem(send, 413, "Content Too Large", too_large)
            return
        if upload_limit is not None and length is not None:  # the server holds it to its declared length
            await self.app(scope, receive, send)
            return
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":  # the client went away: let the app see it
                await self.app(scope, replaying(b"".join(chunks), receive), send)
                return
            chunks.append(message.get("body", b""))
            size += len(chunks[-1])
            if size > max_bytes:
                await _send_plain_problem(send, 413, "Content Too Large", too_large)
                return
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        if upload_limit is not None:  # a file, not JSON
            await self.app(scope, replaying(body, receive), send)
            return
        depth, members = json_shape_if_near(body, self.max_depth, MAX_JSON_MEMBERS) or (0, 0)
        if depth > self.max_depth:
            allowed = f"at most {self.max_depth} levels of nesting"
            await _send_problem(
                send,
                400,
                "Bad Request",
                f"The JSON body is nested too deeply ({allowed}).",
                "body",
                "JSON nested too deeply",
                allowed,
                "too_long",
                {"max_depth": self.max_depth},
            )
            return
        if members > MAX_JSON_MEMBERS:
            allowed = f"at most {MAX_JSON_MEMBERS} object members"
            await _send_problem(
                send,
                422,
                "Unprocessable Content",
                f"The JSON body has too many members ({allowed}).",
                "body",
                "too many object members",
                allowed,
                "too_long",
                {"max_members": MAX_JSON_MEMBERS},
            )
            return
        await self.app(scope, replaying(body, receive), send)


def install(
    app: FastAPI, settings: Settings, api_prefix: str, uploads: tuple[tuple[re.Pattern[str], int], ...]
) -> None:
    """`uploads`: the paths whose bodies may be larger than settings.max_request_body_bytes, and their
    limits (the app names them: they are its routes')."""
    # add_middleware wraps what is there, so the innermost goes first.
    app.add_middleware(RequestLimits, max_bytes=settings.max_request_body_bytes, uploads=uploads)
    app.add_middleware(SecurityHeaders, api_prefix=api_prefix)
    if settings.forwarded_allow_ips:
        app.add_middleware(ProxyHeadersMiddleware, trusted_hosts=settings.forwarded_allow_ips)
