"""Writing and reading the audit log. An entry is written in the same transaction as the change it
records, so neither exists without the other."""

from __future__ import annotations

import json
import uuid
from typing import Any, Protocol

from sqlalchemy import ColumnElement, func, or_, select
from sqlalchemy.orm import Session

from .models import AuditEntry


class Actor(Protocol):
    """Who made a change: what the log needs of accounts.principal.Principal (taken by its shape, so
    that accounts, which records its own changes here, is not imported by the log)."""

    @property
    def user_id(self) -> uuid.UUID | None: ...
    @property
    def token_id(self) -> uuid.UUID | None: ...
    @property
    def actor(self) -> str: ...


class Reader(Actor, Protocol):
    """Who reads the log (accounts.deps.AuditReader let them in): their organisation and its kind decide
    which entries."""

    @property
    def organisation_id(self) -> uuid.UUID: ...
    @property
    def is_inspector(self) -> bool: ...


def record(
    db: Session,
    principal: Actor | None,
    action: str,
    entity_type: str,
    entity_id: Any,
    *,
    organisation_id: uuid.UUID | None,
    before: Any = None,
    after: Any = None,
    actor: str | None = None,
) -> None:
    db.add(
        AuditEntry(
            organisation_id=organisation_id,
            actor_user_id=principal.user_id if principal else None,
            actor_token_id=principal.token_id if principal else None,
            actor=actor or (principal.actor if principal else "system"),
            action=action,
            entity_type=entity_type,
            entity_id=str(entity_id),
            before_json=None if before is None else json.dumps(before, sort_keys=True, default=str, ensure_ascii=False),
            after_json=None if after is None else json.dumps(after, sort_keys=True, default=str, ensure_ascii=False),
        )
    )


def readable_audit(principal: Reader) -> ColumnElement[bool]:
    """An organisation's own entries; the inspection body also every submission and approval change (but
    not the operators' own edits)."""
    own = AuditEntry.organisation_id == principal.organisation_id
    return or_(own, AuditEntry.entity_type.in_(("submission", "approval"))) if principal.is_inspector else own


def list_audit(
    db: Session,
    principal: Reader,
    limit: int,
    offset: int,
    entity_id: str | None,
    *,
    entity_type: str | None = None,
    action: str | None = None,
    actor: str | None = None,
) -> tuple[list[dict[str, Any]], int]:
    """Administrators see their organisation's log; the inspection body also sees every submission
    and approval change (but not the operators' own edits)."""
    where = [readable_audit(principal)]
    if entity_id is not None:
        where.append(AuditEntry.entity_id == entity_id)
    if entity_type is not None:
        where.append(AuditEntry.entity_type == entity_type)
    if action is not None:
        # "submission." matches every submission action; otherwise the exact action
        where.append(
            AuditEntry.action.startswith(action, autoescape=True)
            if action.endswith(".")
            else AuditEntry.action == action
        )
    if actor is not None:
        where.append(AuditEntry.actor == actor.strip().lower())
    total = db.execute(select(func.count()).select_from(AuditEntry).where(*where)).scalar_one()
    entries = db.scalars(
        select(AuditEntry).where(*where).order_by(AuditEntry.at.desc(), AuditEntry.id).limit(limit).offset(offset)
    ).all()
    return [
        {
            "id": e.id,
            "at": e.at,
            "actor": e.actor,
            "action": e.action,
            "entity_type": e.entity_type,
            "entity_id": e.entity_id,
            "before": json.loads(e.before_json) if e.before_json else None,
            "after": json.loads(e.after_json) if e.after_json else None,
        }
        for e in entries
    ], total
