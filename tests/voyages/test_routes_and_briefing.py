"""Vessel routes, voyage-exposure charts (?route=), the morning briefing and the public validation
report — over HTTP, on SQLite and PostgreSQL (the `factory` fixture)."""

from __future__ import annotations

import math

import pytest

from safespeed.method import Criterion, Hull, SeatRow, build_chart
from safespeed.method.briefing import build_briefing
from safespeed.method.exposure import encounter_count

EXSHIP1 = Hull(20.0, 4.0, 12.5)
SEATS = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]
ROUTE = {"name": "Kagoshima–Yakushima", "length_km": 30.0, "band_periods": [{"band_m": 1.0, "t1_s": 4.5}]}


def _route(client, vessel_id, body=ROUTE):
    response = client.post(f"/api/v1/vessels/{vessel_id}/routes", json=body)
    assert response.status_code == 201, response.text
    return response.json()


def test_route_crud_and_audit(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    assert route["name"] == ROUTE["name"] and route["length_km"] == 30.0
    assert route["band_periods"] == [{"band_m": 1.0, "t1_s": 4.5}]
    listed = operator.get(f"/api/v1/vessels/{vessel['id']}/routes").json()
    assert listed["total"] == 1 and listed["items"][0]["id"] == route["id"]
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}").json() == route
    assert operator.delete(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}").status_code == 204
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}").status_code == 404
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes").json()["total"] == 0


def test_chart_over_a_route_uses_its_encounters_and_periods(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/chart", params={"route": route["id"]})
    assert response.status_code == 200, response.text
    chart = response.json()
    expected = build_chart(EXSHIP1, SEATS, 34.5, criterion=Criterion(route_length_km=30.0),
                           band_t1_s=[3.86 * math.sqrt(0.5), 4.5, 3.86 * math.sqrt(1.5), 3.86 * math.sqrt(2.0)]).as_dict()
    assert chart["criterion"]["statistic"] == "voyage_max" and chart["criterion"]["route_length_km"] == 30.0
    assert chart["options"]["route"] == {"id": route["id"], "name": ROUTE["name"]}
    assert chart["options"]["band_t1_s"][1] == 4.5
    for got, want in zip(chart["rows"], expected["rows"]):
        for a, b in zip(got["cells"], want["cells"]):
            assert (a["status"], a["speed_kn"]) == (b["status"], b["speed_kn"])
            assert a["encounters"] == pytest.approx(b["encounters"], rel=1e-12)
    cell = chart["rows"][0]["cells"][1]
    assert cell["encounters"] == pytest.approx(float(encounter_count(30.0, cell["speed_exact_kn"], 4.5)), rel=1e-12)
    plain = operator.get(f"/api/v1/vessels/{vessel['id']}/chart").json()
    assert plain["digest"] != chart["digest"] and plain["rows"][0]["cells"][1]["encounters"] is None


def test_briefing_equals_the_chart_limit_speeds_for_the_same_sea(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    chart = operator.get(f"/api/v1/vessels/{vessel['id']}/chart").json()
    for j, band in enumerate(chart["bands_m"]):
        brief = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": band}).json()
        for chart_row, row in zip(chart["rows"], brief["rows"]):
            cell = chart_row["cells"][j]
            assert row["status"] == cell["status"]
            if cell["status"] == "service":
                assert row["max_speed_kn"] == 34.5
            else:  # capped cells too: the briefing caps over the chart's bands like the chart
                assert row["max_speed_exact_kn"] == pytest.approx(cell["speed_exact_kn"], abs=1e-7)


def test_briefing_with_route_and_crossing_speed(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing",
                            params={"hs": 1.0, "speed": 20.0, "route": route["id"]})
    assert response.status_code == 200, response.text
    brief = response.json()
    expected = build_briefing(EXSHIP1, SEATS, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0).as_dict()
    assert [r["close_at_crossing"] for r in brief["rows"]] == [r["close_at_crossing"] for r in expected["rows"]]
    labels = [r["label"] for r in brief["rows"]]
    assert [(o["speed_kn"], o["passage_min"], o["delay_min"]) for o in brief["options"]] == [
        (o["speed_kn"], o["passage_min"], o["delay_min"]) for o in expected["options"]]
    assert [o["closed_rows"] for o in brief["options"]] == [labels[: len(o["closed_rows"])] for o in expected["options"]]
    assert brief["route"]["id"] == route["id"] and brief["vessel"]["name"] == vessel["name"]
    slowest = brief["options"][0]
    assert slowest["delay_min"] == pytest.approx(
        30_000 / (slowest["speed_kn"] * 1852 / 3600) / 60 - 30_000 / (20.0 * 1852 / 3600) / 60, abs=0.2)


@pytest.mark.parametrize(
    ("params", "field"),
    [({"hs": 0}, "hs"), ({"hs": "x"}, "hs"), ({}, "hs"), ({"hs": 1, "speed": 40}, "speed"), ({"hs": 1, "t1": -1}, "t1")],
)
def test_briefing_bad_input(factory, params, field):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params=params)
    assert response.status_code == 422 and response.headers["content-type"].startswith("application/problem+json")
    assert field in [e["field"] for e in response.json()["errors"]]


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"name": "x", "length_km": 0}, "length_km"),
        ({"name": "x", "length_km": "30"}, "length_km"),
        ({"name": "", "length_km": 30}, "name"),
        ({"name": "x", "length_km": 30, "band_periods": [{"band_m": 1, "t1_s": 4}, {"band_m": 1, "t1_s": 5}]},
         "band_periods"),
    ],
)
def test_route_bad_input_stores_nothing(factory, body, field):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json=body)
    assert response.status_code == 422
    assert any(e["field"].startswith(field) for e in response.json()["errors"])
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes").json()["total"] == 0


def test_routes_are_tenant_private_and_editor_only(factory):
    org_a = factory.organisation("operator")
    a, b = factory.operator(organisation=org_a), factory.operator()
    vessel = factory.vessel(a)
    route = _route(a, vessel["id"])
    for path in (f"/api/v1/vessels/{vessel['id']}/routes", f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}",
                 f"/api/v1/vessels/{vessel['id']}/briefing?hs=1"):
        assert b.get(path).status_code == 404
    assert b.post(f"/api/v1/vessels/{vessel['id']}/routes", json=ROUTE).status_code == 404
    assert b.delete(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}").status_code == 404
    other = factory.vessel(b)
    assert b.get(f"/api/v1/vessels/{other['id']}/chart", params={"route": route["id"]}).status_code == 404
    viewer = factory.operator(role="viewer", organisation=org_a)
    assert viewer.post(f"/api/v1/vessels/{vessel['id']}/routes", json=ROUTE).status_code == 403
    reviewer = factory.reviewer()
    assert reviewer.post(f"/api/v1/vessels/{vessel['id']}/routes", json=ROUTE).status_code in (403, 404)
    assert a.get(f"/api/v1/vessels/{vessel['id']}/routes").json()["total"] == 1


def test_public_validation_report(factory):
    public = factory.anonymous()
    response = public.get("/api/v1/validation")
    assert response.status_code == 200
    report = response.json()
    assert report["summary"]["chart_cells"] == 144 and report["summary"]["jci2014_matches"] == 143
    row1 = next(c for c in report["charts"] if c["vessel"] == "exship1" and c["seat_row"] == "1" and c["band_m"] == 1.0)
    assert row1["published"] == "10.6" and row1["jci2014"] == "10.6"
