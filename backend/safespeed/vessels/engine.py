"""Thin adapter between the API and the pure engine (safespeed.method): API shapes in, engine
calls, engine errors renamed to the API's field paths, envelope flags turned into warnings."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import method
from ..method.chart import DEFAULT_BANDS_M
from ..method.envelope import LIMITS
from ..problems import invalid, invalid_input_problem

# Engine parameter → API field, for requests that carry particulars + seat_rows + options.
CHART_FIELDS = {
    "lpp_m": "particulars.lpp_m",
    "beam_m": "particulars.beam_m",
    "deadrise_deg": "particulars.deadrise_deg",
    "service_speed_kn": "particulars.service_speed_kn",
    "min_speed_kn": "particulars.min_speed_kn",
    "lcg_ss": "particulars.lcg_ss",
    "seat_ss": "seat_rows",
    "bands_m": "options.bands_m",
    "threshold_g": "options.criterion.threshold_g",
    "route_length_km": "options.criterion.route_length_km",
    "criterion": "options.criterion.kind",
    "mode": "options.mode",
    "hs_m": "options.bands_m",  # a chart's wave heights are its bands
}
ESTIMATE_FIELDS = {
    **CHART_FIELDS,
    "hs_m": "hs_m",
    "threshold_g": "criterion.threshold_g",
    "route_length_km": "criterion.route_length_km",
    "criterion": "criterion.kind",
    "mode": "mode",
}

# Which input a flag is about, so that the editor can show the warning beside the field.
FLAG_FIELDS = {
    "lpp_m": "particulars.lpp_m",
    "lpp_over_b": "particulars.beam_m",
    "deadrise_deg": "particulars.deadrise_deg",
    "speed_kn": "particulars.service_speed_kn",
    "froude_extrapolated": "particulars.service_speed_kn",
    "hs_m": "options.bands_m",
    "t1_s": "options.bands_m",
    "wavelength_m": "options.bands_m",
    "limit_hs_above_3m": "limit_wave",
    "steep_sea": "options.bands_m",
    "impact_model_range": "options.seat_impact",
}
# A warning names the input the caller gave: the body field where the chart's options are the vessel's
# or an estimate's body, the query parameter where a GET gave them, the forecast where it gave the sea.
CHART_QUERY_PARAMETERS = {
    "options.bands_m": "bands",
    "options.min_speed_kn": "min_speed",
    "options.criterion.threshold_g": "threshold_g",
    "options.criterion.route_length_km": "route_length_km",
    "options.criterion.kind": "criterion",
    "options.mode": "mode",
    "options.seat_impact": "seat_impact",
}
QUERIED_CHART_FLAG_FIELDS = {code: CHART_QUERY_PARAMETERS.get(field, field) for code, field in FLAG_FIELDS.items()}
_SEA_FLAGS = ("hs_m", "t1_s", "wavelength_m", "steep_sea")
BRIEFING_FLAG_FIELDS = {**FLAG_FIELDS, "hs_m": "hs", **{code: "t1" for code in _SEA_FLAGS[1:]}}
DEPARTURE_FLAG_FIELDS = {**FLAG_FIELDS, **{code: "forecast" for code in _SEA_FLAGS}}
ESTIMATE_FLAG_FIELDS = {
    **FLAG_FIELDS,
    "hs_m": "hs_m",
    **{code: "t1_s" for code in _SEA_FLAGS[1:]},
    "speed_kn": "speed_kn",
    "froude_extrapolated": "speed_kn",
}


def canonical_json(value: Any) -> str:
    """The one serialisation digests are taken of: sorted keys, no spaces, shortest float repr."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def sha256_hex(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def ss_from_position(ref: str, value: float, lpp_m: float) -> float:
    """ss = 10·x_from_AP/Lpp, x_from_AP = Lpp − x_from_FP."""
    if ref == "ss":
        return float(value)
    from_ap_m = value if ref == "from_ap_m" else lpp_m - value
    return 10.0 * from_ap_m / lpp_m


def seat_rows_with_ss(rows: Sequence[Mapping[str, Any]], lpp_m: float, field_prefix: str = "seat_rows") -> list[dict]:
    """Rows as {label, seats, position{ref,value}, ss}; a position outside the hull is a 422 naming it."""
    out = []
    labels: set[str] = set()
    for index, row in enumerate(rows):
        label = row.get("label") or str(index + 1)
        if label in labels:  # two rows of one name make the chart ambiguous to the crew reading it
            raise invalid(
                f"{field_prefix}.{index}.label",
                f"seat row {index + 1} repeats the label {label!r}",
                "a label used once in the layout",
                "duplicate",
                {"value": label},
            )
        labels.add(label)
        ref, value = row["position"]["ref"], float(row["position"]["value"])
        ss = ss_from_position(ref, value, lpp_m)
        if not 0.0 <= ss <= 10.0:
            allowed = "0–10" if ref == "ss" else f"0–{lpp_m:g} m (ss 0–10 for Lpp {lpp_m:g} m)"
            raise invalid(
                f"{field_prefix}.{index}.position.value",
                f"seat row {index + 1} lies at ss {ss:.3g}, outside the hull",
                allowed,
                "out_of_range",
                {"ge": 0, "le": 10, "unit": "ss"} if ref == "ss" else {"ge": 0, "le": lpp_m, "unit": "m"},
            )
        out.append({"label": label, "seats": int(row["seats"]), "position": {"ref": ref, "value": value}, "ss": ss})
    return out


def hull(particulars: Mapping[str, Any], field_names: Mapping[str, str] = CHART_FIELDS) -> method.Hull:
    try:
        return method.Hull(particulars["lpp_m"], particulars["beam_m"], particulars["deadrise_deg"])
    except method.InvalidInput as exc:
        raise invalid_input_problem(exc, dict(field_names)) from None


def criterion(crit: Mapping[str, Any], lcg_ss: float | None, field_names: Mapping[str, str]) -> method.Criterion:
    kind = crit.get("kind", "downward")
    try:
        return method.Criterion(
            kind=kind,
            threshold_g=crit.get("threshold_g"),
            lcg_ss=lcg_ss if kind == "hsc" else None,
            route_length_km=crit.get("route_length_km"),
        )
    except method.InvalidInput as exc:
        raise invalid_input_problem(exc, dict(field_names)) from None


def resolved_options(options: Mapping[str, Any], particulars: Mapping[str, Any]) -> dict[str, Any]:
    """Options with every default filled in, as stored with a chart and digested."""
    crit = options.get("criterion") or {}
    resolved_criterion = {"kind": crit.get("kind", "downward"), "threshold_g": crit.get("threshold_g")}
    if crit.get("route_length_km") is not None:  # only when set, so that older charts keep their options key
        resolved_criterion["route_length_km"] = float(crit["route_length_km"])
    # Likewise only when a route gives them: its mean period per band, and which route it was.
    route_extras = {key: options[key] for key in ("band_t1_s", "route") if options.get(key) is not None}
    return {
        **route_extras,
        "mode": options.get("mode", "exact"),
        "criterion": resolved_criterion,
        "bands_m": [float(b) for b in options.get("bands_m", DEFAULT_BANDS_M)],
        "min_speed_kn": float(
            options["min_speed_kn"] if options.get("min_speed_kn") is not None else particulars["min_speed_kn"]
        ),
        "mitigation": bool(options.get("mitigation", True)),
        "over_top_band": options.get("over_top_band", "suspend"),
        "seat_impact": bool(options.get("seat_impact", True)),
    }


def compute_chart(
    particulars: Mapping[str, Any], seat_rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]
) -> dict:
    """The engine's chart dict for rows that already carry their ss; options as resolved_options gives."""
    hull_ = hull(particulars)
    crit = criterion(options["criterion"], particulars.get("lcg_ss"), CHART_FIELDS)
    min_speed = options["min_speed_kn"]
    if min_speed > particulars["service_speed_kn"]:
        raise invalid(
            "options.min_speed_kn" if min_speed != particulars["min_speed_kn"] else "particulars.min_speed_kn",
            "the minimum speed is above the service speed",
            f"<= {particulars['service_speed_kn']:g} kn",
            "out_of_range",
            {"le": particulars["service_speed_kn"], "unit": "kn"},
        )
    try:
        chart = method.build_chart(
            hull_,
            [method.SeatRow(row["ss"], row["label"]) for row in seat_rows],
            particulars["service_speed_kn"],
            min_speed_kn=min_speed,
            bands_m=options["bands_m"],
            mode=options["mode"],
            criterion=crit,
            mitigation=options["mitigation"],
            over_top_band=options["over_top_band"],
            seat_impact=options["seat_impact"],
            band_t1_s=options.get("band_t1_s"),
        )
    except method.InvalidInput as exc:
        raise invalid_input_problem(exc, CHART_FIELDS) from None
    return chart.as_dict()


def warnings_for(flags: Sequence[str], fields: Mapping[str, str] = FLAG_FIELDS) -> list[dict[str, str]]:
    return [
        {"field": fields.get(code, code), "code": code, "message": LIMITS[code].en, "message_ja": LIMITS[code].ja}
        for code in flags
        if code in LIMITS
    ]


def _list(array: np.ndarray) -> list:
    return np.asarray(array, dtype=float).tolist()


def acceleration(request: Mapping[str, Any]) -> dict:
    hull_ = hull(request["particulars"], ESTIMATE_FIELDS)
    ss = request["ss"] if isinstance(request["ss"], list) else [request["ss"]]
    try:
        result = method.vertical_acceleration(
            hull_,
            np.asarray(ss, dtype=float),
            request["speed_kn"],
            request["hs_m"],
            request.get("t1_s"),
            mitigation=request.get("mitigation", True),
        )
    except method.InvalidInput as exc:
        raise invalid_input_problem(exc, ESTIMATE_FIELDS) from None

    def stats(s) -> dict:
        return {"mean_g": _list(s.mean_g), "significant_g": _list(s.significant_g), "max_1000_g": _list(s.max_1000_g)}

    flags = [result.flags((i,)) for i in range(len(ss))]
    all_flags = sorted({f for per_ss in flags for f in per_ss})
    return {
        "ss": [float(s) for s in ss],
        "speed_kn": request["speed_kn"],
        "hs_m": request["hs_m"],
        "down": stats(result.down),
        "up": stats(result.up),
        "froude": float(np.asarray(result.froude).flat[0]),
        "flags": flags,
        "warnings": warnings_for(all_flags, ESTIMATE_FLAG_FIELDS),
    }
