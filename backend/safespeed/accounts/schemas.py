from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, Field

from ..api_types import RequestModel
from ..method.chart import DEFAULT_YELLOW_RULE, YellowRule

Role = Literal["viewer", "editor", "org_admin", "reviewer", "system_admin"]
TokenRole = Literal["viewer", "editor"]


class LoginRequest(RequestModel):
    email: str = Field(min_length=3, max_length=320)
    password: str = Field(min_length=1, max_length=1000)
    organisation: str | None = Field(
        default=None,
        min_length=1,
        max_length=200,
        description="The organisation's name: needed only when the e-mail and password open accounts in several.",
    )


class OrganisationOut(BaseModel):
    id: uuid.UUID
    name: str
    kind: Literal["operator", "inspector"]
    time_zone: str = "Asia/Tokyo"
    """IANA time zone the app and the sheets show times in."""
    yellow_rule: YellowRule = DEFAULT_YELLOW_RULE
    """What a yellow chart cell means in this organisation: close (the row is closed; the default) or
    min_speed (the row is sailed at the minimum speed or less). The chart's legend, the briefing and
    the departure planner follow it."""


class OrganisationPatch(RequestModel):
    """The settings to change; those left out stay as they are."""

    time_zone: str | None = Field(default=None, min_length=1, max_length=64)
    yellow_rule: YellowRule | None = None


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
