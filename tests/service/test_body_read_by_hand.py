"""A body read by hand (api_types.json_body, the estimate's: cached by its bytes) is refused exactly
as FastAPI refuses the same model declared as the body: same status, same problem, for every way a
body can be wrong, and documented the same in the OpenAPI document."""

from __future__ import annotations

import json

import pytest
from fastapi import APIRouter, FastAPI, Request
from fastapi.testclient import TestClient

from safespeed.api_types import json_body
from safespeed.problems import PROBLEM_RESPONSES, install_handlers
from safespeed.routing import AuthorisedFirstRoute
from safespeed.vessels.schemas import EstimateChartRequest
from tests.conftest import exship1_vessel_body

ESTIMATE = {k: v for k, v in exship1_vessel_body().items() if k in ("particulars", "seat_rows")}
JSON = "application/json"


def _apps(app: FastAPI | None = None, *, declared: bool = True) -> TestClient:
    app = app or FastAPI()
    install_handlers(app)
    router = APIRouter(route_class=AuthorisedFirstRoute)
    validate, documented = json_body(EstimateChartRequest)

    if declared:

        @router.post("/declared")
        async def declared_body(body: EstimateChartRequest) -> dict:
            return body.model_dump(mode="json")

    @router.post("/by-hand", openapi_extra=documented)
    async def by_hand(request: Request) -> dict:
        return validate(request, await request.body()).model_dump(mode="json")

    app.include_router(router, responses=PROBLEM_RESPONSES)  # as the application includes its routers
    return TestClient(app)


def _json(value) -> bytes:
    return json.dumps(value).encode()


CASES = {
    "valid": (_json(ESTIMATE), JSON),
    "valid, charset": (_json(ESTIMATE), "application/json; charset=utf-8"),
    "valid, +json": (_json(ESTIMATE), "application/vnd.safespeed+json"),
    "valid, upper case": (_json(ESTIMATE), "Application/JSON"),
    "valid, no content type": (_json(ESTIMATE), None),
    "valid, text/plain": (_json(ESTIMATE), "text/plain"),
    "empty": (b"", JSON),
    "empty, no content type": (b"", None),
    "malformed": (b'{"particulars": ', JSON),
    "byte-order mark": (b"\xef\xbb\xbf" + _json(ESTIMATE), JSON),
    "not text": (b"\xd5\x8b\xb8\x08\xff\xfe", JSON),
    "a list": (b"[1, 2]", JSON),
    "a string": (b'"not JSON"', JSON),
    "null": (b"null", JSON),
    "no seat rows": (_json({**ESTIMATE, "seat_rows": []}), JSON),
    "a number as text": (_json({**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "lpp_m": "20"}}), JSON),
    "out of range": (_json({**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "lpp_m": 400.0}}), JSON),
    "unknown field": (_json({**ESTIMATE, "surplus": 1}), JSON),
    "NUL in a label": (_json({**ESTIMATE, "seat_rows": [{**ESTIMATE["seat_rows"][0], "label": "a\x00b"}]}), JSON),
    "missing particulars": (_json({"seat_rows": ESTIMATE["seat_rows"]}), JSON),
}


@pytest.mark.parametrize("case", CASES)
def test_a_body_read_by_hand_is_answered_as_the_same_body_declared(case):
    client = _apps()
    body, content_type = CASES[case]
    headers = {} if content_type is None else {"Content-Type": content_type}
    declared = client.post("/declared", content=body, headers=headers)
    by_hand = client.post("/by-hand", content=body, headers=headers)
    assert (by_hand.status_code, by_hand.headers["content-type"]) == (declared.status_code, declared.headers["content-type"])
    assert by_hand.json() == declared.json()
    if case.startswith("valid,") and content_type in (None, "text/plain"):
        assert declared.status_code == 422  # not JSON by its Content-Type: never decoded
    elif case.startswith("valid"):
        assert declared.status_code == 200


def test_a_body_read_by_hand_is_documented_as_the_same_body_declared():
    from safespeed.app import _App

    declared = _apps().app.openapi()
    by_hand = _apps(_App(), declared=False).app.openapi()
    assert by_hand["paths"]["/by-hand"]["post"]["requestBody"] == declared["paths"]["/declared"]["post"]["requestBody"]
    assert by_hand["components"]["schemas"] == declared["components"]["schemas"]
    assert "EstimateChartRequest" in by_hand["components"]["schemas"]
