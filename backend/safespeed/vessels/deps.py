"""Reusable dependency for routes under /vessels/{vessel_id}: the vessel, tenancy-checked (404
for another organisation's vessel)."""

from __future__ import annotations

import uuid
from typing import Annotated

from fastapi import Depends

from ..accounts.deps import CurrentPrincipal, DbSession
from .access import require_operations_reader, vessel_for_principal
from .models import Vessel


def visible_vessel(vessel_id: uuid.UUID, principal: CurrentPrincipal, db: DbSession) -> Vessel:
    return vessel_for_principal(db, principal, vessel_id)


VisibleVessel = Annotated[Vessel, Depends(visible_vessel)]


def operated_vessel(vessel_id: uuid.UUID, principal: CurrentPrincipal, db: DbSession) -> Vessel:
    """A vessel for its operational data (routes, briefings): the operator's own only."""
    require_operations_reader(principal)
    return vessel_for_principal(db, principal, vessel_id)


OperatedVessel = Annotated[Vessel, Depends(operated_vessel)]
