"""Reusable dependencies for routes under /vessels/{vessel_id}: the vessel, tenancy-checked (404
for another organisation's vessel). The `…Read` ones load it in a read route's session (async), the
others in a write's."""

from __future__ import annotations

import uuid
from typing import Annotated

from fastapi import Depends

from ..accounts.deps import CurrentPrincipal, DbSession, ReadDb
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


async def visible_vessel_read(vessel_id: uuid.UUID, principal: CurrentPrincipal, db: ReadDb) -> Vessel:
    return await db.run(vessel_for_principal, principal, vessel_id)


VisibleVesselRead = Annotated[Vessel, Depends(visible_vessel_read)]


async def operated_vessel_read(vessel_id: uuid.UUID, principal: CurrentPrincipal, db: ReadDb) -> Vessel:
    require_operations_reader(principal)
    return await db.run(vessel_for_principal, principal, vessel_id)


OperatedVesselRead = Annotated[Vessel, Depends(operated_vessel_read)]
