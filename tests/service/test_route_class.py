"""The route class of every API router (safespeed.routing.AuthorisedFirstRoute): an async endpoint that
takes only the Request and answers a Response is called directly, one that declares anything more goes
through FastAPI's handling, and so does one that relies on FastAPI serialising what it returns."""

from __future__ import annotations

from fastapi import APIRouter, Depends, FastAPI, Request, Response
from fastapi.testclient import TestClient

from safespeed.problems import Problem, install_handlers
from safespeed.routing import AuthorisedFirstRoute


def _client(router: APIRouter) -> TestClient:
    app = FastAPI()
    install_handlers(app)
    app.include_router(router)
    return TestClient(app)


def test_a_request_only_endpoint_is_called_directly_and_its_problems_are_still_problems():
    router = APIRouter(route_class=AuthorisedFirstRoute)

    @router.get("/plain/{name}")
    async def plain(request: Request) -> Response:
        if request.path_params["name"] == "missing":
            raise Problem(404, "Not Found", "no such name")
        return Response(request.path_params["name"].encode(), media_type="text/plain")

    route = router.routes[0]
    assert route.get_route_handler() is plain
    client = _client(router)
    assert client.get("/plain/abc").text == "abc"
    missing = client.get("/plain/missing")
    assert missing.status_code == 404 and missing.headers["content-type"] == "application/problem+json"
    assert missing.json()["detail"] == "no such name"


def test_an_endpoint_with_anything_more_goes_through_fastapi():
    router = APIRouter(route_class=AuthorisedFirstRoute)
    seen: list[str] = []

    async def dependency(request: Request) -> None:
        seen.append(request.url.path)

    @router.get("/with-dependency", dependencies=[Depends(dependency)])
    async def with_dependency(request: Request) -> Response:
        return Response(b"ok")

    @router.get("/with-parameter")
    async def with_parameter(request: Request, q: int) -> Response:
        return Response(str(q).encode())

    def blocking(request: Request) -> Response:  # a sync endpoint keeps FastAPI's worker thread
        return Response(b"ok")

    router.add_api_route("/blocking", blocking)
    assert all(route.get_route_handler() is not route.endpoint for route in router.routes)
    client = _client(router)
    assert client.get("/with-dependency").text == "ok" and seen == ["/with-dependency"]
    assert client.get("/with-parameter", params={"q": 3}).text == "3"
    assert client.get("/with-parameter", params={"q": "x"}).status_code == 422
    assert client.get("/blocking").text == "ok"


def test_a_request_only_endpoint_that_answers_anything_but_a_response_goes_through_fastapi():
    router = APIRouter(route_class=AuthorisedFirstRoute)

    @router.get("/dict")
    async def answers_a_dict(request: Request) -> dict:
        return {"served": "by FastAPI's serialisation, which a direct call would skip"}

    assert router.routes[0].get_route_handler() is not answers_a_dict
    assert _client(router).get("/dict").json() == {
        "served": "by FastAPI's serialisation, which a direct call would skip"
    }
