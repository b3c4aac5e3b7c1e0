"""The approvals workflow's own table. The submissions and approvals themselves are records of a vessel
revision and live with it (vessels.models): who may read a vessel and the vessel's status depend on them."""

from __future__ import annotations

from sqlalchemy import Integer
from sqlalchemy.orm import Mapped, mapped_column

from ..db import Base


class ApprovalCounter(Base):
    """Per-year sequence of approval numbers, taken under a row lock so numbers never repeat."""

    __tablename__ = "approval_counters"

    year: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=False)
    last_sequence: Mapped[int] = mapped_column(Integer)
