"""Bad input is a 422 problem+json naming the field and the allowed range, and changes nothing."""

from __future__ import annotations

import copy
import json

import pytest

from tests.conftest import exship1_vessel_body


def _with(path: str, value, body: dict | None = None) -> dict:
    body = copy.deepcopy(body or exship1_vessel_body())
    *parents, last = path.split(".")
    node = body
    for part in parents:
        node = node[int(part)] if part.isdigit() else node[part]
    if last.isdigit():
        node[int(last)] = value
    else:
        node[last] = value
    return body


NAN = float("nan")
BAD_VESSELS = [
    # (what, body, field named, allowed mentions)
    ("NaN", _with("particulars.lpp_m", NAN), "particulars.lpp_m", "finite"),
    ("Infinity", _with("particulars.beam_m", float("inf")), "particulars.beam_m", "finite"),
    ("string for a number", _with("particulars.lpp_m", "20"), "particulars.lpp_m", "finite"),
    ("bool for a number", _with("particulars.deadrise_deg", True), "particulars.deadrise_deg", "finite"),
    ("Lpp 0", _with("particulars.lpp_m", 0), "particulars.lpp_m", "> 0"),
    ("Lpp negative", _with("particulars.lpp_m", -3.0), "particulars.lpp_m", "> 0"),
    ("deadrise 90", _with("particulars.deadrise_deg", 90), "particulars.deadrise_deg", "<= 35.2"),
    ("deadrise 50: the method gives a negative G (R5)", _with("particulars.deadrise_deg", 50), "particulars.deadrise_deg", "<= 35.2"),
    ("ss above 10", _with("seat_rows.0.position.value", 10.5), "seat_rows.0.position.value", "0–10"),
    ("ss below 0", _with("seat_rows.2.position.value", -0.1), "seat_rows.2.position.value", "0–10"),
    ("metres beyond the hull", _with("seat_rows.1.position", {"ref": "from_fp_m", "value": 25.0}), "seat_rows.1.position.value", "0–20 m"),
    ("empty seat list", _with("seat_rows", []), "seat_rows", "at least 1"),
    ("seats not whole", _with("seat_rows.0.seats", 2.5), "seat_rows.0.seats", "whole"),
    ("unknown position ref", _with("seat_rows.0.position.ref", "from_bow"), "seat_rows.0.position.ref", "one of"),
    ("min above service", _with("particulars.min_speed_kn", 40.0), "particulars.min_speed_kn", "<= 34.5"),
    ("unknown field", _with("particulars.lpp", 20.0), "particulars.lpp", "no such field"),
    ("missing name", {k: v for k, v in exship1_vessel_body().items() if k != "name"}, "name", "required"),
    ("1e308 Lpp", _with("particulars.lpp_m", 1e308), "particulars.lpp_m", "<= 500"),
]


def _post_raw(client, url: str, body, method: str = "POST", headers: dict | None = None):
    # json.dumps writes NaN and Infinity as the bare words a hostile client would send.
    return client.request(method, url, content=json.dumps(body), headers={"content-type": "application/json", **(headers or {})})


def _assert_problem(response, field: str, allowed: str) -> None:
    assert response.status_code == 422, response.text
    assert response.headers["content-type"] == "application/problem+json"
    problem = response.json()
    assert problem["status"] == 422 and problem["title"]
    named = {e["field"]: e for e in problem["errors"]}
    assert field in named, problem
    assert allowed in (named[field]["allowed"] or ""), named[field]


@pytest.mark.parametrize(("what", "body", "field", "allowed"), BAD_VESSELS, ids=[b[0] for b in BAD_VESSELS])
def test_bad_vessel_is_refused_and_nothing_is_stored(factory, what, body, field, allowed):
    client = factory.operator()
    _assert_problem(_post_raw(client, "/api/v1/vessels", body), field, allowed)
    assert client.get("/api/v1/vessels").json()["total"] == 0


@pytest.mark.parametrize(
    ("patch", "field", "allowed"),
    [
        ({"particulars": {"lpp_m": NAN}}, "particulars.lpp_m", "finite"),
        ({"particulars": {"lpp_m": 0}}, "particulars.lpp_m", "> 0"),
        ({"particulars": {"lpp_m": "21"}}, "particulars.lpp_m", "finite"),
        ({"particulars": {"lpp_m": None}}, "particulars.lpp_m", "a value"),
        ({"seat_rows": []}, "seat_rows", "at least 1"),
        ({"seat_rows": [{"label": "x", "seats": 1, "position": {"ref": "ss", "value": 11}}]}, "seat_rows.0.position.value", "0–10"),
        # Shortening the hull pushes a row entered in metres out of it.
        ({"particulars": {"lpp_m": 2.0}, "seat_rows": [{"seats": 1, "position": {"ref": "from_ap_m", "value": 3.0}}]},
         "seat_rows.0.position.value", "0–2 m"),
    ],
)
def test_bad_patch_is_refused_and_the_vessel_is_unchanged(factory, patch, field, allowed):
    client = factory.operator()
    vessel = factory.vessel(client)
    url = f"/api/v1/vessels/{vessel['id']}"
    before = client.get(url)
    _assert_problem(_post_raw(client, url, patch, "PATCH", {"If-Match": before.headers["ETag"]}), field, allowed)
    after = client.get(url)
    assert after.headers["ETag"] == before.headers["ETag"] and after.content == before.content
    assert client.get(f"{url}/revisions").json()["total"] == 1


@pytest.mark.parametrize(
    ("body", "field", "allowed"),
    [
        ({"particulars": {"lpp_m": 20, "beam_m": 4, "deadrise_deg": 12.5, "service_speed_kn": 34.5}, "ss": [7.6], "hs_m": [NAN]},
         "hs_m.0", "finite"),
        ({"particulars": {"lpp_m": 20, "beam_m": 4, "deadrise_deg": 12.5, "service_speed_kn": 34.5}, "ss": [12.0], "hs_m": [1.0]},
         "ss.0", "<= 10"),
        ({"particulars": {"lpp_m": 0, "beam_m": 4, "deadrise_deg": 12.5, "service_speed_kn": 34.5}, "ss": [7.0], "hs_m": [1.0]},
         "particulars.lpp_m", "> 0"),
        ({"particulars": {"lpp_m": 20, "beam_m": 4, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "lcg_ss": None},
          "ss": [7.0], "hs_m": [1.0], "criterion": {"kind": "hsc"}}, "particulars.lcg_ss", "0–10"),
    ],
)
def test_bad_estimate_is_a_422_naming_the_field(factory, body, field, allowed):
    _assert_problem(_post_raw(factory.operator(), "/api/v1/estimate/limit-speed", body), field, allowed)


def test_bad_chart_options_are_a_422(factory):
    client = factory.operator()
    vessel = factory.vessel(client)
    bad = client.get(f"/api/v1/vessels/{vessel['id']}/chart", params={"bands": "1,abc"})
    _assert_problem(bad, "bands", "0.5,1")
    descending = client.post(
        "/api/v1/estimate/chart",
        json={"particulars": exship1_vessel_body()["particulars"], "seat_rows": exship1_vessel_body()["seat_rows"],
              "options": {"bands_m": [2.0, 1.0]}},
    )
    _assert_problem(descending, "options.bands_m", "ascending")
    _assert_problem(client.get(f"/api/v1/vessels/{vessel['id']}/chart", params={"mode": "fast"}), "mode", "one of")


def test_chart_query_errors_name_the_query_parameter_and_tiny_seas_name_the_sea(factory):
    """An error about a queried option names the parameter sent (`bands`, `min_speed`), not the body field
    the engine knows it by; a wave height of 1e-300 m is refused as a wave height, not blamed on the hull's
    deadrise (where the method's terms underflow)."""
    client = factory.operator()
    vid = factory.vessel(client)["id"]
    _assert_problem(client.get(f"/api/v1/vessels/{vid}/chart", params={"bands": "0.5,0.4"}), "bands", "ascending")
    _assert_problem(client.get(f"/api/v1/vessels/{vid}/chart", params={"min_speed": "99"}), "min_speed", "34.5")
    for bands in ("1e-300", "0.5,1e-300"):
        _assert_problem(client.get(f"/api/v1/vessels/{vid}/chart", params={"bands": bands}), "bands", ">= 0.01")
    _assert_problem(client.get(f"/api/v1/vessels/{vid}/briefing", params={"hs": "1e-300"}), "hs", "0.01")
    tiny = client.post(
        "/api/v1/estimate/chart",
        json={"particulars": exship1_vessel_body()["particulars"], "seat_rows": exship1_vessel_body()["seat_rows"],
              "options": {"bands_m": [1e-300]}},
    )
    _assert_problem(tiny, "options.bands_m.0", "0.01")


def test_warnings_name_the_input_the_caller_gave(factory):
    """Issue 26 item 13: a warning beside the number it touches names what the caller sent: the query's
    `bands` on a queried chart, `hs`/`t1` on a briefing, the body's fields on the vessel's own chart and
    on estimates, the forecast on departures (tests/forecasts)."""
    client = factory.operator()
    vessel = factory.vessel(client)
    url = f"/api/v1/vessels/{vessel['id']}"

    def fields(response) -> dict[str, str]:
        assert response.status_code == 200, response.text
        return {w["code"]: w["field"] for w in response.json()["warnings"]}

    queried = fields(client.get(f"{url}/chart", params={"bands": "0.5,1,4.5"}))
    assert queried["hs_m"] == queried["t1_s"] == queried["wavelength_m"] == "bands"
    assert queried["impact_model_range"] == "seat_impact"
    high = fields(client.get(f"{url}/briefing", params={"hs": 3.9}))
    assert high["hs_m"] == "hs" and high["t1_s"] == "t1"
    assert fields(client.get(f"{url}/briefing", params={"hs": 1.0, "t1": 12}))["t1_s"] == "t1"
    body = exship1_vessel_body()
    chart = client.post("/api/v1/estimate/chart", json={**{k: body[k] for k in ("particulars", "seat_rows")},
                                                        "options": {"bands_m": [0.5, 1.0, 4.5]}})
    assert fields(chart)["hs_m"] == "options.bands_m"
    long = factory.vessel(client, particulars={**body["particulars"], "lpp_m": 30.0})
    assert fields(client.get(f"/api/v1/vessels/{long['id']}/chart"))["lpp_m"] == "particulars.lpp_m"
    estimate = client.post("/api/v1/estimate/acceleration",
                           json={"particulars": body["particulars"], "ss": [7.6], "speed_kn": 30.0, "hs_m": 4.5})
    assert fields(estimate)["hs_m"] == "hs_m"


def test_envelope_inputs_are_computed_and_flagged_not_refused(factory):
    client = factory.operator()
    body = exship1_vessel_body()
    body["particulars"] |= {"lpp_m": 30.0, "deadrise_deg": 35.0}
    response = client.post("/api/v1/estimate/chart", json={"particulars": body["particulars"], "seat_rows": body["seat_rows"]})
    assert response.status_code == 200, response.text
    chart = response.json()
    assert {"lpp_m", "deadrise_deg"} <= set(chart["flags"])
    warned = {w["code"]: w for w in chart["warnings"]}
    assert warned["lpp_m"]["field"] == "particulars.lpp_m" and warned["lpp_m"]["message"] == "Lpp outside 13–25 m"
    stored = client.post("/api/v1/vessels", json=body)
    assert stored.status_code == 201


def test_nul_characters_and_huge_numbers_are_client_errors(factory):
    client = factory.operator()
    bad_name = client.post("/api/v1/vessels", json=exship1_vessel_body(name="Ferry\x00One"))
    _assert_problem(bad_name, "name", "U+0000")
    vessel = factory.vessel(client)
    assert client.get(f"/api/v1/vessels/{vessel['id']}/revisions/{2**40}").status_code == 422
    assert client.get("/api/v1/vessels", params={"offset": 2**70}).status_code == 422
    assert 400 <= factory.anonymous().get("/api/v1/verify/JCI-2026%00").status_code < 500
    assert 400 <= client.get("/api/v1/audit", params={"entity_id": "a\x00b"}).status_code < 500
