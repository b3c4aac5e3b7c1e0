"""The stateless estimates give the engine's numbers: validation vessel exship1 in JCI-2014 mode
reproduces the published limit-speed guide."""

from __future__ import annotations

import math

from tests.conftest import exship1_vessel_body
from tests.validation_data import PUBLISHED_BANDS_M, particulars, published_chart

from safespeed.method import Hull, vertical_acceleration


def _exship1_particulars() -> dict:
    return particulars()["exship1"] | {"min_speed_kn": 5.0}


def test_limit_speed_of_exship1_row_1_at_1_m_is_10_6_kn(factory):
    client = factory.operator()
    response = client.post(
        "/api/v1/estimate/limit-speed",
        json={"particulars": _exship1_particulars(), "ss": [7.6], "hs_m": [0.5, 1.0], "mode": "jci2014"},
    )
    assert response.status_code == 200, response.text
    speeds = response.json()["speed_kn"]
    assert speeds[0][0] is None  # service speed holds at 0.5 m
    assert round(speeds[0][1], 1) == 10.6


def test_exact_limit_speed_is_printed_rounded_down(factory):
    """Issue 24 item 8: 10.59 kn is a 10.5 kn limit in exact mode (JCI-2014 mode prints 10.6, as published)."""
    client = factory.operator()
    response = client.post(
        "/api/v1/estimate/limit-speed", json={"particulars": _exship1_particulars(), "ss": [7.6], "hs_m": [1.0]}
    )
    assert response.status_code == 200, response.text
    got = response.json()
    assert got["mode"] == "exact" and 10.55 < got["speed_exact_kn"][0][0] < 10.6
    assert got["speed_kn"][0][0] == 10.5


def test_estimate_chart_reproduces_the_published_exship1_guide(factory):
    client = factory.token_client(factory.organisation("operator"))
    published = published_chart("exship1")
    seat_rows = [{"label": row["seat_row"], "seats": 1, "position": {"ref": "ss", "value": float(row["ss"])}} for row in published]
    response = client.post(
        "/api/v1/estimate/chart",
        json={"particulars": _exship1_particulars(), "seat_rows": seat_rows, "options": {"mode": "jci2014"}},
    )
    assert response.status_code == 200, response.text
    chart = response.json()
    assert chart["bands_m"] == list(PUBLISHED_BANDS_M) and chart["mode"] == "jci2014"
    for row, printed in zip(chart["rows"], published):
        for cell, band in zip(row["cells"], PUBLISHED_BANDS_M):
            expected = printed[f"Hw_{band:.1f}"]
            if expected == "SERVICE":
                assert cell["status"] == "service"
            elif expected == "LE5":
                assert cell["status"] == "below_min"
            else:
                assert cell["status"] == "limit" and cell["speed_kn"] == float(expected), (row["label"], band, cell)


def test_estimate_acceleration_equals_the_engine(factory):
    client = factory.operator()
    body = {"particulars": exship1_vessel_body()["particulars"], "ss": [7.6, 5.0], "speed_kn": 25.0, "hs_m": 1.2}
    response = client.post("/api/v1/estimate/acceleration", json=body)
    assert response.status_code == 200, response.text
    expected = vertical_acceleration(Hull(20.0, 4.0, 12.5), [7.6, 5.0], 25.0, 1.2)
    got = response.json()
    assert got["ss"] == [7.6, 5.0]
    for direction in ("down", "up"):
        stats = getattr(expected, direction)
        for name in ("mean_g", "significant_g", "max_1000_g"):
            assert got[direction][name] == list(getattr(stats, name))
    assert math.isclose(got["froude"], float(expected.froude[0]))
    assert got["flags"] == [[], []]


def test_estimates_need_a_login(factory):
    body = {"particulars": _exship1_particulars(), "ss": [7.6], "hs_m": [1.0]}
    assert factory.anonymous().post("/api/v1/estimate/limit-speed", json=body).status_code == 401


def test_a_route_criterion_gives_the_engines_voyage_chart(factory):
    from safespeed.method import Criterion, SeatRow, build_chart

    client = factory.operator()
    body = exship1_vessel_body()
    response = client.post(
        "/api/v1/estimate/chart",
        json={"particulars": body["particulars"], "seat_rows": body["seat_rows"],
              "options": {"criterion": {"kind": "downward", "route_length_km": 30.0}}},
    )
    assert response.status_code == 200, response.text
    seats = [SeatRow(r["position"]["value"], r["label"]) for r in body["seat_rows"]]
    expected = build_chart(Hull(20.0, 4.0, 12.5), seats, 34.5, criterion=Criterion(route_length_km=30.0)).as_dict()
    assert {key: response.json()[key] for key in expected} == expected
    assert response.json()["criterion"]["statistic"] == "voyage_max"

    upward = client.post(
        "/api/v1/estimate/chart",
        json={"particulars": body["particulars"], "seat_rows": body["seat_rows"],
              "options": {"criterion": {"kind": "upward", "route_length_km": 30.0}}},
    )
    assert upward.status_code == 422
    assert upward.json()["errors"][0]["field"] == "options.criterion.route_length_km"
