"""RFC 9457 problem details: every error the API gives is application/problem+json with, where
input is at fault, the field (dotted path, list indices as segments: `seat_rows.2.position.value`),
a message and the allowed range."""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass
from typing import Any, Literal, get_args

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.exc import DataError, DBAPIError, IntegrityError, OperationalError
from sqlalchemy.exc import TimeoutError as PoolTimeoutError
from starlette.exceptions import HTTPException as StarletteHTTPException

from .analysis.parse import RecordingErrorCode
from .forecast_codes import ForecastErrorCode
from .method.errors import InvalidInput

PROBLEM_MEDIA_TYPE = "application/problem+json"
log = logging.getLogger("safespeed.problems")


ErrorCode = Literal[
    "required",
    "out_of_range",
    "too_short",
    "too_long",
    "invalid_type",
    "invalid_format",
    "not_one_of",
    "duplicate",
    "not_ascending",
    "unknown_field",
    "method_domain",
    "invalid",
    "exclusive",
    RecordingErrorCode,
    ForecastErrorCode,
]
"""What is wrong with a field, stable for clients to translate (docs/contract.md lists each code's params;
the `file_…` codes are a recording's, from safespeed.analysis; the `forecast_…` and `provider_…` codes a
forecast's, from safespeed.forecast_codes);
`message` and `allowed` say the same in English words."""
ERROR_CODES: tuple[str, ...] = get_args(ErrorCode)
MAX_FIELD_ERRORS = 50
"""A 422 names at most this many fields (a body of 75,000 unknown keys got a 6.6 MB answer)."""


@dataclass
class FieldError:
    field: str
    message: str
    allowed: str | None = None
    code: str = "invalid"
    params: dict[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.code not in ERROR_CODES:
            raise ValueError(f"unknown field error code {self.code!r}")

    def as_dict(self) -> dict[str, Any]:
        return {
            "field": self.field,
            "message": self.message,
            "allowed": self.allowed,
            "code": self.code,
            "params": self.params,
        }


@dataclass
class Problem(Exception):
    status: int
    title: str
    detail: str | None = None
    errors: list[FieldError] = dataclasses.field(default_factory=list)
    headers: dict[str, str] | None = None

    def body(self) -> dict[str, Any]:
        body: dict[str, Any] = {
            # A server-side failure that names its cause in errors[] (the forecast provider's 503) is no invalid input.
            "type": "/problems/invalid-input" if self.errors and self.status < 500 else "about:blank",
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
    code: ErrorCode = "invalid"
    params: dict[str, Any] = {}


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
        (400, "Bad request (e.g. JSON nested too deeply, NUL in the URL)"),
        (401, "Not authenticated"),
        (403, "Not allowed (role, CSRF)"),
        (404, "Not found, or not yours"),
        (409, "Conflict with the current state"),
        (412, "If-Match is stale"),
        (413, "Body too large"),
        (422, "Invalid input, at the field"),
        (428, "If-Match required"),
        (429, "Too many failed logins"),
        (503, "Database unavailable"),
    )
}


def not_found(what: str = "resource") -> Problem:
    return Problem(404, "Not Found", f"No such {what}.")


def forbidden(detail: str) -> Problem:
    return Problem(403, "Forbidden", detail)


def conflict(detail: str) -> Problem:
    return Problem(409, "Conflict", detail)


def busy(detail: str, retry_after_s: int) -> Problem:
    """429: come back later (this principal's organisation has as much work queued as it may)."""
    return Problem(429, "Too Many Requests", detail, headers={"Retry-After": str(retry_after_s)})


def invalid(
    field_path: str,
    message: str,
    allowed: str | None = None,
    code: str = "invalid",
    params: dict[str, Any] | None = None,
) -> Problem:
    return Problem(
        422, "Unprocessable Content", message, [FieldError(field_path, message, allowed, code, params or {})]
    )


def problem_response(problem: Problem) -> JSONResponse:
    return JSONResponse(
        problem.body(), status_code=problem.status, media_type=PROBLEM_MEDIA_TYPE, headers=problem.headers
    )


# Bodies and query strings are named by their own fields: `particulars.lpp_m`, not `body.particulars.lpp_m`.
_LOCATION_PREFIXES = {"body", "query", "path", "header", "cookie"}


def _field_path(loc: tuple[Any, ...], error_type: str = "") -> str:
    parts = list(loc)
    if parts and parts[0] in _LOCATION_PREFIXES:
        parts = parts[1:]
    # A union adds its member's tag (e.g. "list[constrained-float]") to the location; our field names are
    # identifiers. The last part of an unknown field is the client's own spelling, kept as sent.
    keep_last = error_type == "extra_forbidden"
    parts = [
        p
        for i, p in enumerate(parts)
        if not isinstance(p, str) or p.isidentifier() or (keep_last and i == len(parts) - 1)
    ]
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
    bounds = [
        f"{symbol} {ctx[key]}" for key, symbol in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")) if key in ctx
    ]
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


_TYPE_NAMES = {
    "float": "number",
    "finite_number": "number",
    "int": "integer",
    "string": "string",
    "bool": "boolean",
    "list": "array",
    "tuple": "array",
    "set": "array",
    "dict": "object",
    "model": "object",
    "model_attributes": "object",
    "bytes": "string",
}
_FORMATS = {
    "uuid": "uuid",
    "datetime": "date-time",
    "date": "date",
    "time": "time",
    "timedelta": "duration",
    "url": "url",
    "json": "json",
    "value_error": None,
}


def _json_number(value: Any) -> Any:
    """A bound as JSON can carry it (pydantic's ctx may hold Decimals, enums or other objects)."""
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int):
        return value
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    return number if math.isfinite(number) else str(value)


def _expected_values(expected: str) -> list[str]:
    """pydantic's "'ja' or 'en'" / "'a', 'b' or 'c'" as ["ja", "en"] / ["a", "b", "c"]."""
    parts = [p for chunk in str(expected).split(" or ") for p in chunk.split(", ")]
    return [p.strip().strip("'\"") for p in parts if p.strip()]


def _code_and_params(error: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """The stable code and its parameters for one pydantic error."""
    kind = error.get("type", "")
    ctx = error.get("ctx") or {}
    if kind == "missing":
        return "required", {}
    if kind == "extra_forbidden":
        return "unknown_field", {}
    bounds = {key: _json_number(ctx[key]) for key in ("gt", "ge", "lt", "le") if key in ctx}
    if bounds:
        return "out_of_range", bounds
    if kind in ("too_short", "string_too_short"):
        return "too_short", {"min_length": _json_number(ctx.get("min_length"))}
    if kind in ("too_long", "string_too_long"):
        return "too_long", {"max_length": _json_number(ctx.get("max_length"))}
    if kind in ("literal_error", "enum", "union_tag_invalid"):
        return "not_one_of", {"allowed": _expected_values(ctx.get("expected", ctx.get("expected_tags", "")))}
    if kind == "string_pattern_mismatch":
        return "invalid_format", {"pattern": str(ctx.get("pattern"))}
    if kind == "finite_number":
        return "invalid_type", {"type": "number"}
    head, _, tail = kind.partition("_")
    if tail in ("type", "parsing", "from_float", "from_datetime", "from_date", "invalid") or kind.endswith("_parsing"):
        if head in _TYPE_NAMES:
            return "invalid_type", {"type": _TYPE_NAMES[head]}
        if _FORMATS.get(head):
            return "invalid_format", {"format": _FORMATS[head]}
    if kind.startswith(("datetime", "date_", "time_", "uuid", "url", "json")):
        return "invalid_format", {"format": _FORMATS.get(kind.split("_")[0], kind.split("_")[0])}
    return "invalid", {}


def _limited(field_errors: list[FieldError], total: int) -> tuple[list[FieldError], str]:
    shown = field_errors[:MAX_FIELD_ERRORS]
    detail = "; ".join(f"{e.field}: {e.message}" for e in shown[:5])
    if total > len(shown):
        detail += f" (and {total - len(shown)} more errors; at most {MAX_FIELD_ERRORS} are listed)"
    return shown, detail


# Where hardening.AuthorisedFirstRoute leaves a body's JSON decoding failure (position, reason) for the
# handler of the body's validation error, which then names the body.
MALFORMED_JSON = "safespeed.malformed_json"


def malformed_json_problem(position: int, reason: str) -> Problem:
    message = f"the body is not valid JSON ({reason} at character {position})"
    error = FieldError("body", message, "a JSON document", "invalid_format", {"position": position})
    return Problem(422, "Unprocessable Content", f"body: {message}", [error])


def validation_problem(errors: list[dict[str, Any]]) -> Problem:
    field_errors = []
    for e in errors[:MAX_FIELD_ERRORS]:
        code, params = _code_and_params(e)
        message = e.get("msg", "invalid")
        if len(message) > 200:  # pydantic quotes long inputs in some messages
            message = message[:199] + "…"
        field_errors.append(
            FieldError(_field_path(tuple(e.get("loc", ())), e.get("type", "")), message, _allowed(e), code, params)
        )
    shown, detail = _limited(field_errors, len(errors))
    return Problem(422, "Unprocessable Content", detail, shown)


# Engine parameters that are also API field names. Any other name the engine raises about (accel_g,
# n_encounters, search_from_kn, …) is internal: the 422 names the request as a whole instead.
PUBLIC_ENGINE_NAMES = frozenset(
    {
        "ss",
        "speed_kn",
        "hs_m",
        "t1_s",
        "lpp_m",
        "beam_m",
        "deadrise_deg",
        "service_speed_kn",
        "min_speed_kn",
        "lcg_ss",
        "bands_m",
        "threshold_g",
        "route_length_km",
        "mode",
        "mitigation",
        "crossing_speed_kn",
        "seat_rows",
    }
)


def _printable_value(value: Any) -> str | None:
    """The offending value when it is one number or a short string; never numpy's array text."""
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, (int, float)):
        return f"{value:g}" if isinstance(value, float) else str(value)
    if isinstance(value, str) and len(value) <= 40:
        return repr(value)
    try:
        import numpy as np

        array = np.asarray(value, dtype=float)
        if array.size == 1:
            return f"{float(array.reshape(-1)[0]):g}"
    except (TypeError, ValueError):
        pass
    return None


def invalid_input_problem(exc: InvalidInput, field_names: dict[str, str] | None = None) -> Problem:
    """The engine's InvalidInput as a 422 naming the API field (engine parameter names mapped)."""
    name = (field_names or {}).get(exc.parameter)
    if name is None and exc.parameter in PUBLIC_ENGINE_NAMES:
        name = exc.parameter
    if name is None:
        message = "these inputs lie outside what the method can compute"
        return invalid("body", message, "inputs inside the method's domain (see docs/method.md)", "method_domain", {})
    value = _printable_value(exc.value)
    message = f"{name}={value} is invalid" if value is not None else f"{name} is invalid"
    if exc.bounds:
        return invalid(name, message, exc.allowed, "out_of_range", dict(exc.bounds))
    code = "not_ascending" if "ascending" in (exc.allowed or "") else "method_domain"
    return invalid(name, message, exc.allowed, code, {})


def install_handlers(app: FastAPI) -> None:
    @app.exception_handler(Problem)
    async def _problem(_request: Request, exc: Problem) -> JSONResponse:
        return problem_response(exc)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        malformed = request.scope.get(MALFORMED_JSON)
        if malformed is not None:
            return problem_response(malformed_json_problem(*malformed))
        return problem_response(validation_problem(list(exc.errors())))

    @app.exception_handler(InvalidInput)
    async def _invalid_input(_request: Request, exc: InvalidInput) -> JSONResponse:
        return problem_response(invalid_input_problem(exc))

    @app.exception_handler(StarletteHTTPException)
    async def _http(_request: Request, exc: StarletteHTTPException) -> JSONResponse:
        titles = {
            404: "Not Found",
            405: "Method Not Allowed",
            401: "Unauthorized",
            403: "Forbidden",
            413: "Content Too Large",
        }
        return problem_response(
            Problem(
                exc.status_code,
                titles.get(exc.status_code, "Error"),
                str(exc.detail),
                headers=getattr(exc, "headers", None),
            )
        )

    @app.exception_handler(OperationalError)
    async def _db_down(_request: Request, exc: OperationalError) -> JSONResponse:
        log.warning("database unavailable: %s", exc.orig)
        return problem_response(
            Problem(
                503,
                "Service Unavailable",
                "The database is unavailable; try again shortly.",
                headers={"Retry-After": "5"},
            )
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
        return problem_response(
            Problem(409, "Conflict", "A concurrent change conflicted with this one; reload and retry.")
        )

    @app.exception_handler(DataError)
    async def _data(_request: Request, exc: DataError) -> JSONResponse:
        # Input the schemas let through but the database cannot hold (e.g. NUL in a path parameter).
        log.info("database refused a value: %s", exc.orig)
        return problem_response(
            Problem(422, "Unprocessable Content", "A value in the request cannot be stored or searched for.")
        )

    @app.exception_handler(DBAPIError)
    async def _db_error(_request: Request, exc: DBAPIError) -> JSONResponse:
        if exc.connection_invalidated:
            return problem_response(
                Problem(
                    503,
                    "Service Unavailable",
                    "The database connection was lost; try again.",
                    headers={"Retry-After": "5"},
                )
            )
        log.exception("database error")
        return problem_response(Problem(500, "Internal Server Error", "A database error occurred."))
