"""Who is calling, and what the role lets them do. Routes ask these questions, never role strings."""

from __future__ import annotations

import uuid
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Principal:
    organisation_id: uuid.UUID
    organisation_name: str
    organisation_kind: str
    role: str
    user_id: uuid.UUID | None = None
    email: str | None = None
    token_id: uuid.UUID | None = None
    csrf_token: str | None = None

    @property
    def is_inspector(self) -> bool:
        return self.organisation_kind == "inspector"

    @property
    def can_edit_vessels(self) -> bool:
        return self.organisation_kind == "operator" and self.role in ("editor", "org_admin")

    @property
    def can_review(self) -> bool:
        return self.organisation_kind == "inspector" and self.role in ("reviewer", "system_admin")

    @property
    def can_manage_tokens(self) -> bool:
        # Tokens never mint tokens: only a logged-in administrator does.
        return self.user_id is not None and self.role in ("org_admin", "system_admin")

    @property
    def can_manage_system_admins(self) -> bool:
        return self.role == "system_admin"

    @property
    def can_choose_forecast_provider(self) -> bool:
        return self.organisation_kind == "operator" and self.user_id is not None and self.role == "org_admin"

    @property
    def can_read_audit(self) -> bool:
        return self.role in ("org_admin", "system_admin", "reviewer")

    @property
    def actor(self) -> str:
        return self.email if self.email else f"token:{self.token_id}"
