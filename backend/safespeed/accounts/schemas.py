from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, Field

from ..api_types import RequestModel

Role = Literal["viewer", "editor", "org_admin", "reviewer", "system_admin"]
TokenRole = Literal["viewer", "editor"]


class LoginRequest(RequestModel):
    email: str = Field(min_length=3, max_length=320)
    password: str = Field(min_length=1, max_length=1000)


class OrganisationOut(BaseModel):
    id: uuid.UUID
    name: str
    kind: Literal["operator", "inspector"]
    time_zone: str = "Asia/Tokyo"
    """IANA time zone the app and the sheets show times in."""


class OrganisationPatch(RequestModel):
    time_zone: str = Field(min_length=1, max_length=64)


class PasswordChange(RequestModel):
    current_password: str = Field(min_length=1, max_length=1000)
    new_password: str = Field(min_length=10, max_length=1000)


class UserPatch(RequestModel):
    role: Role | None = None
    active: bool | None = None


class MeOut(BaseModel):
    id: uuid.UUID | None
    email: str | None
    role: Role
    organisation: OrganisationOut
    csrf_token: str | None
    token_id: uuid.UUID | None = None


class LoginOut(BaseModel):
    user: MeOut
    csrf_token: str


class TokenCreate(RequestModel):
    name: str = Field(min_length=1, max_length=100)
    role: TokenRole = "viewer"


class TokenOut(BaseModel):
    id: uuid.UUID
    name: str
    role: TokenRole
    prefix: str
    created_at: dt.datetime
    last_used_at: dt.datetime | None
    revoked_at: dt.datetime | None


class TokenCreated(TokenOut):
    token: str = Field(description="The secret; shown this once only.")


class UserCreate(RequestModel):
    email: Annotated[str, Field(min_length=3, max_length=320, pattern=r"^[^@\s]+@[^@\s]+$")]
    password: Annotated[str, Field(min_length=10, max_length=1000)]
    role: Role


class UserOut(BaseModel):
    id: uuid.UUID
    email: str
    role: Role
    active: bool
    created_at: dt.datetime


class SessionOut(BaseModel):
    """The browser's start-up question, answered 200 either way (no console error when logged out)."""

    user: MeOut | None
