"""Field types shared by the request and response schemas of every domain."""

from __future__ import annotations

from typing import Annotated, Any, Generic, TypeVar

from fastapi import Request
from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel, ConfigDict, Field, Strict, TypeAdapter, ValidationError, field_validator
from pydantic_core import PydanticCustomError

# Strict: "20" is not a number here (a safety record must not guess); NaN and ±Infinity are refused.
FiniteFloat = Annotated[float, Strict(), Field(allow_inf_nan=False)]
WholeNumber = Annotated[int, Strict()]

T = TypeVar("T")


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


class PageParams(BaseModel):
    limit: int = Field(default=50, ge=1, le=200)
    offset: int = Field(default=0, ge=0, le=1_000_000_000)
