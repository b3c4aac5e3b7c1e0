from __future__ import annotations

import uuid
from typing import Annotated

from fastapi import APIRouter, Depends, Request, Response, status

from ..api_types import Page, PageParams
from ..method.chart import DEFAULT_YELLOW_RULE
from ..routing import AuthorisedFirstRoute
from . import service
from .deps import Administrator, AppSettings, CurrentPrincipal, DbSession, LoggedInUser, ReadDb
from .models import DEFAULT_TIME_ZONE, Organisation
from .principal import Principal
from .schemas import (
    LoginOut,
    LoginRequest,
    MeOut,
    OrganisationOut,
    OrganisationPatch,
    PasswordChange,
    SessionOut,
    TokenCreate,
    TokenCreated,
    TokenOut,
    UserCreate,
    UserOut,
    UserPatch,
)
from .security import csrf_token_for

router = APIRouter(tags=["accounts"], route_class=AuthorisedFirstRoute)


def me_out(principal: Principal, db=None) -> MeOut:
    org = db.get(Organisation, principal.organisation_id) if db is not None else None
    return MeOut(
        id=principal.user_id,
        email=principal.email,
        role=principal.role,
        organisation=OrganisationOut(
            id=principal.organisation_id,
            name=principal.organisation_name,
            kind=principal.organisation_kind,
            time_zone=org.time_zone if org is not None else DEFAULT_TIME_ZONE,
            yellow_rule=org.yellow_rule if org is not None else DEFAULT_YELLOW_RULE,
        ),
        csrf_token=principal.csrf_token,
        token_id=principal.token_id,
    )


@router.post("/auth/login", response_model=LoginOut)
def login(body: LoginRequest, request: Request, response: Response, db: DbSession, settings: AppSettings) -> LoginOut:
    client = request.client.host if request.client else "unknown"
    old = request.cookies.get(settings.session_cookie_name)
    user, token = service.login(db, settings, body.email, body.password, client, old, body.organisation)
    response.set_cookie(
        settings.session_cookie_name,
        token,
        max_age=settings.session_max_age_s,
        httponly=True,
        secure=settings.cookie_secure,
        samesite="lax",
        path="/",
    )
    principal = service.principal_for_user(user, csrf_token_for(token, settings.secret_key))
    return LoginOut(user=me_out(principal, db), csrf_token=principal.csrf_token or "")


@router.post("/auth/logout", status_code=status.HTTP_204_NO_CONTENT)
def logout(request: Request, principal: CurrentPrincipal, db: DbSession, settings: AppSettings) -> Response:
    token = request.cookies.get(settings.session_cookie_name)
    if token:
        service.logout(db, principal, token)
    response = Response(status_code=status.HTTP_204_NO_CONTENT)
    response.delete_cookie(
        settings.session_cookie_name, path="/", secure=settings.cookie_secure, httponly=True, samesite="lax"
    )
    return response


@router.get("/me", response_model=MeOut)
async def me(principal: CurrentPrincipal, db: ReadDb) -> MeOut:
    return await db.run(lambda session: me_out(principal, session))


def _session_out(db, settings, token: str | None) -> SessionOut:
    principal = service.principal_from_session(db, settings, token) if token else None
    return SessionOut(user=me_out(principal, db) if principal is not None else None)


@router.get("/auth/session", response_model=SessionOut)
async def session(request: Request, db: ReadDb, settings: AppSettings) -> SessionOut:
    """The browser app's start-up check: the logged-in user, or null — 200 either way."""
    return await db.run(_session_out, settings, request.cookies.get(settings.session_cookie_name))


@router.post("/me/password", status_code=status.HTTP_204_NO_CONTENT)
def change_password(
    body: PasswordChange, request: Request, principal: LoggedInUser, db: DbSession, settings: AppSettings
) -> Response:
    """Change one's own password; the user's other sessions end, this one stays. Wrong current passwords
    count with failed logins (429 with Retry-After past the limit)."""
    service.change_password(
        db,
        settings,
        principal,
        request.cookies.get(settings.session_cookie_name),
        body.current_password,
        body.new_password,
        request.client.host if request.client else "unknown",
    )
    return Response(status_code=status.HTTP_204_NO_CONTENT)


@router.patch("/organisation", response_model=OrganisationOut)
def patch_organisation(body: OrganisationPatch, principal: Administrator, db: DbSession) -> OrganisationOut:
    """An organisation administrator sets the time zone of its screens and sheets, and what a yellow
    chart cell means (yellow_rule); the settings left out stay as they are."""
    org = service.update_organisation(db, principal, time_zone=body.time_zone, yellow_rule=body.yellow_rule)
    return OrganisationOut(
        id=org.id, name=org.name, kind=org.kind, time_zone=org.time_zone, yellow_rule=org.yellow_rule
    )


def _token_out(token) -> TokenOut:
    return TokenOut.model_validate(token, from_attributes=True)


def _tokens_page(db, principal, page: PageParams) -> Page[TokenOut]:
    tokens, total = service.list_tokens(db, principal, page.limit, page.offset)
    return Page[TokenOut](items=[_token_out(t) for t in tokens], total=total, limit=page.limit, offset=page.offset)


@router.get("/tokens", response_model=Page[TokenOut])
async def list_tokens(
    principal: CurrentPrincipal, db: ReadDb, page: Annotated[PageParams, Depends()]
) -> Page[TokenOut]:
    return await db.run(_tokens_page, principal, page)


@router.post("/tokens", response_model=TokenCreated, status_code=status.HTTP_201_CREATED)
def create_token(body: TokenCreate, principal: Administrator, db: DbSession) -> TokenCreated:
    service.require_token_admin(principal)
    org = service.organisation_of(db, principal)
    token, secret = service.create_token(db, principal, org, body.name, body.role)
    db.commit()
    return TokenCreated(**_token_out(token).model_dump(), token=secret)


def _token_of(db, principal, token_id: uuid.UUID) -> TokenOut:
    token = service.token_for_principal(db, principal, token_id)
    service.require_token_admin(principal)
    return _token_out(token)


@router.get("/tokens/{token_id}", response_model=TokenOut)
async def get_token(token_id: uuid.UUID, principal: CurrentPrincipal, db: ReadDb) -> TokenOut:
    return await db.run(_token_of, principal, token_id)


@router.delete("/tokens/{token_id}", status_code=status.HTTP_204_NO_CONTENT)
def revoke_token(token_id: uuid.UUID, principal: Administrator, db: DbSession) -> Response:
    service.revoke_token(db, principal, token_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


def _users_page(db, principal, page: PageParams) -> Page[UserOut]:
    users, total = service.list_users(db, principal, page.limit, page.offset)
    items = [UserOut.model_validate(u, from_attributes=True) for u in users]
    return Page[UserOut](items=items, total=total, limit=page.limit, offset=page.offset)


@router.get("/users", response_model=Page[UserOut])
async def list_users(principal: CurrentPrincipal, db: ReadDb, page: Annotated[PageParams, Depends()]) -> Page[UserOut]:
    return await db.run(_users_page, principal, page)


@router.post("/users", response_model=UserOut, status_code=status.HTTP_201_CREATED)
def add_user(body: UserCreate, principal: Administrator, db: DbSession) -> UserOut:
    user = service.add_user(db, principal, body.email, body.role, body.password)
    return UserOut.model_validate(user, from_attributes=True)


@router.patch("/users/{user_id}", response_model=UserOut)
def patch_user(user_id: uuid.UUID, body: UserPatch, principal: Administrator, db: DbSession) -> UserOut:
    """An organisation administrator changes a user's role or deactivates / reactivates them."""
    user = service.update_user(db, principal, user_id, body.role, body.active)
    return UserOut.model_validate(user, from_attributes=True)


@router.delete("/users/{user_id}", status_code=status.HTTP_204_NO_CONTENT)
def deactivate_user(user_id: uuid.UUID, principal: Administrator, db: DbSession) -> Response:
    service.deactivate_user(db, principal, user_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)
