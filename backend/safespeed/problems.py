"""RFC 9457 problem details: every error the API gives is application/problem+json with, where
input is at fault, the field (dotted path, list indices as segments: `seat_rows.2.position.value`),
a message and the allowed range."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.exc import DataError, DBAPIError, IntegrityError, OperationalError
from sqlalchemy.exc import TimeoutError as PoolTimeoutError
from starlette.exceptions import HTTPException as StarletteHTTPException

from .method.errors import InvalidInput

PROBLEM_MEDIA_TYPE = "application/problem+json"
log = logging.getLogger("safespeed.problems")


@dataclass
class FieldError:
    field: str
    message: str
    allowed: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {"field": self.field, "message": self.message, "allowed": self.allowed}


@dataclass
class Problem(Exception):
    status: int
    title: str
    detail: str | None = None
    errors: list[FieldError] = field(default_factory=list)
    headers: dict[str, str] | None = None

    def body(self) -> dict[str, Any]:
        body: dict[str, Any] = {
            "type": "about:blank" if not self.errors else "/problems/invalid-input",
            "title": self.title,
            "status": self.status,
            "detail": self.detail,
        }
        if self.errors:
            body["errors"] = [e.as_dict() for e in self.errors]
        return body


class FieldErrorOut(BaseModel):
    field: str
    message: str
    allowed: str | None = None


class ProblemOut(BaseModel):
    """An error as the API sends it (application/problem+json), documented so clients and the
    schemathesis run check every error body too."""

    type: str
    title: str
    status: int
    detail: str | None = None
    errors: list[FieldErrorOut] | None = None


_PROBLEM_CONTENT = {PROBLEM_MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/ProblemOut"}}}
# Every API operation may answer these; "422" here also replaces FastAPI's default validation schema.
PROBLEM_RESPONSES: dict[int | str, dict[str, Any]] = {
    status: {"description": description, "model": ProblemOut, "content": _PROBLEM_CONTENT}
    for status, description in (
        (400, "Bad request (e.g. JSON nested too deeply, NUL in the URL)"), (401, "Not authenticated"),
        (403, "Not allowed (role, CSRF)"), (404, "Not found, or not yours"), (409, "Conflict with the current state"),
        (412, "If-Match is stale"), (413, "Body too large"), (422, "Invalid input, at the field"),
        (428, "If-Match required"), (429, "Too many failed logins"), (503, "Database unavailable"),
    )
}


def not_found(what: str = "resource") -> Problem:
    return Problem(404, "Not Found", f"No such {what}.")


def forbidden(detail: str) -> Problem:
    return Problem(403, "Forbidden", detail)


def conflict(detail: str) -> Problem:
    return Problem(409, "Conflict", detail)


def invalid(field_path: str, message: str, allowed: str | None = None) -> Problem:
    return Problem(422, "Unprocessable Content", message, [FieldError(field_path, message, allowed)])


def problem_response(problem: Problem) -> JSONResponse:
    return JSONResponse(problem.body(), status_code=problem.status, media_type=PROBLEM_MEDIA_TYPE, headers=problem.headers)


# Bodies and query strings are named by their own fields: `particulars.lpp_m`, not `body.particulars.lpp_m`.
_LOCATION_PREFIXES = {"body", "query", "path", "header", "cookie"}


def _field_path(loc: tuple[Any, ...], error_type: str = "") -> str:
    parts = list(loc)
    if parts and parts[0] in _LOCATION_PREFIXES:
        parts = parts[1:]
    # A union adds its member's tag (e.g. "list[constrained-float]") to the location; our field names are
    # identifiers. The last part of an unknown field is the client's own spelling, kept as sent.
    keep_last = error_type == "extra_forbidden"
    parts = [p for i, p in enumerate(parts) if not isinstance(p, str) or p.isidentifier() or (keep_last and i == len(parts) - 1)]
    return ".".join(str(p) for p in parts) or "body"


_ALLOWED_BY_TYPE = {
    "finite_number": "a finite number",
    "float_type": "a finite number",
    "float_parsing": "a finite number",
    "int_type": "a whole number",
    "int_parsing": "a whole number",
    "int_from_float": "a whole number",
    "string_type": "a string",
    "bool_type": "true or false",
    "extra_forbidden": "no such field",
    "missing": "required",
}


def _allowed(error: dict[str, Any]) -> str | None:
    """The allowed range or kind of value, in the words the field errors use everywhere."""
    ctx = error.get("ctx") or {}
    bounds = [f"{symbol} {ctx[key]}" for key, symbol in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")) if key in ctx]
    if bounds:
        return " and ".join(bounds)
    kind = error.get("type", "")
    if kind == "literal_error" and "expected" in ctx:
        return f"one of {ctx['expected']}"
    if kind == "too_short":
        return f"at least {ctx.get('min_length')}"
    if kind == "too_long":
        return f"at most {ctx.get('max_length')}"
    if kind == "string_too_short":
        return f"at least {ctx.get('min_length')} characters"
    if kind == "string_too_long":
        return f"at most {ctx.get('max_length')} characters"
    if kind == "string_pattern_mismatch":
        return f"matching {ctx.get('pattern')}"
    return _ALLOWED_BY_TYPE.get(kind, ctx.get("allowed"))


def validation_problem(errors: list[dict[str, Any]]) -> Problem:
    field_errors = [FieldError(_field_path(tuple(e.get("loc", ())), e.get("type", "")), e.get("msg", "invalid"), _allowed(e)) for e in errors]
    detail = "; ".join(f"{e.field}: {e.message}" for e in field_errors[:5])
    return Problem(422, "Unprocessable Content", detail, field_errors)


def invalid_input_problem(exc: InvalidInput, field_names: dict[str, str] | None = None) -> Problem:
    """The engine's InvalidInput as a 422 naming the API field (engine parameter names mapped)."""
    name = (field_names or {}).get(exc.parameter, exc.parameter)
    value = exc.value if isinstance(exc.value, (int, float, str)) else str(exc.value)
    return invalid(name, f"{name}={value!r} is invalid", exc.allowed)


def install_handlers(app: FastAPI) -> None:
    @app.exception_handler(Problem)
    async def _problem(_request: Request, exc: Problem) -> JSONResponse:
        return problem_response(exc)

    @app.exception_handler(RequestValidationError)
    async def _validation(_request: Request, exc: RequestValidationError) -> JSONResponse:
        return problem_response(validation_problem(list(exc.errors())))

    @app.exception_handler(InvalidInput)
    async def _invalid_input(_request: Request, exc: InvalidInput) -> JSONResponse:
        return problem_response(invalid_input_problem(exc))

    @app.exception_handler(StarletteHTTPException)
    async def _http(_request: Request, exc: StarletteHTTPException) -> JSONResponse:
        titles = {404: "Not Found", 405: "Method Not Allowed", 401: "Unauthorized", 403: "Forbidden", 413: "Content Too Large"}
        return problem_response(
            Problem(exc.status_code, titles.get(exc.status_code, "Error"), str(exc.detail), headers=getattr(exc, "headers", None))
        )

    @app.exception_handler(OperationalError)
    async def _db_down(_request: Request, exc: OperationalError) -> JSONResponse:
        log.warning("database unavailable: %s", exc.orig)
        return problem_response(
            Problem(503, "Service Unavailable", "The database is unavailable; try again shortly.", headers={"Retry-After": "5"})
        )

    @app.exception_handler(PoolTimeoutError)
    async def _pool_exhausted(_request: Request, exc: PoolTimeoutError) -> JSONResponse:
        log.warning("no database connection free: %s", exc)
        return problem_response(
            Problem(503, "Service Unavailable", "The service is busy; try again shortly.", headers={"Retry-After": "2"})
        )

    @app.exception_handler(IntegrityError)
    async def _integrity(_request: Request, exc: IntegrityError) -> JSONResponse:
        # A uniqueness race the service's own checks could not see (two requests at once).
        log.info("integrity conflict: %s", exc.orig)
        return problem_response(Problem(409, "Conflict", "A concurrent change conflicted with this one; reload and retry."))

    @app.exception_handler(DataError)
    async def _data(_request: Request, exc: DataError) -> JSONResponse:
        # Input the schemas let through but the database cannot hold (e.g. NUL in a path parameter).
        log.info("database refused a value: %s", exc.orig)
        return problem_response(Problem(422, "Unprocessable Content", "A value in the request cannot be stored or searched for."))

    @app.exception_handler(DBAPIError)
    async def _db_error(_request: Request, exc: DBAPIError) -> JSONResponse:
        if exc.connection_invalidated:
            return problem_response(
                Problem(503, "Service Unavailable", "The database connection was lost; try again.", headers={"Retry-After": "5"})
            )
        log.exception("database error")
        return problem_response(Problem(500, "Internal Server Error", "A database error occurred."))
