"""The per-process chart caches never serve a stale chart, another tenant's chart or a chart to a
revoked token: an edit makes a new revision and a new chart; an estimate with any input changed is a
new key; the cached bytes equal a fresh computation; the caches sit behind authentication."""

from __future__ import annotations

import json

from safespeed.vessels import charts
from safespeed.vessels import engine
from tests.conftest import exship1_vessel_body

API = "/api/v1"


def test_an_edit_makes_a_new_chart_and_the_old_revision_keeps_its_own(factory):
    client = factory.operator("editor")
    vessel = factory.vessel(client)
    url = f"{API}/vessels/{vessel['id']}"
    first = client.get(f"{url}/chart")
    hits = charts.CACHE.hits
    again = client.get(f"{url}/chart")
    assert first.status_code == 200 and first.content == again.content
    assert charts.CACHE.hits >= hits + 1, "the second came from the cache: the revision's default chart"
    patched = client.patch(url, json={"particulars": {"service_speed_kn": 28.0}}, headers={"If-Match": client.get(url).headers["ETag"]})
    assert patched.status_code == 200
    after = client.get(f"{url}/chart")
    assert after.json()["digest"] != first.json()["digest"]
    assert after.json()["service_speed_kn"] == 28.0 and first.json()["service_speed_kn"] == 34.5
    assert after.json()["inputs"]["vessel"]["revision"] == 2
    old = client.get(f"{url}/chart", params={"revision": 1})
    assert old.content == first.content


def test_estimates_are_keyed_by_every_input_and_equal_a_fresh_computation(factory):
    client = factory.operator("editor")
    body = {k: v for k, v in exship1_vessel_body().items() if k in ("particulars", "seat_rows")}
    first = client.post(f"{API}/estimate/chart", json=body)
    assert first.status_code == 200 and first.headers["content-type"] == "application/json"
    hits = charts.CACHE.hits
    assert client.post(f"{API}/estimate/chart", json=body).content == first.content
    assert charts.CACHE.hits == hits + 1

    particulars = {**body["particulars"], "lcg_ss": None}
    rows = engine.seat_rows_with_ss(body["seat_rows"], particulars["lpp_m"])
    options = engine.resolved_options({}, particulars)
    fresh = engine.compute_chart(particulars, rows, options)
    assert json.loads(first.content) == {**fresh, "seat_rows": rows, "options": options, "warnings": engine.warnings_for(fresh["flags"])}

    variants = [
        {**body, "seat_rows": [{**body["seat_rows"][0], "position": {"ref": "ss", "value": 7.5}}, *body["seat_rows"][1:]]},
        {**body, "particulars": {**body["particulars"], "deadrise_deg": 14.0}},
        {**body, "options": {"bands_m": [0.5, 1.0, 1.5, 2.0, 2.5]}},
        {**body, "options": {"mode": "jci2014"}},
        {**body, "seat_rows": [{**body["seat_rows"][0], "label": "renamed"}, *body["seat_rows"][1:]]},
    ]
    seen = {first.content}
    for variant in variants:
        response = client.post(f"{API}/estimate/chart", json=variant)
        assert response.status_code == 200, response.text
        assert response.content not in seen
        seen.add(response.content)


def test_the_caches_are_behind_authentication_and_tenancy(factory):
    admin = factory.operator("org_admin")
    vessel = factory.vessel(admin)
    body = {k: v for k, v in exship1_vessel_body().items() if k in ("particulars", "seat_rows")}
    created = admin.post(f"{API}/tokens", json={"name": "sms"}).json()
    sms = factory.anonymous()
    sms.headers["Authorization"] = f"Bearer {created['token']}"
    assert sms.get(f"{API}/vessels/{vessel['id']}/chart").status_code == 200  # warm
    assert sms.post(f"{API}/estimate/chart", json=body).status_code == 200
    other_tenant = factory.operator()
    assert other_tenant.get(f"{API}/vessels/{vessel['id']}/chart").status_code == 404
    assert admin.delete(f"{API}/tokens/{created['id']}").status_code == 204
    assert sms.get(f"{API}/vessels/{vessel['id']}/chart").status_code == 401
    assert sms.post(f"{API}/estimate/chart", json=body).status_code == 401
    assert factory.anonymous().post(f"{API}/estimate/chart", json=body).status_code == 401


def test_the_cached_chart_follows_submission_and_withdrawal(factory):
    operator = factory.operator("editor")
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert reviewer.get(url).status_code == 404  # never submitted: invisible to the inspection body
    default = operator.get(url).json()
    assert operator.get(url).json()["digest"] == default["digest"] and default["mode"] == "exact"
    assert reviewer.get(url).status_code == 404  # a warm cache changes nothing about who may see it

    submitted = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={"options": {"mode": "jci2014"}})
    assert submitted.status_code == 201
    for client in (operator, reviewer):  # now the submitted chart, whatever was cached before
        shown = client.get(url).json()
        assert shown["mode"] == "jci2014" and shown["digest"] == submitted.json()["chart_digest"]
    assert operator.post(f"{API}/submissions/{submitted.json()['id']}/withdraw").status_code == 200
    back = operator.get(url).json()
    assert back["mode"] == "exact" and back["digest"] == default["digest"]
    assert operator.get(url, headers={"If-None-Match": f'"{default["digest"]}"'}).status_code == 304


def test_a_warm_chart_runs_neither_the_engine_nor_a_chart_query(factory, monkeypatch):
    operator = factory.operator("editor")
    vessel = factory.vessel(operator)
    url = f"{API}/vessels/{vessel['id']}/chart"
    default = operator.get(url).json()
    submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={"options": {"mode": "jci2014"}}).json()
    submitted = operator.get(url).json()

    def cold(*args, **kwargs):
        raise AssertionError("a warm chart was computed or read again")

    monkeypatch.setattr(charts.COMPUTE, "submit", cold)
    for name in ("stored_chart", "revision_inputs"):
        monkeypatch.setattr(charts, name, cold)
    assert operator.get(url).json()["digest"] == submitted["digest"] == submission["chart_digest"]
    assert operator.post(f"{API}/submissions/{submission['id']}/withdraw").status_code == 200
    assert operator.get(url).json()["digest"] == default["digest"]
    monkeypatch.undo()
    charts.CACHE.clear()  # a cold cache: a draft's default chart is not stored (reads store nothing): computed again
    assert operator.get(url).json()["digest"] == default["digest"]
    again = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={})
    assert again.status_code == 201 and again.json()["chart_digest"] == default["digest"]
    charts.CACHE.clear()  # a cold cache: the submitted chart is stored, so read, not computed again
    monkeypatch.setattr(charts.COMPUTE, "submit", cold)
    assert operator.get(url).json()["digest"] == default["digest"]
