"""FastAPI dependencies for who is calling: `current_principal` (401 without a valid session cookie
or bearer token; 403 when a cookie request changes state without the CSRF header)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated

from fastapi import Depends, Request
from sqlalchemy.orm import Session

from ..db import get_db, utcnow
from ..problems import Problem
from ..reads import Reads
from ..settings import Settings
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

SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
CSRF_HEADER = "X-CSRF-Token"


async def get_app_settings(request: Request) -> Settings:
    # async: FastAPI runs a plain `def` dependency in the thread pool, a costly hop for an attribute read.
    return request.app.state.settings


DbSession = Annotated[Session, Depends(get_db)]
AppSettings = Annotated[Settings, Depends(get_app_settings)]


def _unauthorized(detail: str) -> Problem:
    return Problem(401, "Unauthorized", detail, headers={"WWW-Authenticate": 'Bearer realm="safespeed"'})


async def _principal(
    reads: Reads, settings: Settings, authorization: str | None, session_token: str | None, method: str, csrf: str
) -> Principal:
    if authorization is not None:
        scheme, _, token = authorization.partition(" ")
        if scheme.lower() != "bearer" or not token.strip():
            raise _unauthorized("Use 'Authorization: Bearer <token>'.")
        row = await reads.first(TOKEN_PRINCIPAL, **token_lookup_params(token.strip()))
        if row is None:
            raise _unauthorized("The token is unknown or revoked.")
        principal, touch = token_principal(row)
        if touch:  # at most once a TOKEN_LAST_USED_RESOLUTION: the only write a read makes
            await reads.execute(TOKEN_TOUCH, token_id=principal.token_id, now=utcnow())
        return principal
    if not session_token:
        raise _unauthorized("Log in or send a bearer token.")
    row = await reads.first(SESSION_PRINCIPAL, **token_lookup_params(session_token))
    user = session_principal(row, settings, session_token)
    if user is None:
        raise _unauthorized("The session has expired; log in again.")
    if method not in SAFE_METHODS:
        if not csrf or not same_secret(csrf, user.csrf_token or ""):
            raise Problem(403, "Forbidden", f"Missing or wrong {CSRF_HEADER} header.")
    return user


async def current_principal(request: Request) -> Principal:
    """On the event loop: one read (safespeed/reads.py), no ORM session, and no sub-dependencies (each
    costs FastAPI's dependency machinery on every request). The first of a repeated header counts
    (Starlette's reading, which every layer uses)."""
    settings = request.app.state.settings
    headers = request.headers
    return await _principal(
        request.app.state.reads,
        settings,
        headers.get("Authorization"),
        request.cookies.get(settings.session_cookie_name),
        request.method,
        headers.get(CSRF_HEADER, ""),
    )


CurrentPrincipal = Annotated[Principal, Depends(current_principal)]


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
LoggedInUser = _requiring(lambda p: p.user_id is not None, "An API token has no password.")
