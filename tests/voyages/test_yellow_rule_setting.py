"""Issue 24 item 9: the organisation chooses what a yellow cell means (default "close"); its briefing, its
departure planner (which briefs through the same function) and its chart sheet follow it. Over HTTP, on
SQLite and PostgreSQL."""

from __future__ import annotations

from tests.reports import pdftools

LEGEND_CLOSE = "黄「閉鎖」"
LEGEND_MIN_SPEED = "黄「5ノット以下」：最低速度（5ノット）以下で航行すべき範囲"


def test_the_yellow_rule_is_the_organisations_and_everything_follows_it(factory):
    org = factory.organisation()
    admin = factory.operator("org_admin", organisation=org)
    editor = factory.operator("editor", organisation=org)
    vessel = factory.vessel(admin)
    assert admin.get("/api/v1/me").json()["organisation"]["yellow_rule"] == "close"
    briefing = f"/api/v1/vessels/{vessel['id']}/briefing"
    closed = admin.get(briefing, params={"hs": 1.2}).json()
    assert closed["yellow_rule"] == "close"
    assert [o["opens_yellow_rows"] for o in closed["options"]][-1] is True  # the other rule, shown
    assert all(r["close_at_crossing"] for r in closed["rows"] if r["status"] == "below_min")
    sheet = admin.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert sheet.status_code == 200 and LEGEND_CLOSE in "".join(pdftools.text(sheet.content).split())

    # Only an administrator sets it; a bad value is refused naming the field, and nothing changes.
    assert editor.patch("/api/v1/organisation", json={"yellow_rule": "min_speed"}).status_code == 403
    bad = admin.patch("/api/v1/organisation", json={"yellow_rule": "sometimes"})
    assert bad.status_code == 422 and bad.headers["content-type"].startswith("application/problem+json")
    assert bad.json()["errors"][0]["field"] == "yellow_rule"
    assert admin.get("/api/v1/me").json()["organisation"]["yellow_rule"] == "close"

    changed = admin.patch("/api/v1/organisation", json={"yellow_rule": "min_speed"})
    assert changed.status_code == 200 and changed.json()["yellow_rule"] == "min_speed"
    assert changed.json()["time_zone"] == "Asia/Tokyo"  # the other setting stays
    assert editor.get("/api/v1/me").json()["organisation"]["yellow_rule"] == "min_speed"
    sailed = admin.get(briefing, params={"hs": 1.2}).json()
    assert sailed["yellow_rule"] == "min_speed"
    first = sailed["options"][0]
    assert first["closed_rows"] == [] and first["opens_yellow_rows"] and first["speed_kn"] == 5.0
    assert all(r["max_speed_kn"] == 5.0 for r in sailed["rows"] if r["status"] == "below_min")
    resheet = admin.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert resheet.headers["etag"] != sheet.headers["etag"]
    flat = "".join(pdftools.text(resheet.content).split())
    assert LEGEND_MIN_SPEED in flat and LEGEND_CLOSE not in flat
    actions = [e["action"] for e in admin.get("/api/v1/audit").json()["items"]]
    assert "organisation.yellow_rule" in actions
