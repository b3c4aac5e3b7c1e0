"""The OpenAPI document is the contract: real bodies of every engine endpoint, over vessels, options and
seas that reach every branch of the engine's output, validate strictly against the response models the
document is made of, and dump back to the very same JSON (nothing extra, nothing coerced, nothing left
out). The chart and briefing bodies are cached bytes that the models only document, so this test is
what keeps the two from drifting apart."""

from __future__ import annotations

import json
from collections import Counter
from typing import Any

from pydantic import BaseModel

from safespeed.validation.schemas import ValidationReportOut
from safespeed.vessels.schemas import AccelerationOut, ChartOut, EstimateChartOut, LimitSpeedOut
from safespeed.voyages.schemas import BriefingOut
from tests.conftest import exship1_vessel_body

API = "/api/v1"

# Outside the method's envelope on purpose: Lpp 28 m, Lpp/B 7, deadrise 8°, 48 kn (every number flagged).
FLAGGED = {"lpp_m": 28.0, "beam_m": 4.0, "deadrise_deg": 8.0, "service_speed_kn": 48.0, "min_speed_kn": 8.0, "lcg_ss": 4.0}
FLAGGED_ROWS = [
    {"label": "bow", "seats": 4, "position": {"ref": "from_fp_m", "value": 3.0}},
    {"label": "mid", "seats": 12, "position": {"ref": "from_ap_m", "value": 14.0}},
    {"label": "aft", "seats": 8, "position": {"ref": "ss", "value": 2.0}},
]
CHART_QUERIES: list[dict[str, Any]] = [
    {},
    {"seat_impact": "false"},
    {"mode": "jci2014", "mitigation": "false"},
    {"criterion": "upward", "threshold_g": 0.8},
    {"bands": "0.5,1,2,3,4", "min_speed": 12},  # high bands: below-minimum and suspended cells, lift-off
    {"route_length_km": 40},
]


def _strict(model: type[BaseModel], response) -> dict[str, Any]:
    """The body validates strictly against the model (unknown fields are refused: every response model
    forbids them) and dumps back to itself."""
    assert response.status_code == 200, response.text
    assert _forbids_extra(model), f"{model.__name__} (or a model inside it) accepts unknown fields"
    parsed = model.model_validate_json(response.content, strict=True)
    body = json.loads(response.content)
    assert parsed.model_dump(mode="json", exclude_unset=True, by_alias=True) == body
    return body


def _forbids_extra(model: type[BaseModel], seen: set | None = None) -> bool:
    seen = set() if seen is None else seen
    if model in seen:
        return True
    seen.add(model)
    if model.model_config.get("extra") != "forbid":
        return False
    return all(_forbids_extra(inner, seen) for inner in _inner_models(model))


def _inner_models(model: type[BaseModel]):
    def walk(annotation):
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            yield annotation
        for argument in getattr(annotation, "__args__", ()) or ():
            yield from walk(argument)
        for extra in getattr(annotation, "__metadata__", ()) or ():
            yield from walk(extra)

    for field in model.model_fields.values():
        yield from walk(field.annotation)


def _cells(chart: dict[str, Any]) -> list[dict[str, Any]]:
    return [cell for row in chart["rows"] for cell in row["cells"]]


def test_chart_bodies_are_exactly_their_documented_model(factory):
    client = factory.operator()
    reviewer = factory.reviewer()
    plain = factory.vessel(client)
    flagged = factory.vessel(client, name="Flagged", particulars=FLAGGED, seat_rows=FLAGGED_ROWS, registration_number=None)
    approved, _ = factory.approved_vessel(client, reviewer)
    route = client.post(f"{API}/vessels/{plain['id']}/routes", json={
        "name": "Harbour run", "length_km": 35.0, "band_periods": [{"band_m": 1.0, "t1_s": 4.2}, {"band_m": 2.0, "t1_s": 5.5}]})
    assert route.status_code == 201, route.text

    charts = []
    for vessel in (plain, flagged):
        for query in CHART_QUERIES:
            charts.append(_strict(ChartOut, client.get(f"{API}/vessels/{vessel['id']}/chart", params=query)))
    charts.append(_strict(ChartOut, client.get(f"{API}/vessels/{flagged['id']}/chart", params={"criterion": "hsc"})))  # lcg_ss
    charts.append(_strict(ChartOut, client.get(f"{API}/vessels/{plain['id']}/chart", params={"route": route.json()["id"]})))
    charts.append(_strict(ChartOut, client.get(f"{API}/vessels/{approved['id']}/chart")))  # the approved chart, as submitted
    charts.append(_strict(ChartOut, reviewer.get(f"{API}/vessels/{approved['id']}/chart")))
    charts.append(_strict(ChartOut, client.get(f"{API}/vessels/{plain['id']}/chart")))  # again: from the cache

    for body, options in ((exship1_vessel_body(), {}), ({"particulars": FLAGGED, "seat_rows": FLAGGED_ROWS},
                                                       {"bands_m": [1, 2, 3.5], "criterion": {"kind": "hsc"}, "seat_impact": False})):
        estimate = {"particulars": body["particulars"], "seat_rows": body["seat_rows"], "options": options}
        charts.append(_strict(EstimateChartOut, client.post(f"{API}/estimate/chart", json=estimate)))

    # What the bodies above reached, so that "with and without" is a fact of this run, not a hope.
    cells = [cell for chart in charts for cell in _cells(chart)]
    assert set(Counter(cell["status"] for cell in cells)) == {"service", "limit", "below_min"}
    impacts = [cell["impact"] for cell in cells if cell["impact"] is not None]
    assert impacts and any(cell["impact"] is None for cell in cells)
    assert {impact["risk"] for impact in impacts} == {"none", "caution", "danger"}
    assert any(impact["impact_velocity_mps"] is not None for impact in impacts)
    assert any(impact["impact_velocity_mps"] is None and impact["lift_off"] for impact in impacts)  # beyond the model
    assert any(cell["encounters"] is not None for cell in cells) and any(cell["encounters"] is None for cell in cells)
    assert any(cell["flags"] for cell in cells) and any(chart["flags"] and chart["warnings"] for chart in charts)
    assert {chart["criterion"]["kind"] for chart in charts} == {"downward", "upward", "hsc"}
    assert {chart["criterion"]["statistic"] for chart in charts} == {"max_1000", "voyage_max"}
    assert {chart["band_rule"] for chart in charts} == {"band_worst", "upper_edge"}
    assert any(chart["options"].get("route") and chart["options"].get("band_t1_s") for chart in charts)


def test_estimate_and_briefing_bodies_are_exactly_their_documented_model(factory):
    client = factory.operator()
    reviewer = factory.reviewer()
    plain = factory.vessel(client)
    approved, _ = factory.approved_vessel(client, reviewer)
    route = client.post(f"{API}/vessels/{plain['id']}/routes", json={"name": "Strait", "length_km": 22.0})
    assert route.status_code == 201, route.text
    particulars = exship1_vessel_body()["particulars"]

    for request in ({"particulars": particulars, "ss": 6.0, "speed_kn": 30.0, "hs_m": 1.0},
                    {"particulars": FLAGGED, "ss": [2.0, 5.0, 8.0], "speed_kn": 48.0, "hs_m": 3.5, "t1_s": 8.0, "mitigation": False}):
        _strict(AccelerationOut, client.post(f"{API}/estimate/acceleration", json=request))
    limits = [
        _strict(LimitSpeedOut, client.post(f"{API}/estimate/limit-speed", json=request))
        for request in ({"particulars": particulars, "ss": [5.6, 7.6], "hs_m": [0.4, 1.2, 1.9, 2.6]},
                        {"particulars": FLAGGED, "ss": [3.0, 8.0], "hs_m": [1.0, 3.5], "t1_s": 7.5, "mode": "jci2014",
                         "criterion": {"kind": "hsc"}})
    ]
    assert {status for body in limits for row in body["status"] for status in row} >= {"service", "limit", "suspend"}
    assert any(body["warnings"] for body in limits)

    briefings = [
        _strict(BriefingOut, client.get(f"{API}/vessels/{vessel['id']}/briefing", params=params))
        for vessel, params in ((plain, {"hs": 0.3}), (plain, {"hs": 1.4, "speed": 30}), (plain, {"hs": 2.6}),
                               (plain, {"hs": 1.0, "t1": 6.0, "route": route.json()["id"]}),
                               (approved, {"hs": 1.2}), (approved, {"hs": 1.9, "t1": 8.0, "speed": 20}))
    ]
    assert {b["verdict"] for b in briefings} == {"sail", "close_rows", "suspend"}
    assert {b["bounding_chart"]["source"] for b in briefings} == {"approved", "default"}
    assert any(b["route"] is not None for b in briefings) and any(b["options"] for b in briefings)
    rows = [row for b in briefings for row in b["rows"]]
    assert {row["status"] for row in rows} >= {"service", "limit", "suspend"}
    assert any(row["chart_cell"] is None for row in rows) and any(row["chart_cell"] is not None for row in rows)
    assert any(b["warnings"] for b in briefings)


def test_the_validation_report_is_exactly_its_documented_model(factory):
    report = _strict(ValidationReportOut, factory.anonymous().get(f"{API}/validation"))
    assert report["charts"] and report["cases"] and report["impact"] and report["errata"]


def test_health_and_readiness_are_exactly_their_documented_models(factory, app):
    from safespeed.app import HealthOut, ReadyOut

    assert _strict(HealthOut, factory.anonymous().get("/healthz"))["status"] == "ok"
    assert _strict(ReadyOut, factory.anonymous().get("/readyz")) == {"status": "ready"}
    paths = app.openapi()["paths"]
    for path, name in (("/healthz", "HealthOut"), ("/readyz", "ReadyOut")):
        assert paths[path]["get"]["responses"]["200"]["content"]["application/json"]["schema"] == {
            "$ref": f"#/components/schemas/{name}"
        }
    assert "503" in paths["/readyz"]["get"]["responses"]


def test_the_document_names_the_models_of_the_engine_endpoints(app):
    """Not `{}`: each engine endpoint's 200 refers to its model, and the models close their objects."""
    spec = app.openapi()
    expected = {
        ("get", "/vessels/{vessel_id}/chart"): "ChartOut",
        ("post", "/estimate/chart"): "EstimateChartOut",
        ("post", "/estimate/acceleration"): "AccelerationOut",
        ("post", "/estimate/limit-speed"): "LimitSpeedOut",
        ("get", "/vessels/{vessel_id}/briefing"): "BriefingOut",
        ("get", "/validation"): "ValidationReportOut",
    }
    for (method, path), name in expected.items():
        schema = spec["paths"][API + path][method]["responses"]["200"]["content"]["application/json"]["schema"]
        assert schema == {"$ref": f"#/components/schemas/{name}"}, (path, schema)
        assert spec["components"]["schemas"][name]["additionalProperties"] is False
