"""422 bodies: every field error carries a stable code and parameters (docs/contract.md), names only
public fields, never engine internals or numpy text, lists at most 50 errors, and a body of 75,000
unknown keys gets a small answer before pydantic lists them."""

from __future__ import annotations

import json

import numpy as np
import pytest

from safespeed.hardening import MAX_JSON_MEMBERS
from safespeed.method.errors import InvalidInput
from safespeed.problems import ERROR_CODES, MAX_FIELD_ERRORS, invalid_input_problem
from tests.conftest import exship1_vessel_body

sqlite_only = pytest.mark.parametrize("database", ["sqlite"], indirect=True)
API = "/api/v1"
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0}
INTERNALS = ("accel_g", "n_encounters", "search_from_kn", "ceilings", "band_t1_s", "array(", "dtype")


def _estimate(**overrides):
    body = {"particulars": dict(PARTICULARS), "seat_rows": [{"label": "1", "position": {"ref": "ss", "value": 7.6}}]}
    body.update(overrides)
    return body


def _errors(response) -> list[dict]:
    assert response.status_code == 422, response.text[:500]
    assert response.headers["content-type"] == "application/problem+json"
    errors = response.json()["errors"]
    for error in errors:
        assert error["code"] in ERROR_CODES and isinstance(error["params"], dict), error
        assert set(error) == {"field", "message", "allowed", "code", "params"}
    return errors


@sqlite_only
@pytest.mark.parametrize("path, body, field, code, params", [
    ("/vessels", {k: v for k, v in exship1_vessel_body().items() if k != "particulars"}, "particulars", "required", {}),
    ("/vessels", exship1_vessel_body(particulars={**PARTICULARS, "lpp_m": -1}), "particulars.lpp_m", "out_of_range", {"gt": 0}),
    ("/vessels", exship1_vessel_body(particulars={**PARTICULARS, "lpp_m": "long"}), "particulars.lpp_m", "invalid_type",
     {"type": "number"}),
    ("/vessels", exship1_vessel_body(name=""), "name", "too_short", {"min_length": 1}),
    ("/vessels", exship1_vessel_body(seat_rows=[{"label": "x", "seats": 1, "position": {"ref": "ss", "value": 5}}] * 101),
     "seat_rows", "too_long", {"max_length": 100}),
    ("/vessels", exship1_vessel_body(seat_rows=[{"label": "a", "seats": 1, "position": {"ref": "ss", "value": v}} for v in (5, 6)]),
     "seat_rows.1.label", "duplicate", {"value": "a"}),
    ("/vessels", exship1_vessel_body(seat_rows=[{"label": "a", "seats": 1, "position": {"ref": "ss", "value": 11}}]),
     "seat_rows.0.position.value", "out_of_range", {"ge": 0, "le": 10, "unit": "ss"}),
    ("/vessels", exship1_vessel_body(colour="red"), "colour", "unknown_field", {}),
    ("/estimate/chart.pdf", {**_estimate(), "name": "x", "lang": "de"}, "lang", "not_one_of", {"allowed": ["ja", "en"]}),
    ("/estimate/chart", _estimate(options={"bands_m": [2.0, 1.0]}), "options.bands_m", "not_ascending", {}),
])
def test_field_errors_carry_a_stable_code_and_parameters(factory, path, body, field, code, params):
    errors = _errors(factory.operator().post(f"{API}{path}", json=body))
    assert {"field": field, "code": code, "params": params} in [
        {"field": e["field"], "code": e["code"], "params": e["params"]} for e in errors], errors


@sqlite_only
def test_at_most_fifty_errors_and_the_rest_counted(factory):
    body = exship1_vessel_body(**{f"unknown_{i}": i for i in range(MAX_FIELD_ERRORS + 10)})
    response = factory.operator().post(f"{API}/vessels", json=body)
    errors = _errors(response)
    assert len(errors) == MAX_FIELD_ERRORS and {e["code"] for e in errors} == {"unknown_field"}
    assert "10 more" in response.json()["detail"]


@sqlite_only
def test_a_megabyte_of_unknown_keys_gets_a_small_422_naming_the_body(factory):
    body = _estimate(**{f"k{i}": 1 for i in range(75_000)})
    raw = json.dumps(body).encode()
    assert 900_000 < len(raw) < 1_000_000
    response = factory.operator().post(f"{API}/estimate/chart", content=raw, headers={"Content-Type": "application/json"})
    errors = _errors(response)
    assert len(response.content) < 1000
    assert errors == [{"field": "body", "message": "too many object members", "allowed": f"at most {MAX_JSON_MEMBERS} object members",
                       "code": "too_long", "params": {"max_members": MAX_JSON_MEMBERS}}]
    # A real body stays far below the limit: the largest vessel the schema allows.
    largest = exship1_vessel_body(seat_rows=[{"label": f"r{i}", "seats": 9, "position": {"ref": "ss", "value": 1 + i * 0.3}}
                                             for i in range(24)])
    assert json.dumps(largest).count(":") * 5 < MAX_JSON_MEMBERS


@sqlite_only
@pytest.mark.parametrize("path, body", [
    ("/estimate/acceleration", {"particulars": PARTICULARS, "ss": [5.0], "speed_kn": 20, "hs_m": 1.0, "t1_s": 5e-324}),
    ("/estimate/acceleration", {"particulars": PARTICULARS, "ss": [5.0], "speed_kn": 5e-324, "hs_m": 5e-324}),
    ("/estimate/acceleration", {"particulars": {**PARTICULARS, "lpp_m": 5e-324}, "ss": [5.0], "speed_kn": 20, "hs_m": 1.0}),
    ("/estimate/limit-speed", {"particulars": PARTICULARS, "ss": [5.0], "hs_m": [5e-324], "t1_s": 5e-324}),
    ("/estimate/chart", _estimate(options={"bands_m": [5e-324]})),
    ("/estimate/chart", _estimate(options={"criterion": {"kind": "downward", "threshold_g": 5e-324}})),
    ("/estimate/chart", _estimate(particulars={**PARTICULARS, "beam_m": 5e-324})),
])
def test_extreme_allowed_inputs_name_public_fields_only(factory, path, body):
    response = factory.operator().post(f"{API}{path}", json=body)
    assert response.status_code in (200, 422), response.text[:300]
    if response.status_code == 422:
        for error in _errors(response):
            assert error["field"].split(".")[0] in set(body) | {"body"}, error
        assert not any(name in response.text for name in INTERNALS), response.text


def test_an_engine_internal_is_reported_as_the_body_without_numpy_text():
    problem = invalid_input_problem(InvalidInput("accel_g", np.array([5e-324, 1.0]), ">= 0"), {"lpp_m": "particulars.lpp_m"})
    body = json.dumps(problem.body())
    assert problem.errors[0].field == "body" and problem.errors[0].code == "method_domain"
    assert "accel_g" not in body and "[" not in problem.errors[0].message and "5e-324" not in body
    public = invalid_input_problem(InvalidInput("lpp_m", np.array([5e-324]), "> 0"), {"lpp_m": "particulars.lpp_m"})
    assert public.errors[0].field == "particulars.lpp_m" and public.errors[0].message == "particulars.lpp_m=4.94066e-324 is invalid"
