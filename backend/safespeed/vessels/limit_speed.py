"""The stateless limit-speed estimate (POST /estimate/limit-speed): the briefing's answer for inputs in
the body, nothing stored."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..method import SeatRow
from ..method.briefing import build_briefing, computed_ceiling
from ..method.chart import shown_speed_kn
from ..method.errors import InvalidInput
from ..problems import invalid, invalid_input_problem
from . import engine as vessel_engine


def estimate_limit_speed(request: Mapping[str, Any]) -> dict[str, Any]:
    """POST /estimate/limit-speed: per (ss, H1/3) the briefing's own answer (build_briefing, the same
    function as the vessel briefing and `safespeed briefing`), bounded by the default chart of the same
    inputs: the cell of the band holding H, suspended above its top band; with every envelope flag."""
    particulars = request["particulars"]
    hull = vessel_engine.hull(particulars, vessel_engine.ESTIMATE_FIELDS)
    crit = vessel_engine.criterion(
        request.get("criterion") or {}, particulars.get("lcg_ss"), vessel_engine.ESTIMATE_FIELDS
    )
    seats = [SeatRow(float(ss), str(i)) for i, ss in enumerate(request["ss"], start=1)]
    service, minimum = particulars["service_speed_kn"], particulars["min_speed_kn"]
    mode, mitigation = request.get("mode", "exact"), request.get("mitigation", True)
    if minimum > service:
        raise invalid(
            "particulars.min_speed_kn",
            "the minimum speed is above the service speed",
            f"<= {service:g} kn",
            "out_of_range",
            {"le": service, "unit": "kn"},
        )
    try:
        ceiling = computed_ceiling(
            hull, seats, service, min_speed_kn=minimum, criterion=crit, mitigation=mitigation, mode=mode
        )
        briefs = [
            build_briefing(
                hull,
                seats,
                service,
                hs,
                t1_s=request.get("t1_s"),
                min_speed_kn=minimum,
                criterion=crit,
                mitigation=mitigation,
                mode=mode,
                ceilings=[ceiling],
            )
            for hs in request["hs_m"]
        ]
    except InvalidInput as exc:
        raise invalid_input_problem(exc, vessel_engine.ESTIMATE_FIELDS) from None

    # Rows are per station, columns per wave height, as the request lists them.
    def per_cell(value) -> list[list[Any]]:
        return [[value(b.rows[i]) for b in briefs] for i in range(len(seats))]

    flags = sorted({f for b in briefs for f in b.flags})
    return {
        "ss": [s.ss for s in seats],
        "hs_m": [float(h) for h in request["hs_m"]],
        "service_speed_kn": service,
        "min_speed_kn": minimum,
        "mode": mode,
        "criterion": crit.as_dict(),
        # null: the service speed holds (as before); 0: suspended, no speed is allowed at that sea.
        "speed_kn": per_cell(
            lambda r: (
                None
                if r.status == "service"
                else (0.0 if r.status == "suspend" else shown_speed_kn(r.max_speed_kn, mode))
            )
        ),
        "speed_exact_kn": per_cell(
            lambda r: None if r.status == "service" else (0.0 if r.status == "suspend" else r.max_speed_kn)
        ),
        "status": per_cell(lambda r: r.status),
        "computed_speed_kn": per_cell(lambda r: r.computed_speed_kn),
        "cell_flags": per_cell(lambda r: r.flags),
        "bounding_chart": {k: v for k, v in ceiling.as_dict(0.0).items() if k not in ("band_m", "above_top_band")},
        "flags": flags,
        "warnings": vessel_engine.warnings_for(flags, vessel_engine.ESTIMATE_FLAG_FIELDS),
    }
