"""Every one-page sheet holds what the API lets in: the longest names and labels and the most seat
rows the request limits allow print on one page (they answered 500 "does not fit on one page")."""

from __future__ import annotations

import pytest

from tests.conftest import exship1_vessel_body
from tests.forecasts.makers import WAYPOINTS, csv_forecast, now_hour

from . import pdftools

LONG_NAME = "長" * 200
SQLITE = pytest.mark.parametrize("database", ["sqlite"], indirect=True)


def _vessel(client, rows: int, label_chars: int, name: str) -> dict:
    body = exship1_vessel_body(
        name=name,
        seat_rows=[
            {"label": f"{i + 1:02d}" + "席" * (label_chars - 2), "seats": 6, "position": {"ref": "ss", "value": 8.0 - 0.25 * i}}
            for i in range(rows)
        ],
    )
    response = client.post("/api/v1/vessels", json=body)
    assert response.status_code == 201, response.text
    return response.json()


def _route(client, vessel_id: str, name: str) -> dict:
    route = {"name": name, "length_km": 29.0, "waypoints": [{"lat": lat, "lon": lon} for lat, lon in WAYPOINTS]}
    response = client.post(f"/api/v1/vessels/{vessel_id}/routes", json=route)
    assert response.status_code == 201, response.text
    return response.json()


def _one_page(response) -> str:
    assert response.status_code == 200, response.text[:500]
    assert pdftools.info(response.content)["Pages"] == "1"
    return pdftools.text(response.content)


@SQLITE
@pytest.mark.parametrize(("rows", "label_chars", "name"), [(12, 40, "Long Rows"), (6, 10, LONG_NAME)])
def test_the_departures_sheet_holds_the_longest_labels_and_names(factory, rows, label_chars, name):
    operator = factory.operator()
    vessel = _vessel(operator, rows, label_chars, name)
    route = _route(operator, vessel["id"], name[:200])
    start = now_hour()
    data = csv_forecast(start, 30, lambda k: 0.6 + 0.05 * k, lambda k: 4.5, lambda k: 135.0, issued_at=start)
    upload = operator.post(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast",
                           files={"file": ("f.csv", data, "text/csv")})
    assert upload.status_code == 201, upload.text
    text = _one_page(operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures.pdf",
                                  params={"from": start.isoformat(), "hours": 24}))
    assert "01席" in text or "01" in text


@SQLITE
def test_the_briefing_sheet_holds_24_rows_and_a_200_character_route_name(factory):
    operator = factory.operator()
    vessel = _vessel(operator, 24, 40, "Exship Long")
    route = _route(operator, vessel["id"], LONG_NAME)
    _one_page(operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 1.2, "route": route["id"]}))
