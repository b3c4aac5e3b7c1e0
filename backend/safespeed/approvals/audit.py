"""The audit log: who changed what, when, with the state before and after. Written in the same
transaction as the change it records, so neither exists without the other."""

from __future__ import annotations

import datetime as dt
import json
import uuid
from typing import Any

from sqlalchemy import ForeignKey, Index, String, Text, Uuid
from sqlalchemy.orm import Mapped, Session, mapped_column

from ..accounts.principal import Principal
from ..db import Base, UTCDateTime, new_id, utcnow


class AuditEntry(Base):
    __tablename__ = "audit_log"
    __table_args__ = (Index("ix_audit_log_entity", "entity_type", "entity_id"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=new_id)
    at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow, index=True)
    organisation_id: Mapped[uuid.UUID | None] = mapped_column(ForeignKey("organisations.id"), nullable=True, index=True)
    actor_user_id: Mapped[uuid.UUID | None] = mapped_column(ForeignKey("users.id"), nullable=True)
    actor_token_id: Mapped[uuid.UUID | None] = mapped_column(ForeignKey("api_tokens.id"), nullable=True)
    actor: Mapped[str] = mapped_column(String(320))
    action: Mapped[str] = mapped_column(String(60))
    entity_type: Mapped[str] = mapped_column(String(40))
    entity_id: Mapped[str] = mapped_column(String(64))
    before_json: Mapped[str | None] = mapped_column(Text, nullable=True)
    after_json: Mapped[str | None] = mapped_column(Text, nullable=True)


def record(
    db: Session,
    principal: Principal | None,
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
