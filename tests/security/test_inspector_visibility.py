"""The inspection body reads a vessel only through what was submitted to it (vessels.access: the one
rule): the submitted revisions and their charts, not later drafts, not the operator's routes or
briefings, and nothing of a vessel whose only submission was withdrawn."""

from __future__ import annotations

import datetime as dt

API = "/api/v1"


def _moment(text: str) -> dt.datetime:
    moment = dt.datetime.fromisoformat(text.replace("Z", "+00:00"))
    return moment if moment.tzinfo else moment.replace(tzinfo=dt.timezone.utc)


def _edit(client, vessel_id: str, name: str) -> None:
    etag = client.get(f"{API}/vessels/{vessel_id}").headers["ETag"]
    assert client.patch(f"{API}/vessels/{vessel_id}", json={"name": name}, headers={"If-Match": etag}).status_code == 200


def test_an_inspector_reads_submitted_revisions_only_and_no_operations(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, _ = factory.approved_vessel(operator, reviewer)
    vid = vessel["id"]
    _edit(operator, vid, "Draft Two")  # revision 2: a draft never submitted
    route = operator.post(f"{API}/vessels/{vid}/routes", json={"name": "Harbour run", "length_km": 20.0})
    assert route.status_code == 201, route.text

    assert reviewer.get(f"{API}/vessels/{vid}/revisions/1").status_code == 200
    assert reviewer.get(f"{API}/vessels/{vid}/revisions/2").status_code == 404
    assert [r["number"] for r in reviewer.get(f"{API}/vessels/{vid}/revisions").json()["items"]] == [1]
    assert [r["number"] for r in operator.get(f"{API}/vessels/{vid}/revisions").json()["items"]] == [1, 2]
    assert reviewer.get(f"{API}/vessels/{vid}/chart", params={"revision": 2}).status_code == 404
    assert reviewer.get(f"{API}/vessels/{vid}/chart.pdf", params={"revision": 2}).status_code == 404
    assert reviewer.get(f"{API}/vessels/{vid}/chart.pdf").status_code == 200  # the approved revision's sheet
    for path in ("/routes", f"/routes/{route.json()['id']}", "/briefing?hs=1.0", "/briefing.pdf?hs=1.0"):
        assert reviewer.get(f"{API}/vessels/{vid}{path}").status_code == 404, path
        assert operator.get(f"{API}/vessels/{vid}{path}").status_code == 200, path


def test_a_withdrawn_submission_gives_the_inspector_nothing(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel = factory.vessel(operator)
    submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    assert reviewer.get(f"{API}/vessels/{vessel['id']}/revisions/1").status_code == 200
    assert operator.post(f"{API}/submissions/{submission['id']}/withdraw", json={}).status_code == 200
    for path in ("", "/revisions", "/revisions/1", "/chart", "/chart.pdf"):
        assert reviewer.get(f"{API}/vessels/{vessel['id']}{path}").status_code == 404, path


def _draft(client, vessel_id: str) -> dict:
    """A later draft that differs from what was submitted in name, particulars and seat rows."""
    etag = client.get(f"{API}/vessels/{vessel_id}").headers["ETag"]
    body = {"name": "Secret Draft", "particulars": {"service_speed_kn": 31.0},
            "seat_rows": [{"label": "draft row", "seats": 4, "position": {"ref": "ss", "value": 5.0}}]}
    response = client.patch(f"{API}/vessels/{vessel_id}", json=body, headers={"If-Match": etag})
    assert response.status_code == 200, response.text
    return response.json()


def _assert_shows_submitted(view: dict, submitted: dict, status: str) -> None:
    assert view["current_revision"]["number"] == submitted["number"]
    assert view["name"] == view["current_revision"]["name"] == submitted["name"]
    assert view["current_revision"]["particulars"] == submitted["particulars"]
    assert view["current_revision"]["seat_rows"] == submitted["seat_rows"]
    assert view["status"] == status
    assert "Secret Draft" not in str(view) and "draft row" not in str(view)


def test_the_vessel_views_show_an_inspector_the_submitted_revision_not_the_draft(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, _ = factory.approved_vessel(operator, reviewer)
    vid = vessel["id"]
    submitted = operator.get(f"{API}/vessels/{vid}/revisions/1").json()
    draft = _draft(operator, vid)
    assert draft["current_revision"]["number"] == 2 and draft["status"] == "draft"

    one = reviewer.get(f"{API}/vessels/{vid}")
    assert one.status_code == 200
    _assert_shows_submitted(one.json(), submitted, "approved")
    assert one.headers["ETag"] == f'"{vid}.1"'  # not the draft's number either
    # nor when the draft was saved
    assert _moment(one.json()["updated_at"]) == _moment(one.json()["current_revision"]["created_at"])
    assert _moment(operator.get(f"{API}/vessels/{vid}").json()["updated_at"]) > _moment(one.json()["updated_at"])
    listed = [v for v in reviewer.get(f"{API}/vessels").json()["items"] if v["id"] == vid]
    assert len(listed) == 1
    _assert_shows_submitted(listed[0], submitted, "approved")
    # the operator still sees its draft
    assert operator.get(f"{API}/vessels/{vid}").json()["current_revision"]["number"] == 2
    assert operator.get(f"{API}/vessels/{vid}").headers["ETag"] == f'"{vid}.2"'


def test_an_inspector_sees_the_rejected_revision_and_not_a_withdrawn_later_one(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel = factory.vessel(operator)
    vid = vessel["id"]
    first = operator.post(f"{API}/vessels/{vid}/submissions", json={}).json()
    assert reviewer.post(f"{API}/submissions/{first['id']}/reject", json={"comment": "seat rows unclear"}).status_code == 200
    submitted = operator.get(f"{API}/vessels/{vid}/revisions/1").json()
    _draft(operator, vid)
    # revision 2 submitted, then withdrawn: the inspection body keeps seeing revision 1 as it decided it
    second = operator.post(f"{API}/vessels/{vid}/submissions", json={}).json()
    assert second["revision"] == 2, second
    assert operator.post(f"{API}/submissions/{second['id']}/withdraw", json={}).status_code == 200
    view = reviewer.get(f"{API}/vessels/{vid}").json()
    _assert_shows_submitted(view, submitted, "rejected")
    for path in ("/revisions/2", "/chart?revision=2", "/chart.pdf?revision=2", "/chart.html?revision=2"):
        assert reviewer.get(f"{API}/vessels/{vid}{path}").status_code == 404, path
    assert reviewer.get(f"{API}/vessels/{vid}/chart").json()["inputs"]["vessel"]["revision"] == 1
    assert [r["number"] for r in reviewer.get(f"{API}/vessels/{vid}/revisions?include=inputs").json()["items"]] == [1]


def test_an_inspector_reaches_no_route_forecast_or_departures(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, _ = factory.approved_vessel(operator, reviewer)
    vid = vessel["id"]
    route = operator.post(f"{API}/vessels/{vid}/routes", json={"name": "Harbour run", "length_km": 20.0}).json()
    base = f"{API}/vessels/{vid}/routes/{route['id']}"
    for path in ("/forecast", "/departures", "/departures.pdf"):
        assert reviewer.get(f"{base}{path}").status_code == 404, path
        assert operator.get(f"{base}{path}").status_code != 500, path
    assert reviewer.post(f"{base}/forecast/fetch").status_code == 404
    # Nor through the chart's exposure option: the same 404 for the route and for no route at all.
    for route_id in (route["id"], "00000000-0000-4000-8000-000000000000"):
        through_chart = reviewer.get(f"{API}/vessels/{vid}/chart", params={"route": route_id})
        assert through_chart.status_code == 404 and "Harbour" not in through_chart.text, route_id
    assert operator.get(f"{API}/vessels/{vid}/chart", params={"route": route["id"]}).json()["options"]["route"]["name"] == "Harbour run"
    upload = reviewer.post(f"{base}/forecast", files={"file": ("f.csv", b"x", "text/csv")})
    assert upload.status_code == 404
