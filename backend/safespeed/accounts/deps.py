"""FastAPI dependencies for who is calling: `current_principal` (401 without a valid session cookie
or bearer token; 403 when a cookie request changes state without the CSRF header)."""

from __future__ import annotations

from collections.abc import Awaitable, Callable
from typing import Annotated, Any, TypeVar

from fastapi import Depends, Request
from fastapi.exceptions import RequestValidationError
from sqlalchemy.orm import Session

from ..db import get_db, get_read_db, utcnow
from ..problems import Problem
from ..reads import Query, Reads, ReadSession
from ..settings import Settings
from . import ratelimit
from .principal import Principal
from .security import same_secret
from .service import (
    SESSION_PRINCIPAL,
    TOKEN_PRINCIPAL,
    TOKEN_TOUCH,
    session_principal,
    token_lookup_params,
    token_principal,
)

T = TypeVar("T")
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
CSRF_HEADER = "X-CSRF-Token"


async def get_app_settings(request: Request) -> Settings:
    # async: FastAPI runs a plain `def` dependency in the thread pool, a costly hop for an attribute read.
    return request.app.state.settings


DbSession = Annotated[Session, Depends(get_db)]
"""The writes' session (sync routes, in a worker thread)."""
ReadDb = Annotated[ReadSession, Depends(get_read_db)]
"""The read routes' session (async, safespeed/reads.py): `await db.run(read, *args)`."""
AppSettings = Annotated[Settings, Depends(get_app_settings)]


def _unauthorized(detail: str) -> Problem:
    return Problem(401, "Unauthorized", detail, headers={"WWW-Authenticate": 'Bearer realm="safespeed"'})


Joined = Callable[[Query], Query]
"""A principal statement (TOKEN_PRINCIPAL or SESSION_PRINCIPAL) with a route's own read joined on, its
columns after the principal's: who is calling and what they read in one round trip (the chart route)."""


async def _principal(
    reads: Reads,
    settings: Settings,
    authorization: str | None,
    session_token: str | None,
    method: str,
    csrf: str,
    joined: Joined | None,
    params: dict[str, Any],
) -> tuple[Principal, tuple[Any, ...]]:
    if authorization is not None:
        scheme, _, token = authorization.partition(" ")
        if scheme.lower() != "bearer" or not token.strip():
            raise _unauthorized("Use 'Authorization: Bearer <token>'.")
        query = TOKEN_PRINCIPAL if joined is None else joined(TOKEN_PRINCIPAL)
        row = await reads.first(query, **token_lookup_params(token.strip()), **params)
        if row is None:
            raise _unauthorized("The token is unknown or revoked.")
        principal, touch = token_principal(row[: TOKEN_PRINCIPAL.width])
        if touch:  # at most once a TOKEN_LAST_USED_RESOLUTION: the only write a read makes
            await reads.execute(TOKEN_TOUCH, token_id=principal.token_id, now=utcnow())
        return principal, row[TOKEN_PRINCIPAL.width :]
    if not session_token:
        raise _unauthorized("Log in or send a bearer token.")
    query = SESSION_PRINCIPAL if joined is None else joined(SESSION_PRINCIPAL)
    row = await reads.first(query, **token_lookup_params(session_token), **params)
    user = session_principal(None if row is None else row[: SESSION_PRINCIPAL.width], settings, session_token)
    if user is None:
        raise _unauthorized("The session has expired; log in again.")
    if method not in SAFE_METHODS:
        if not csrf or not same_secret(csrf, user.csrf_token or ""):
            raise Problem(403, "Forbidden", f"Missing or wrong {CSRF_HEADER} header.")
    assert row is not None
    return user, row[SESSION_PRINCIPAL.width :]


async def principal_with(
    request: Request, joined: Joined | None = None, **params: Any
) -> tuple[Principal, tuple[Any, ...]]:
    """Who is calling (401/403 as current_principal), and the columns `joined` added to the read (empty
    without). On the event loop: one read (safespeed/reads.py), no ORM session. The first of a repeated
    header counts (Starlette's reading, which every layer uses)."""
    settings = request.app.state.settings
    headers = request.headers
    return await _principal(
        request.app.state.reads,
        settings,
        headers.get("Authorization"),
        request.cookies.get(settings.session_cookie_name),
        request.method,
        headers.get(CSRF_HEADER, ""),
        joined,
        params,
    )


async def current_principal(request: Request) -> Principal:
    """principal_with() alone, as a dependency with no sub-dependencies (each costs FastAPI's
    dependency machinery on every request)."""
    return (await principal_with(request))[0]


CurrentPrincipal = Annotated[Principal, Depends(current_principal)]


async def read_by_hand(request: Request, read: Callable[[Request], Awaitable[T]]) -> T:
    """A route's inputs read by `read` rather than declared (the polled routes). Refused inputs are 422
    only for a caller who is let in: authorisation before validation, as with declared parameters."""
    try:
        return await read(request)
    except RequestValidationError:
        await current_principal(request)
        raise


def _requiring(allowed: Callable[[Principal], bool], detail: str):
    """A principal whose role allows an operation, checked in a dependency: before the body is
    validated, so that a caller without the role gets 403 whatever it sends."""

    async def role(principal: CurrentPrincipal) -> Principal:
        if not allowed(principal):
            raise Problem(403, "Forbidden", detail)
        return principal

    return Annotated[Principal, Depends(role)]


VesselEditor = _requiring(
    lambda p: p.can_edit_vessels, "Only an editor of the operating organisation changes its vessels."
)
Reviewer = _requiring(lambda p: p.can_review, "Only a reviewer of the inspection body decides on submissions.")
Administrator = _requiring(
    lambda p: p.can_manage_tokens, "Only an organisation administrator manages API tokens and users."
)
ProviderAdministrator = _requiring(
    lambda p: p.can_choose_forecast_provider,
    "Only an administrator of the operating organisation chooses its forecast provider.",
)
AuditReader = _requiring(lambda p: p.can_read_audit, "Only administrators and reviewers read the audit log.")
LoggedInUser = _requiring(lambda p: p.user_id is not None, "An API token has no password.")


def _rendering(principal: CurrentPrincipal, db: DbSession, settings: AppSettings) -> Principal:
    """A principal allowed one more sheet rendered for its request alone (ratelimit: per user or token,
    across processes; 429 with Retry-After past the limit)."""
    ratelimit.hit(
        db,
        "render",
        f"{principal.token_id or principal.user_id}",
        settings.render_max_requests_per_principal,
        settings.render_window_s,
    )
    return principal


RenderingPrincipal = Annotated[Principal, Depends(_rendering)]
