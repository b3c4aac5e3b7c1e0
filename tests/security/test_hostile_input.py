"""Hostile and broken input, on SQLite and PostgreSQL: each value gets a 4xx problem+json naming the
field (with the allowed range where there is one), as a new vessel, as an edit of a stored one and
as a stateless estimate; and the stored vessel is unchanged, compared as a full dump of everything
the API shows about it. Names in any script are accepted and come back exactly."""

from __future__ import annotations

import copy
import json

import pytest

from safespeed.vessels.schemas import MAX_SEAT_ROWS
from tests.conftest import exship1_vessel_body

API = "/api/v1"
RAW = object()  # marks a value that JSON cannot carry; it is spliced into the body text instead


def _row(label: str, ss: float) -> dict:
    return {"label": label, "seats": 4, "position": {"ref": "ss", "value": ss}}


# (case, dotted path in the body, value or (RAW, text), field the 422 must name, words the allowed range has,
#  "|" between alternatives)
HOSTILE = [
    ("NaN", "particulars.lpp_m", (RAW, "NaN"), "particulars.lpp_m", "finite"),
    ("Infinity", "particulars.beam_m", (RAW, "Infinity"), "particulars.beam_m", "finite"),
    ("-Infinity", "particulars.service_speed_kn", (RAW, "-Infinity"), "particulars.service_speed_kn", "finite"),
    ("1e309 overflows to inf", "particulars.deadrise_deg", (RAW, "1e309"), "particulars.deadrise_deg", "finite"),
    ("1e308", "particulars.lpp_m", 1e308, "particulars.lpp_m", "<= 500"),
    ("1e308 speed", "particulars.service_speed_kn", 1e308, "particulars.service_speed_kn", "<= 100"),
    ("-0 length", "particulars.lpp_m", -0.0, "particulars.lpp_m", "> 0"),
    ("Lpp 0", "particulars.lpp_m", 0, "particulars.lpp_m", "> 0"),
    ("string for a number", "particulars.lpp_m", "20", "particulars.lpp_m", "finite"),
    ("string for seats", "seat_rows.0.seats", "6", "seat_rows.0.seats", "whole"),
    ("float seats", "seat_rows.0.seats", 6.5, "seat_rows.0.seats", "whole"),
    ("bool for a number", "particulars.beam_m", True, "particulars.beam_m", "finite"),
    ("null for a number", "particulars.beam_m", None, "particulars.beam_m", "finite|a value"),
    ("subnormal beam (Lpp/B overflows)", "particulars.beam_m", 5e-324, "particulars.beam_m", "Lpp/B 0.25–30"),
    ("beam five times the length", "particulars.beam_m", 100.0, "particulars.beam_m", "Lpp/B 0.25–30"),
    ("beta 89", "particulars.deadrise_deg", 89.0, "particulars.deadrise_deg", "<= 35.2"),
    ("negative beta", "particulars.deadrise_deg", -5.0, "particulars.deadrise_deg", ">= 1.1"),
    ("ss above 10", "seat_rows.2.position.value", 10.5, "seat_rows.2.position.value", "0–10"),
    ("ss below 0", "seat_rows.0.position.value", -0.1, "seat_rows.0.position.value", "0–10"),
    ("metres past the bow", "seat_rows.1.position", {"ref": "from_ap_m", "value": 25.0}, "seat_rows.1.position.value", "0–20 m"),
    ("empty seat list", "seat_rows", [], "seat_rows", "at least 1"),
    ("1,000 seat rows", "seat_rows", [_row(f"r{i}", 5 + (i % 50) / 20) for i in range(1000)], "seat_rows", f"at most {MAX_SEAT_ROWS}"),
    ("duplicate rows", "seat_rows", [_row("row 1", 7.6), _row("row 2", 7.0), _row("row 1", 7.6)], "seat_rows.2.label", "once"),
    ("unknown position reference", "seat_rows.0.position.ref", "from_midship_m", "seat_rows.0.position.ref", "one of"),
    ("unknown field", "particulars.lpp_ft", 65.6, "particulars.lpp_ft", "no such field"),
    ("minimum above service speed", "particulars.min_speed_kn", 40.0, "particulars.min_speed_kn", "<= 34.5"),
    ("NUL in a name", "name", "Exship\x00One", "name", "U+0000"),
    ("NUL in a label", "seat_rows.0.label", "row\x001", "seat_rows.0.label", "U+0000"),
    ("a 1,000-character label", "seat_rows.0.label", "x" * 1000, "seat_rows.0.label", "at most 40"),
]


def _set(body: dict, path: str, value) -> dict:
    body = copy.deepcopy(body)
    *parents, last = path.split(".")
    node = body
    for part in parents:
        node = node[int(part)] if part.isdigit() else node[part]
    if last.isdigit():
        node[int(last)] = value
    else:
        node[last] = value
    return body


def _encoded(body: dict, path: str, value) -> bytes:
    if isinstance(value, tuple) and value[0] is RAW:
        marker = "__RAW_VALUE__"
        return json.dumps(_set(body, path, marker)).replace(f'"{marker}"', value[1]).encode()
    return json.dumps(_set(body, path, value)).encode()


def _dump(client, vessel_id: str) -> dict:
    """Everything the API shows about a vessel: the vessel and its ETag, every revision, its chart."""
    url = f"{API}/vessels/{vessel_id}"
    vessel = client.get(url)
    revisions = client.get(f"{url}/revisions?limit=200").json()
    return {
        "vessel": vessel.text,
        "etag": vessel.headers["ETag"],
        "revisions": [client.get(f"{url}/revisions/{r['number']}").text for r in revisions["items"]],
        "chart": client.get(f"{url}/chart").text,
        "count": client.get(f"{API}/vessels?archived=true").json()["total"],
    }


def _assert_names_the_field(response, field: str, allowed: str, case: str) -> None:
    assert 400 <= response.status_code < 500, (case, response.status_code, response.text[:300])
    assert response.headers["content-type"] == "application/problem+json", case
    errors = response.json()["errors"]
    named = [e for e in errors if e["field"] == field]
    assert named, (case, field, errors)
    assert any(word in (e["allowed"] or "") for e in named for word in allowed.split("|")), (case, allowed, named)


def test_each_hostile_value_is_refused_at_its_field_and_nothing_stored_changes(factory):
    client = factory.operator("editor")
    stored = factory.vessel(client, name="高速船 はやぶさ")
    before = _dump(client, stored["id"])
    base = exship1_vessel_body()
    headers = {"content-type": "application/json"}
    for case, path, value, field, allowed in HOSTILE:
        created = client.post(f"{API}/vessels", content=_encoded(base, path, value), headers=headers)
        _assert_names_the_field(created, field, allowed, f"POST {case}")

        patch_body = {"particulars": base["particulars"], "seat_rows": base["seat_rows"]}
        if path.startswith(("particulars", "seat_rows")):
            patched = client.patch(f"{API}/vessels/{stored['id']}", content=_encoded(patch_body, path, value),
                                   headers={**headers, "If-Match": before["etag"]})
            _assert_names_the_field(patched, field, allowed, f"PATCH {case}")

            estimate = {"particulars": base["particulars"], "seat_rows": base["seat_rows"]}
            estimated = client.post(f"{API}/estimate/chart", content=_encoded(estimate, path, value), headers=headers)
            _assert_names_the_field(estimated, field, allowed, f"estimate {case}")
    assert _dump(client, stored["id"]) == before


def test_a_10_mb_edit_is_413_and_the_vessel_is_unchanged(factory):
    client = factory.operator("editor")
    stored = factory.vessel(client)
    before = _dump(client, stored["id"])
    big = json.dumps({"hull_type_note": "x" * 10_000_000}).encode()
    response = client.patch(f"{API}/vessels/{stored['id']}", content=big,
                            headers={"content-type": "application/json", "If-Match": before["etag"]})
    assert response.status_code == 413 and response.headers["content-type"] == "application/problem+json"
    assert _dump(client, stored["id"]) == before


NAMES = [
    "高速船 はやぶさ 第三号",  # Japanese
    "🚤⚓️🌊 Ferry 👩‍👩‍👧‍👦",  # emoji, incl. a ZWJ sequence
    "سفينة الركاب السريعة",  # Arabic, right-to-left
    "ספינה מהירה \u202eevil\u202c",  # Hebrew with explicit RTL override characters
    "Åsgårdstrand ǅ ﬁ e\u0301",  # combining accent and ligatures: kept as sent, not normalised
]


@pytest.mark.parametrize("name", NAMES)
def test_names_in_any_script_are_accepted_and_round_trip_exactly(factory, name):
    client = factory.operator("editor")
    body = exship1_vessel_body(name=name, hull_type_note=f"note: {name}")
    body["seat_rows"][0]["label"] = name[:40]
    created = client.post(f"{API}/vessels", json=body)
    assert created.status_code == 201, created.text
    vessel_id = created.json()["id"]
    vessel = client.get(f"{API}/vessels/{vessel_id}").json()
    assert vessel["name"] == name and vessel["hull_type_note"] == f"note: {name}"
    assert vessel["current_revision"]["seat_rows"][0]["label"] == name[:40]
    chart = client.get(f"{API}/vessels/{vessel_id}/chart").json()
    assert chart["inputs"]["vessel"]["name"] == name and chart["rows"][0]["label"] == name[:40]
    assert name in [v["name"] for v in client.get(f"{API}/vessels").json()["items"]]


def test_minus_zero_where_zero_is_allowed_is_stored_as_zero(factory):
    client = factory.operator("editor")
    body = exship1_vessel_body(gross_tonnage=-0.0)
    body["seat_rows"][0]["position"] = {"ref": "from_ap_m", "value": -0.0}
    created = client.post(f"{API}/vessels", json=body)
    assert created.status_code == 201, created.text
    vessel = client.get(f"{API}/vessels/{created.json()['id']}").json()
    assert vessel["gross_tonnage"] == 0 and vessel["current_revision"]["seat_rows"][0]["ss"] == 0
    assert client.get(f"{API}/vessels/{created.json()['id']}/chart").status_code == 200
