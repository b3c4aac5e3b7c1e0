"""Reusable dependencies for routes under /vessels/{vessel_id}: the vessel, tenancy-checked (404
for another organisation's vessel). The `…Read` ones load it in a read route's session (async), the
others in a write's."""

from __future__ import annotations

import functools
import uuid
from typing import Annotated, Any

from fastapi import Depends
from starlette.requests import Request

from ..accounts.deps import CurrentPrincipal, DbSession, ReadDb, principal_with
from ..accounts.principal import Principal
from . import charts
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


# The chart's and the sheets' routes read who calls and what they read in one statement.


async def _principal_and_found(
    request: Request, vessel_id: uuid.UUID, revision_number: int | None, sheet: bool
) -> tuple[Principal, charts.Found, tuple[Any, ...]]:
    params = (
        {"vessel_id": vessel_id} if revision_number is None else {"vessel_id": vessel_id, "number": revision_number}
    )
    joined = functools.partial(charts.with_lookup, by_number=revision_number is not None, sheet=sheet)
    principal, row = await principal_with(request, joined, **params)
    if row[0] is None:
        params = charts.lookup_params(principal, vessel_id, None)
        raise charts.unreadable(
            await request.app.state.reads.first(charts.visible_query(principal.is_inspector), **params)
        )
    return principal, charts.found_of(vessel_id, row), row[len(charts.LOOKUP_COLUMNS) :]


async def principal_and_lookup(
    request: Request, vessel_id: uuid.UUID, revision_number: int | None
) -> tuple[Principal, charts.Found]:
    """current_principal() and lookup() in one read: the route that is polled."""
    principal, found, _ = await _principal_and_found(request, vessel_id, revision_number, sheet=False)
    return principal, found


async def principal_and_sheet_state(
    request: Request, vessel_id: uuid.UUID, revision_number: int | None
) -> tuple[Principal, charts.Found, charts.SheetState]:
    """principal_and_lookup() and the sheet's state in the same one read: the sheet routes learn
    their ETag without building the sheet."""
    principal, found, state = await _principal_and_found(request, vessel_id, revision_number, sheet=True)
    return principal, found, charts.SheetState(*state)
