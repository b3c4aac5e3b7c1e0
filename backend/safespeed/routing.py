"""The route class of every API router (a kernel module: domains import it, it imports no domain)."""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

from fastapi.routing import APIRoute
from starlette.requests import Request
from starlette.responses import Response

from .problems import MALFORMED_JSON


class _JsonLaterRequest(Request):
    async def json(self) -> Any:
        try:
            return await super().json()
        except json.JSONDecodeError as exc:
            self.scope[MALFORMED_JSON] = (exc.pos, exc.msg)
            # An exact str, which no request model takes (a marker object would pass as a model of optional
            # fields: FastAPI validates bodies with from_attributes), so the body's validation fails.
            return "not JSON"


class AuthorisedFirstRoute(APIRoute):
    """The route class of every API router. FastAPI decodes a JSON body before it runs a route's
    dependencies, so malformed JSON got a 422 ahead of the 401/403 of authentication and roles, even
    with no credentials at all; here the decoding failure waits for the body's validation."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()
        if self.body_field is None:  # nothing to decode (the polled GETs): no second Request per call
            return handler

        async def authorised_first(request: Request) -> Response:
            return await handler(_JsonLaterRequest(request.scope, request.receive, request._send))

        return authorised_first
