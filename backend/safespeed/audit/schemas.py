from __future__ import annotations

import datetime as dt
import uuid

from pydantic import BaseModel


class AuditEntryOut(BaseModel):
    id: uuid.UUID
    at: dt.datetime
    actor: str
    action: str
    entity_type: str
    entity_id: str
    before: dict | None
    after: dict | None
