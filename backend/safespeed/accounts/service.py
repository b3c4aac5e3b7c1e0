from __future__ import annotations

import datetime as dt
import hashlib
import uuid
from typing import Any

from sqlalchemy import String, Uuid, delete, func, select, update
from sqlalchemy.orm import Session

from ..audit.service import record
from ..db import UTCDateTime, utcnow
from ..problems import Problem, conflict, forbidden, invalid, not_found
from ..reads import Query, param
from ..settings import Settings
from .models import ORG_KINDS, ROLES, ROLES_BY_ORG_KIND, ApiToken, LoginFailure, Organisation, User, UserSession
from .principal import Principal
from .security import (
    API_TOKEN_PREFIX,
    csrf_token_for,
    hash_password,
    needs_rehash,
    new_secret,
    secret_hash,
    verify_password,
)

# A token's last-used time is written at most this often, so that reads stay reads.
TOKEN_LAST_USED_RESOLUTION = dt.timedelta(seconds=60)


def normalise_email(email: str) -> str:
    return email.strip().lower()


def create_organisation(db: Session, name: str, kind: str) -> Organisation:
    if kind not in ORG_KINDS:
        raise invalid(
            "kind",
            f"unknown organisation kind {kind!r}",
            " or ".join(ORG_KINDS),
            "not_one_of",
            {"allowed": list(ORG_KINDS)},
        )
    if db.scalar(select(Organisation).where(Organisation.name == name)) is not None:
        raise conflict(f"an organisation named {name!r} exists")
    org = Organisation(name=name, kind=kind)
    db.add(org)
    db.flush()
    record(
        db,
        None,
        "organisation.create",
        "organisation",
        org.id,
        organisation_id=org.id,
        after={"name": name, "kind": kind},
    )
    return org


def organisation_by_name(db: Session, name: str) -> Organisation:
    org = db.scalar(select(Organisation).where(Organisation.name == name))
    if org is None:
        raise not_found("organisation")
    return org


def create_user(
    db: Session, org: Organisation, email: str, role: str, password: str, principal: Principal | None = None
) -> User:
    email = normalise_email(email)
    if role not in ROLES:
        raise invalid("role", f"unknown role {role!r}", ", ".join(ROLES), "not_one_of", {"allowed": list(ROLES)})
    if role not in ROLES_BY_ORG_KIND[org.kind]:
        raise invalid(
            "role",
            f"role {role!r} does not exist in an {org.kind} organisation",
            ", ".join(ROLES_BY_ORG_KIND[org.kind]),
            "not_one_of",
            {"allowed": list(ROLES_BY_ORG_KIND[org.kind])},
        )
    if len(password) < 10:
        raise invalid("password", "password too short", "at least 10 characters", "too_short", {"min_length": 10})
    if db.scalar(select(User).where(User.organisation_id == org.id, User.email == email)) is not None:
        raise conflict(f"a user {email!r} exists in this organisation")
    user = User(organisation_id=org.id, email=email, role=role, password_hash=hash_password(password))
    db.add(user)
    db.flush()
    record(db, principal, "user.create", "user", user.id, organisation_id=org.id, after={"email": email, "role": role})
    return user


def principal_for_user(user: User, csrf_token: str | None = None) -> Principal:
    org = user.organisation
    return Principal(
        organisation_id=org.id,
        organisation_name=org.name,
        organisation_kind=org.kind,
        role=user.role,
        user_id=user.id,
        email=user.email,
        csrf_token=csrf_token,
    )


CLIENT_KEY_MAX = 64  # login_failures.client is VARCHAR(64)


def client_key(address: str) -> str:
    """What the login limit stores for a client address: the address itself when it fits the column,
    else a digest of it. A long (forwarded) address must never make the failure's insert fail, since the
    count is what stops the next guess."""
    if len(address) <= CLIENT_KEY_MAX and address.isascii() and address.isprintable():
        return address
    return "sha256:" + hashlib.sha256(address.encode("utf-8", "surrogatepass")).hexdigest()[: CLIENT_KEY_MAX - 7]


def _too_many(settings: Settings) -> Problem:
    return Problem(
        429,
        "Too Many Requests",
        "Too many failed logins; wait before trying again.",
        headers={"Retry-After": str(settings.login_failure_window_s)},
    )


def _claim_attempt(db: Session, settings: Settings, email: str, client: str) -> uuid.UUID:
    """Record this attempt as a failure first, commit, then count (it included): the k-th attempt to
    commit sees at least k rows, so however many run in parallel (processes, machines), at most the
    limit get to check a password. Counting first and inserting after the check let 27 of 40 parallel
    guesses through. A refused attempt takes its row back (it checked nothing, so it must not lengthen
    the lockout without bound); an allowed one keeps it, and a right password clears the e-mail's rows."""
    now = utcnow()
    since = now - dt.timedelta(seconds=settings.login_failure_window_s)
    # Failures older than the window count for nothing; dropping them keeps the table small.
    db.execute(delete(LoginFailure).where(LoginFailure.email == email, LoginFailure.at <= since))
    attempt = LoginFailure(email=email, client=client, at=now)
    db.add(attempt)
    db.commit()
    # One statement, and the login goes on in its transaction: under load each round trip to the database
    # waits for a core, and a login made two dozen of them.
    recent = select(func.count()).select_from(LoginFailure).where(LoginFailure.at > since)
    by_email, by_client = db.execute(
        select(
            recent.where(LoginFailure.email == email).scalar_subquery(),
            recent.where(LoginFailure.client == client).scalar_subquery(),
        )
    ).one()
    if by_email > settings.login_max_failures_per_email or by_client > settings.login_max_failures_per_client:
        db.execute(delete(LoginFailure).where(LoginFailure.id == attempt.id))
        db.commit()
        raise _too_many(settings)
    return attempt.id


def _account(db: Session, email: str, password: str, organisation: str | None) -> User:
    """The active account the e-mail and password open. An address may have an account in several
    organisations; only when the password opens more than one must the organisation be named."""
    query = select(User).join(User.organisation).where(User.email == email, User.active)
    if organisation is not None:
        query = query.where(Organisation.name == organisation)
    # The password is checked against each account, and against none at the cost of one: wrong e-mail
    # and wrong password take the same time.
    accounts = db.scalars(query.order_by(User.id)).all()
    opened = [u for u in accounts if verify_password(u.password_hash, password)]
    if not accounts:
        verify_password(None, password)
    if not opened:
        raise Problem(401, "Unauthorized", "Wrong e-mail or password.")
    if len(opened) > 1:
        raise invalid(
            "organisation",
            "this e-mail and password open accounts in several organisations: name yours",
            "the name of your organisation",
            "required",
        )
    return opened[0]


def login(
    db: Session,
    settings: Settings,
    email: str,
    password: str,
    client: str,
    old_session_token: str | None,
    organisation: str | None = None,
) -> tuple[User, str]:
    """Check the password (rate-limited per e-mail and per client) and open a new session; returns
    the user and the new session token. Any session the browser had is ended (rotation)."""
    email = normalise_email(email)
    _claim_attempt(db, settings, email, client_key(client))
    user = _account(db, email, password, organisation)
    if needs_rehash(user.password_hash):
        user.password_hash = hash_password(password)
    db.execute(delete(LoginFailure).where(LoginFailure.email == email))
    if old_session_token:
        db.execute(delete(UserSession).where(UserSession.token_hash == secret_hash(old_session_token)))
    db.execute(delete(UserSession).where(UserSession.user_id == user.id, UserSession.expires_at <= utcnow()))
    token = new_secret()
    db.add(
        UserSession(
            token_hash=secret_hash(token),
            user_id=user.id,
            expires_at=utcnow() + dt.timedelta(seconds=settings.session_max_age_s),
        )
    )
    record(
        db,
        principal_for_user(user),
        "session.login",
        "user",
        user.id,
        organisation_id=user.organisation_id,
        after={"client": client_key(client)},
    )
    db.commit()
    return user, token


def logout(db: Session, principal: Principal, session_token: str) -> None:
    db.execute(delete(UserSession).where(UserSession.token_hash == secret_hash(session_token)))
    record(db, principal, "session.logout", "user", principal.user_id, organisation_id=principal.organisation_id)
    db.commit()


# Who is calling: every request runs one of these two reads (safespeed/reads.py runs them on the
# request path; the login routes through their session). Each is one statement, built once.
SESSION_PRINCIPAL = Query(
    select(
        User.id,
        User.email,
        User.role,
        User.active,
        UserSession.expires_at,
        Organisation.id,
        Organisation.name,
        Organisation.kind,
    )
    .join(UserSession, UserSession.user_id == User.id)
    .join(Organisation, Organisation.id == User.organisation_id)
    .where(UserSession.token_hash == param("token_hash", String()))
)
TOKEN_PRINCIPAL = Query(
    select(ApiToken.id, ApiToken.role, ApiToken.last_used_at, Organisation.id, Organisation.name, Organisation.kind)
    .join(Organisation, Organisation.id == ApiToken.organisation_id)
    .where(ApiToken.token_hash == param("token_hash", String()), ApiToken.revoked_at.is_(None))
)
TOKEN_TOUCH = Query(
    update(ApiToken).where(ApiToken.id == param("token_id", Uuid())).values(last_used_at=param("now", UTCDateTime()))
)


def session_principal(row, settings: Settings, session_token: str) -> Principal | None:
    """The principal of a SESSION_PRINCIPAL row; None for an expired session or a deactivated user."""
    if row is None:
        return None
    user_id, email, role, active, expires_at, organisation_id, organisation_name, organisation_kind = row
    if not active or expires_at <= utcnow():
        return None
    return Principal(
        organisation_id=organisation_id,
        organisation_name=organisation_name,
        organisation_kind=organisation_kind,
        role=role,
        user_id=user_id,
        email=email,
        csrf_token=csrf_token_for(session_token, settings.secret_key),
    )


def principal_from_session(db: Session, settings: Settings, session_token: str) -> Principal | None:
    row = db.execute(SESSION_PRINCIPAL.statement, token_lookup_params(session_token)).first()
    return session_principal(row, settings, session_token)


def token_lookup_params(token: str) -> dict[str, str]:
    return {"token_hash": secret_hash(token)}


def token_principal(row) -> tuple[Principal, bool]:
    """The principal of a TOKEN_PRINCIPAL row, and whether its last-used time is due to be written."""
    token_id, role, last_used_at, organisation_id, organisation_name, organisation_kind = row
    principal = Principal(
        organisation_id=organisation_id,
        organisation_name=organisation_name,
        organisation_kind=organisation_kind,
        role=role,
        token_id=token_id,
    )
    return principal, last_used_at is None or utcnow() - last_used_at > TOKEN_LAST_USED_RESOLUTION


# What a token may act as: never more than reading and, for operators, editing.
TOKEN_ROLES_BY_ORG_KIND = {"operator": ("viewer", "editor"), "inspector": ("viewer",)}


def create_token(
    db: Session, principal: Principal | None, org: Organisation, name: str, role: str
) -> tuple[ApiToken, str]:
    allowed = TOKEN_ROLES_BY_ORG_KIND[org.kind]
    if role not in allowed:
        raise invalid(
            "role",
            f"a token of an {org.kind} organisation cannot have role {role!r}",
            " or ".join(allowed),
            "not_one_of",
            {"allowed": list(allowed)},
        )
    secret = new_secret(API_TOKEN_PREFIX)
    token = ApiToken(
        organisation_id=org.id,
        name=name,
        role=role,
        token_hash=secret_hash(secret),
        prefix=secret[: len(API_TOKEN_PREFIX) + 4],
        created_by_id=principal.user_id if principal else None,
    )
    db.add(token)
    db.flush()
    record(
        db, principal, "token.create", "api_token", token.id, organisation_id=org.id, after={"name": name, "role": role}
    )
    return token, secret


def require_token_admin(principal: Principal) -> None:
    if not principal.can_manage_tokens:
        raise forbidden("Only an organisation administrator manages API tokens.")


def list_tokens(db: Session, principal: Principal, limit: int, offset: int) -> tuple[list[ApiToken], int]:
    require_token_admin(principal)
    where = ApiToken.organisation_id == principal.organisation_id
    total = db.execute(select(func.count()).select_from(ApiToken).where(where)).scalar_one()
    tokens = db.scalars(
        select(ApiToken).where(where).order_by(ApiToken.created_at, ApiToken.id).limit(limit).offset(offset)
    ).all()
    return list(tokens), total


def token_for_principal(db: Session, principal: Principal, token_id: uuid.UUID) -> ApiToken:
    token = db.get(ApiToken, token_id)
    if token is None or token.organisation_id != principal.organisation_id:
        raise not_found("token")
    return token


def revoke_token(db: Session, principal: Principal, token_id: uuid.UUID) -> None:
    token = token_for_principal(db, principal, token_id)
    require_token_admin(principal)
    _revoke(db, principal, token)
    db.commit()


def _revoke(db: Session, principal: Principal, token: ApiToken, reason: str | None = None) -> None:
    if token.revoked_at is None:
        token.revoked_at = utcnow()
        after: dict[str, Any] = {"revoked_at": token.revoked_at}
        if reason:
            after["reason"] = reason
        record(
            db,
            principal,
            "token.revoke",
            "api_token",
            token.id,
            organisation_id=token.organisation_id,
            before={"revoked_at": None},
            after=after,
        )


def require_user_admin(principal: Principal) -> None:
    if not principal.can_manage_tokens:
        raise forbidden("Only an organisation administrator manages users.")


def list_users(db: Session, principal: Principal, limit: int, offset: int) -> tuple[list[User], int]:
    require_user_admin(principal)
    where = User.organisation_id == principal.organisation_id
    total = db.execute(select(func.count()).select_from(User).where(where)).scalar_one()
    users = db.scalars(select(User).where(where).order_by(User.created_at, User.id).limit(limit).offset(offset)).all()
    return list(users), total


def add_user(db: Session, principal: Principal, email: str, role: str, password: str) -> User:
    """An administrator adds a user to their own organisation, never above their own role."""
    require_user_admin(principal)
    if role == "system_admin" and not principal.can_manage_system_admins:
        raise forbidden("Only a system administrator makes system administrators.")
    user = create_user(db, organisation_of(db, principal), email, role, password, principal)
    db.commit()
    return user


def user_for_principal(db: Session, principal: Principal, user_id: uuid.UUID) -> User:
    user = db.get(User, user_id)
    if user is None or user.organisation_id != principal.organisation_id:
        raise not_found("user")
    return user


def deactivate_user(db: Session, principal: Principal, user_id: uuid.UUID) -> None:
    """Users are deactivated, not deleted (the audit log names them); their sessions end at once."""
    user = user_for_principal(db, principal, user_id)
    require_user_admin(principal)
    if user.id == principal.user_id:
        raise conflict("You cannot deactivate yourself.")
    if user.active:
        record(
            db,
            principal,
            "user.deactivate",
            "user",
            user.id,
            organisation_id=user.organisation_id,
            before={"active": True},
            after={"active": False},
        )
        _deactivate(db, principal, user)
    db.commit()


def _deactivate(db: Session, principal: Principal, user: User) -> None:
    """What a deactivation ends: the user's sessions, and the API tokens they made, whose secrets they have
    seen (revoked for good: reactivation does not bring them back). Webhook endpoints stay: they belong
    to the organisation and act for nobody."""
    user.active = False
    db.execute(delete(UserSession).where(UserSession.user_id == user.id))
    made = db.scalars(select(ApiToken).where(ApiToken.created_by_id == user.id, ApiToken.revoked_at.is_(None)))
    for token in made:
        _revoke(db, principal, token, "its maker was deactivated")


def organisation_of(db: Session, principal: Principal) -> Organisation:
    return db.get_one(Organisation, principal.organisation_id)


def update_organisation(
    db: Session, principal: Principal, *, time_zone: str | None = None, yellow_rule: str | None = None
) -> Organisation:
    """An organisation administrator sets the zone its screens and sheets show times in, and what a
    yellow chart cell means there (method.chart.YELLOW_RULES); a setting left None stays."""
    from zoneinfo import ZoneInfo, ZoneInfoNotFoundError, available_timezones

    require_user_admin(principal)
    if time_zone is not None:
        try:
            ZoneInfo(time_zone)
            known = time_zone in available_timezones()
        except (ZoneInfoNotFoundError, ValueError):
            known = False
        if not known:
            raise invalid("time_zone", f"unknown time zone {time_zone!r}", "an IANA time zone such as Asia/Tokyo")
    org = organisation_of(db, principal)
    for field, value in (("time_zone", time_zone), ("yellow_rule", yellow_rule)):
        if value is not None and getattr(org, field) != value:
            record(
                db,
                principal,
                f"organisation.{field}",
                "organisation",
                org.id,
                organisation_id=org.id,
                before={field: getattr(org, field)},
                after={field: value},
            )
            setattr(org, field, value)
    db.commit()
    return org


def change_password(
    db: Session,
    settings: Settings,
    principal: Principal,
    session_token: str | None,
    current: str,
    new: str,
    client: str,
) -> None:
    """A logged-in user (deps.LoggedInUser) changes their own password; their other sessions end (a stolen one with them).
    The current password is checked under the login's limit (the same failures per e-mail and client): a
    stolen session must not make it an unlimited oracle."""
    user = db.get_one(User, principal.user_id)
    _claim_attempt(db, settings, user.email, client_key(client))
    if not verify_password(user.password_hash, current):
        raise invalid("current_password", "the current password is wrong")
    if current == new:
        raise invalid("new_password", "the new password is the current one", "a different password")
    user.password_hash = hash_password(new)
    db.execute(delete(LoginFailure).where(LoginFailure.email == user.email))
    ended = [UserSession.user_id == user.id]
    if session_token:  # this session stays
        ended.append(UserSession.token_hash != secret_hash(session_token))
    db.execute(delete(UserSession).where(*ended))
    record(db, principal, "user.password", "user", user.id, organisation_id=user.organisation_id)
    db.commit()


def update_user(db: Session, principal: Principal, user_id: uuid.UUID, role: str | None, active: bool | None) -> User:
    """An administrator changes a user's role or (de)activates them, never themself, never above their own role."""
    user = user_for_principal(db, principal, user_id)
    require_user_admin(principal)
    if user.id == principal.user_id:
        raise conflict("You cannot change your own role or deactivate yourself.")
    if role is not None and role != user.role:
        org = organisation_of(db, principal)
        if role not in ROLES_BY_ORG_KIND[org.kind]:
            raise invalid(
                "role",
                f"role {role!r} does not exist in an {org.kind} organisation",
                ", ".join(ROLES_BY_ORG_KIND[org.kind]),
            )
        if "system_admin" in (role, user.role) and not principal.can_manage_system_admins:
            raise forbidden("Only a system administrator makes or changes system administrators.")
        record(
            db,
            principal,
            "user.role",
            "user",
            user.id,
            organisation_id=user.organisation_id,
            before={"role": user.role},
            after={"role": role},
        )
        user.role = role  # sessions read the role on every request: it holds at once
    if active is not None and active != user.active:
        record(
            db,
            principal,
            "user.activate" if active else "user.deactivate",
            "user",
            user.id,
            organisation_id=user.organisation_id,
            before={"active": user.active},
            after={"active": active},
        )
        if active:
            user.active = True
        else:
            _deactivate(db, principal, user)
    db.commit()
    return user
