"""Field types shared by the request and response schemas of every domain."""

from __future__ import annotations

import email.message
import json
from collections.abc import Callable
from typing import Annotated, Any, Generic, TypeVar

from fastapi import HTTPException, Request
from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel, ConfigDict, Field, Strict, TypeAdapter, ValidationError, field_validator
from pydantic_core import PydanticCustomError

from .problems import MALFORMED_JSON

# Strict: "20" is not a number here (a safety record must not guess); NaN and ±Infinity are refused.
FiniteFloat = Annotated[float, Strict(), Field(allow_inf_nan=False)]
WholeNumber = Annotated[int, Strict()]

T = TypeVar("T")
M = TypeVar("M", bound=BaseModel)


def file_response(media_type: str, description: str) -> dict[str, Any]:
    """A response whose body is a file (a PDF, an upload as it was; a page as text), typed so that
    generated clients read it as bytes (or text) instead of dropping the response."""
    schema = {"type": "string"} if media_type.startswith("text/") else {"type": "string", "format": "binary"}
    return {"content": {media_type: {"schema": schema}}, "description": description}


class RequestModel(BaseModel):
    """Request bodies: unknown fields are an error (a typo must not silently fall back to a default)."""

    model_config = ConfigDict(extra="forbid")

    @field_validator("*", mode="after")
    @classmethod
    def _no_nul_characters(cls, value: Any) -> Any:
        # PostgreSQL cannot store U+0000 in text (a 500 otherwise); refuse it at the field, on every backend.
        if isinstance(value, str) and "\x00" in value:
            raise PydanticCustomError(
                "nul_character", "NUL characters are not allowed", {"allowed": "text without U+0000"}
            )
        return value


class ResponseModel(BaseModel):
    """An engine output as the API answers it. Unknown fields are an error, so that the OpenAPI
    document (additionalProperties: false) cannot fall behind what the engine writes: a field added or
    renamed without its schema fails the response-model tests and the schemathesis run. A field's
    docstring is its description in the document."""

    model_config = ConfigDict(extra="forbid", use_attribute_docstrings=True)


Flags = Annotated[
    list[str],
    Field(
        description="envelope flag codes (docs/method.md): the method has no data here, the number is an extrapolation"
    ),
]


class WarningOut(ResponseModel):
    """An envelope flag in words, with the input it is about."""

    field: str
    code: str
    message: str
    message_ja: str


class Page(BaseModel, Generic[T]):
    items: list[T]
    total: int
    limit: int
    offset: int


def query_model(model: type[BaseModel]):
    """A dependency reading a route's optional query parameters into `model` in one validation, and
    the OpenAPI parameters that document them. For routes polled without a query string (the chart):
    FastAPI's per-parameter handling costs about 25 µs a declared parameter on every request, present
    or not; here an empty query string costs nothing. Errors are FastAPI's own (422, loc "query")."""

    async def read(request: Request) -> BaseModel | None:
        if not request.scope["query_string"]:
            return None
        try:
            return model.model_validate(dict(request.query_params))
        except ValidationError as exc:
            raise RequestValidationError(
                [{**error, "loc": ("query", *error["loc"])} for error in exc.errors(include_url=False)]
            ) from None

    schema = model.model_json_schema()
    parameters = [
        {
            "name": name,
            "in": "query",
            "required": False,
            "schema": {k: v for k, v in field.items() if k != "description"},
            **({"description": field["description"]} if "description" in field else {}),
        }
        for name, field in schema["properties"].items()
    ]
    return read, {"parameters": parameters}


def path_parameter(name: str, type_: Any, description: str):
    """A reader of one path parameter by hand, and its OpenAPI parameter: for the polled route, whose
    declared parameters FastAPI would solve on every request. Errors are FastAPI's own (422, loc "path")."""
    adapter = TypeAdapter(type_)

    def read(request: Request) -> Any:
        value = request.path_params[name]
        try:
            return adapter.validate_python(value)
        except ValidationError as exc:
            raise RequestValidationError(
                [{**error, "loc": ("path", name, *error["loc"])} for error in exc.errors(include_url=False)]
            ) from None

    parameter = {
        "name": name,
        "in": "path",
        "required": True,
        "schema": adapter.json_schema(),
        "description": description,
    }
    return read, parameter


HAND_READ_BODIES: dict[str, type[BaseModel]] = {}
"""The request models of bodies read by json_body(): the OpenAPI document's components hold their
schemas as if the routes had declared them (app._App.openapi)."""


def is_json(request: Request) -> bool:
    """The body is JSON by its Content-Type (application/json or */*+json), as FastAPI reads it; no
    Content-Type is not JSON (FastAPI's strict content type)."""
    content_type = request.headers.get("content-type")
    if content_type == "application/json":
        return True
    if not content_type:
        return False
    message = email.message.Message()
    message["content-type"] = content_type
    subtype = message.get_content_subtype()
    return message.get_content_maintype() == "application" and (subtype == "json" or subtype.endswith("+json"))


def json_body(model: type[M]) -> tuple[Callable[[Request, bytes], M], dict[str, Any]]:
    """A validator of a route's JSON body read by hand into `model`, and the OpenAPI requestBody that
    documents it: for a route that answers from a cache keyed by the raw body, so that a hit costs no
    decoding and no validation (FastAPI validates a declared body on every request). Errors are
    FastAPI's own: a missing body, a body that is not JSON by its Content-Type, malformed JSON (the
    handler names the position, as for declared bodies), bytes that are not text (400) and field
    errors at ("body", ...)."""
    adapter = TypeAdapter(model)
    HAND_READ_BODIES[model.__name__] = model

    def validate(request: Request, raw: bytes) -> M:
        if not raw:
            raise RequestValidationError(
                [{"type": "missing", "loc": ("body",), "msg": "Field required", "input": None}]
            )
        value: Any = raw
        if is_json(request):
            try:
                value = json.loads(raw)
            except json.JSONDecodeError as exc:
                request.scope[MALFORMED_JSON] = (exc.pos, exc.msg)
                raise RequestValidationError([]) from None
            except UnicodeDecodeError:
                raise HTTPException(400, "There was an error parsing the body") from None
        try:
            return adapter.validate_python(value, from_attributes=True)
        except ValidationError as exc:
            raise RequestValidationError(
                [{**error, "loc": ("body", *error["loc"])} for error in exc.errors(include_url=False)]
            ) from None

    schema = {"$ref": f"#/components/schemas/{model.__name__}"}
    return validate, {"requestBody": {"content": {"application/json": {"schema": schema}}, "required": True}}


class PageParams(BaseModel):
    limit: int = Field(default=50, ge=1, le=200)
    offset: int = Field(default=0, ge=0, le=1_000_000_000)
