"""FastAPI dependencies for who is calling: `current_principal` (401 without a valid session cookie
or bearer token; 403 when a cookie request changes state without the CSRF header)."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request
from sqlalchemy.orm import Session

from ..db import get_db
from ..problems import Problem
from ..settings import Settings
from .principal import Principal
from .security import same_secret
from .service import principal_from_session, principal_from_token

SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
CSRF_HEADER = "X-CSRF-Token"


async def get_app_settings(request: Request) -> Settings:
    # async: FastAPI runs a plain `def` dependency in the thread pool, a costly hop for an attribute read.
    return request.app.state.settings


DbSession = Annotated[Session, Depends(get_db)]
AppSettings = Annotated[Settings, Depends(get_app_settings)]


def _unauthorized(detail: str) -> Problem:
    return Problem(401, "Unauthorized", detail, headers={"WWW-Authenticate": 'Bearer realm="safespeed"'})


def current_principal(request: Request, db: DbSession, settings: AppSettings) -> Principal:
    authorization = request.headers.get("Authorization")
    if authorization is not None:
        scheme, _, token = authorization.partition(" ")
        if scheme.lower() != "bearer" or not token.strip():
            raise _unauthorized("Use 'Authorization: Bearer <token>'.")
        principal = principal_from_token(db, token.strip())
        if principal is None:
            raise _unauthorized("The token is unknown or revoked.")
        return principal
    session_token = request.cookies.get(settings.session_cookie_name)
    if not session_token:
        raise _unauthorized("Log in or send a bearer token.")
    principal = principal_from_session(db, settings, session_token)
    if principal is None:
        raise _unauthorized("The session has expired; log in again.")
    if request.method not in SAFE_METHODS:
        sent = request.headers.get(CSRF_HEADER, "")
        if not sent or not same_secret(sent, principal.csrf_token or ""):
            raise Problem(403, "Forbidden", f"Missing or wrong {CSRF_HEADER} header.")
    return principal


CurrentPrincipal = Annotated[Principal, Depends(current_principal)]
