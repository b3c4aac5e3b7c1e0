"""The departure planner in the browser: from the briefing screen to the planner, a CSV forecast uploaded
through the form, the departures × rows grid in the chart's colours with the forecast's source and age,
checked against the API's own answer; a malformed file refused on screen; English; the PDF button."""

from __future__ import annotations

import datetime as dt
import re

import pytest
from playwright.sync_api import expect

from ..forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from .conftest import ARTIFACTS, OPERATOR, login, shot
from .helpers13 import assert_accessible

pytestmark = pytest.mark.browser

TIMETABLE = ["07:00", "10:00", "13:00", "16:30"]
JST = dt.timezone(dt.timedelta(hours=9))  # the operator's zone, in which the timetable is kept


def _rising_sea(issued: dt.datetime, hours: int = 48):
    """H1/3 by hour after `issued`: calm (0.3 m) up to the first departure within `hours` from now, rising
    to 2.5 m at the last, so that the grid runs from open rows to suspension at whatever time of day the
    test runs (a fixed ramp from the issue time missed both ends at some hours)."""
    now = dt.datetime.now(dt.timezone.utc)
    local = now.astimezone(JST)
    moments = [
        (local + dt.timedelta(days=day)).replace(hour=int(hhmm[:2]), minute=int(hhmm[3:]), second=0, microsecond=0)
        for day in range(4) for hhmm in TIMETABLE
    ]
    within = sorted(m for m in moments if now <= m <= now + dt.timedelta(hours=hours))
    first, last = ((m - issued).total_seconds() / 3600 for m in (within[0], within[-1]))
    return lambda k: 0.3 + 2.2 * min(1.0, max(0.0, (k - first) / (last - first)))


PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [{"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))]


def test_departure_planner_journey(context, page, server, tmp_path) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    headers = {"X-CSRF-Token": csrf}
    vessel = context.request.post(f"{api}/vessels", headers=headers,
                                  data={"name": "Yakushima Jet", "particulars": PARTICULARS, "seat_rows": ROWS})
    assert vessel.status == 201, vessel.text()
    vessel_id = vessel.json()["id"]
    route = context.request.post(f"{api}/vessels/{vessel_id}/routes", headers=headers, data={
        "name": "Satsuma offshore", "length_km": 29.0, "waypoints": [{"lat": a, "lon": b} for a, b in WAYPOINTS],
        "timetable": TIMETABLE})
    assert route.status == 201, route.text()
    route_id = route.json()["id"]

    page.goto(f"{server.url}/vessels/{vessel_id}/briefing")
    page.locator("[data-testid=departures-link]").click()
    expect(page.locator("h1")).to_contain_text("出航判断表")
    expect(page.locator("[data-testid=departures-none]")).to_be_visible()
    assert_accessible(page, "the departure planner (no forecast yet)")
    # The file picker speaks Japanese (the browser's own button would say "Choose File").
    expect(page.locator("[data-testid=departures-upload]")).to_contain_text("ファイルを選択")
    expect(page.locator("[data-testid=departures-file-name]")).to_have_text("選択されていません")

    # A malformed file: refused with its reason in Japanese (the server's code and params: line, column,
    # value), nothing shown; the file's own words are the only Latin letters. English after the toggle.
    bad = tmp_path / "bad.csv"
    bad.write_text("time,H1/3,T1\n2026-12-16T00:00Z,high,5\n")
    page.locator("#f-dep-file").set_input_files(str(bad))
    page.locator("#f-dep-issued").fill(now_hour().isoformat())
    page.locator("[data-testid=departures-send]").click()
    error = page.locator("[data-testid=departures-error]")
    expect(error).to_have_text("この予報は使えません： ファイルの2行目：列「H1/3」の「high」は数値ではありません。")
    expect(error).to_have_attribute("data-code", "forecast_not_a_number")
    expect(page.locator("[role=alert]").first).not_to_contain_text("not a number")
    assert not re.findall(r"[A-Za-z]+", re.sub(r"「[^」]*」", "", error.inner_text()))
    expect(page.locator("[data-testid=departures-grid]")).to_have_count(0)
    assert_accessible(page, "the departure planner (a refused file)")
    shot(page, "departures-00-refused-ja")
    page.locator("[data-testid=lang-toggle]").click()
    expect(error).to_have_text("This forecast cannot be used: CSV line 2: column “H1/3”: “high” is not a number.")
    page.locator("[data-testid=lang-toggle]").click()
    expect(error).to_contain_text("数値ではありません")

    issued = now_hour() - dt.timedelta(hours=1)
    good = tmp_path / "forecast.csv"
    good.write_bytes(csv_forecast(issued, 60, _rising_sea(issued), lambda k: 4.0 + 0.03 * k, lambda k: 135.0,
                                  issued_at=issued))
    page.locator("#f-dep-issued").fill("")
    page.locator("#f-dep-file").set_input_files(str(good))
    page.locator("[data-testid=departures-send]").click()
    grid = page.locator("[data-testid=departures-grid]")
    grid.wait_for()
    expect(page.locator("[data-testid=departures-forecast]")).to_contain_text("upload:forecast.csv")
    expect(page.locator("[data-testid=departures-forecast]")).to_contain_text("経過")

    plan = context.request.get(f"{api}/vessels/{vessel_id}/routes/{route_id}/departures", params={"hours": 48}).json()
    rows = page.locator("[data-testid=departure]")
    expect(rows).to_have_count(len(plan["departures"]))
    assert len(plan["departures"]) >= 7
    colours = {"service": "rgb(207, 236, 207)", "limit": "rgb(255, 211, 168)", "below_min": "rgb(255, 243, 160)",
               "suspend": "rgb(158, 158, 158)"}
    seen = set()
    for i, departure in enumerate(plan["departures"]):
        row = rows.nth(i)
        assert row.get_attribute("data-verdict") == departure["verdict"]
        assert row.get_attribute("data-at") == departure["departure_at"]
        cells = row.locator("[data-testid=departure-cell]")
        for j, briefed in enumerate(departure["rows"]):
            cell = cells.nth(j)
            assert cell.get_attribute("data-status") == briefed["status"]
            if briefed["status"] == "limit":
                assert cell.inner_text() == f"{briefed['max_speed_kn']:.1f}"
            assert cell.evaluate("e => getComputedStyle(e).backgroundColor") == colours[briefed["status"]]
            # The cell names the sea that binds the row, and how its T1 came from the forecast.
            assert cell.get_attribute("title").endswith(f"— {briefed['binding']['t1_from']['text']['ja']}")
            seen.add(briefed["status"])
        expect(row.locator("[data-testid=departure-t1]")).to_contain_text(departure["sea"]["t1_from"]["text"]["ja"])
    assert len(seen) >= 3 and "suspend" in seen, seen  # a rising sea: from open rows to suspension
    shot(page, "departures-01-grid-ja")
    assert_accessible(page, "the departures grid (ja)")

    # English all the way.
    page.locator(".lang-toggle, [data-testid=lang-toggle]").first.click()
    expect(page.locator("h1")).to_contain_text("Departure planner")
    expect(page.locator("[data-testid=departures-grid] thead")).to_contain_text("Departure")
    expect(rows.nth(0).locator("[data-testid=departure-t1]")).to_contain_text("T1 = the forecast's mean period (m0/m1)")
    expect(page.locator("[data-testid=departures]")).not_to_contain_text("予報")  # no Japanese left behind
    shot(page, "departures-02-grid-en")
    assert_accessible(page, "the departures grid (en)")

    with page.expect_download() as download:
        page.locator("[data-testid=departures-pdf]").click()
    assert download.value.suggested_filename.endswith("-departures-en.pdf")
    ARTIFACTS.mkdir(exist_ok=True)
