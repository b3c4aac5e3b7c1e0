"""The inspection body reads a vessel only through what was submitted to it (vessels.access: the one
rule): the submitted revisions and their charts, not later drafts, not the operator's routes or
briefings, and nothing of a vessel whose only submission was withdrawn."""

from __future__ import annotations

API = "/api/v1"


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
