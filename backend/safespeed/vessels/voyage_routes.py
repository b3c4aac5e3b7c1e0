"""A vessel's voyage routes as the chart reads them: the route, tenancy-checked through its vessel, and
its exposure (length, wave periods) as chart options. The routes themselves are managed, and briefed
for, by voyages."""

from __future__ import annotations

import json
import math
import uuid
from typing import Any

from sqlalchemy.orm import Session

from ..method.forward import tied_sea_period_s
from ..problems import not_found
from .models import Vessel, VoyageRoute


def route_of(db: Session, vessel: Vessel, route_id: uuid.UUID) -> VoyageRoute:
    """The vessel's route; 404 for another vessel's (so another organisation's too)."""
    route = db.get(VoyageRoute, route_id)
    if route is None or route.vessel_id != vessel.id:
        raise not_found("route")
    return route


def band_periods_for(route: VoyageRoute, bands_m: list[float]) -> list[float] | None:
    """The route's mean period for each chart band; the tied sea where the route names none.
    None when the route gives no periods at all (the chart is then the plain tied-sea one)."""
    given = {p["band_m"]: p["t1_s"] for p in json.loads(route.band_periods_json)}
    if not given:
        return None
    return [
        next((t1 for band, t1 in given.items() if math.isclose(band, b, abs_tol=1e-9)), float(tied_sea_period_s(b)))
        for b in bands_m
    ]


def chart_options_for(route: VoyageRoute, options: dict[str, Any] | None, bands_m: list[float]) -> dict[str, Any]:
    """Chart options with the route's exposure: the expected maximum over its encounters, its periods."""
    options = dict(options or {})
    criterion = dict(options.get("criterion") or {"kind": "downward"})
    criterion["route_length_km"] = route.length_km
    options["criterion"] = criterion
    periods = band_periods_for(route, bands_m)
    if periods is not None:
        options["band_t1_s"] = periods
    options["route"] = {"id": str(route.id), "name": route.name}
    return options
