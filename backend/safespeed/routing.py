"""The route class of every API router (a kernel module: domains import it, it imports no domain)."""

from __future__ import annotations

import inspect
import json
import typing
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
    """The route class of every API router.
    - FastAPI decodes a JSON body before it runs a route's dependencies, so malformed JSON got a 422
      ahead of the 401/403 of authentication and roles, even with no credentials at all; here the
      decoding failure waits for the body's validation.
    - An async endpoint that takes only the Request and answers a Response (the polled routes, which
      read their inputs by hand) is called as Starlette calls an endpoint: FastAPI's per-request
      work for parameters, dependencies and serialisation has nothing to do for it, and cost a
      tenth of a warm chart's CPU."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        if _takes_the_request_only(self):
            return self.endpoint
        handler = super().get_route_handler()
        if self.body_field is None:  # nothing to decode (the polled GETs): no second Request per call
            return handler

        async def authorised_first(request: Request) -> Response:
            return await handler(_JsonLaterRequest(request.scope, request.receive, request._send))

        return authorised_first


def _takes_the_request_only(route: APIRoute) -> bool:
    """An async endpoint of one parameter, the Request, with no dependencies, declared to return a
    Response (one that returns anything else needs FastAPI's serialisation)."""
    dependant = route.dependant
    if dependant.request_param_name is None or dependant.dependencies:
        return False
    if len(inspect.signature(route.endpoint).parameters) != 1 or not inspect.iscoroutinefunction(route.endpoint):
        return False
    answers = typing.get_type_hints(route.endpoint).get("return")
    return isinstance(answers, type) and issubclass(answers, Response)
