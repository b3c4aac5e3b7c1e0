"""Each upload screen's sample file is one the product itself reads: the departure planner's forecast CSV
(the header and Excel times the help describes, on the route's clock, with the issue time the form prefills
with "now" there) and the recordings screen's generic CSV, each downloaded from the screen and uploaded back."""

from __future__ import annotations

import datetime as dt
import re
from zoneinfo import ZoneInfo

import pytest
from playwright.sync_api import expect

from tests.conftest import exship1_vessel_body

from ..forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from .conftest import OPERATOR, login, shot
from .test_departures import PARTICULARS, ROWS

pytestmark = pytest.mark.browser


def _post(context, api: str, path: str, body: dict) -> dict:
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    response = context.request.post(f"{api}{path}", headers={"X-CSRF-Token": csrf}, data=body)
    assert response.status == 201, response.text()
    return response.json()


@pytest.mark.parametrize("zone, zone_ja, zone_en", [("Asia/Tokyo", "日本標準時", "Japan Standard Time"),
                                                    ("Pacific/Auckland", "ニュージーランド", "New Zealand")])
def test_forecast_sample_downloaded_and_loaded_back_on_the_route_clock(context, page, server, tmp_path, zone,
                                                                       zone_ja, zone_en) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    vessel = _post(context, api, "/vessels", {"name": "Sample Jet", "particulars": PARTICULARS, "seat_rows": ROWS})
    route = _post(context, api, f"/vessels/{vessel['id']}/routes", {
        "name": "Satsuma offshore", "length_km": 29.0, "waypoints": [{"lat": a, "lon": b} for a, b in WAYPOINTS],
        "timezone": zone})
    page.goto(f"{server.url}/vessels/{vessel['id']}/departures")

    # The issue time starts at "now" on the route's clock, and the field says whose clock that is.
    issued = page.locator("#f-dep-issued")
    expect(issued).to_have_value(re.compile(r"^\d{4}-\d\d-\d\d \d\d:\d\d$"))
    prefilled = dt.datetime.strptime(issued.input_value(), "%Y-%m-%d %H:%M").replace(tzinfo=ZoneInfo(zone))
    assert abs((prefilled - dt.datetime.now(dt.timezone.utc)).total_seconds()) < 180
    expect(page.locator("label", has=issued)).to_contain_text(zone_ja)
    expect(page.locator("[data-testid=departures-upload]")).to_contain_text("時刻,有義波高,平均周期,波向")

    with page.expect_download() as download:
        page.locator("[data-testid=departures-sample]").click()
    sample = tmp_path / download.value.suggested_filename
    download.value.save_as(sample)
    lines = sample.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "時刻,有義波高,平均周期,波向" and len(lines) == 1 + 72 // 3 + 1
    assert all(re.fullmatch(r"\d{4}/\d{1,2}/\d{1,2} \d{1,2}:\d\d,[\d.]+,[\d.]+,45", line) for line in lines[1:])

    page.locator("#f-dep-file").set_input_files(str(sample))
    page.locator("[data-testid=departures-send]").click()
    page.locator("[data-testid=departures-grid]").wait_for()
    said = page.locator("[data-testid=departures-local-zone]")
    expect(said).to_have_attribute("data-zone", zone)
    expect(said).to_contain_text(zone_ja)
    assert not re.findall(r"[A-Za-z]", said.inner_text())  # Japanese only
    shot(page, f"samples-01-forecast-{zone.replace('/', '-')}")
    base = f"{api}/vessels/{vessel['id']}/routes/{route['id']}"
    forecast = context.request.get(f"{base}/forecast").json()
    assert forecast["local_time_zone"] == zone and forecast["periods"] == [{"key": "csv_t1", "field": "CSV T1"}]
    # The sample's first time is the whole hour before now on the route's clock; issued at the form's "now".
    assert dt.datetime.fromisoformat(forecast["valid_from"]) == now_hour() or (
        dt.datetime.fromisoformat(forecast["valid_from"]) == now_hour() - dt.timedelta(hours=1))
    assert abs(dt.datetime.fromisoformat(forecast["issued_at"]) - prefilled) < dt.timedelta(seconds=1)
    plan = context.request.get(f"{base}/departures", params={"hours": 48}).json()
    assert len(plan["departures"]) >= 47 and not plan["uncovered_departures"]
    page.locator("[data-testid=lang-toggle]").click()
    expect(said).to_contain_text(f"Times without a UTC offset were read in the route's time zone ({zone_en}")
    page.locator("[data-testid=lang-toggle]").click()

    # A file with its own issue time is not given the form's "now" over it.
    own = tmp_path / "own.csv"
    start = now_hour() - dt.timedelta(hours=1)
    # Issued after the sample's "now", so that it is the route's newest forecast.
    own_issue = dt.datetime.now(dt.timezone.utc).replace(second=0, microsecond=0) + dt.timedelta(minutes=5)
    own.write_bytes(csv_forecast(start, 30, lambda k: 1.0, issued_at=own_issue))
    page.locator("#f-dep-file").set_input_files(str(own))
    expect(page.locator("[data-testid=departures-own-issue]")).to_have_text(
        "発表時刻：CSV の「# issued_at:」行の時刻を使います。")
    expect(issued).to_have_count(0)
    page.locator("[data-testid=departures-send]").click()
    expect(page.locator("[data-testid=departures-forecast]")).to_contain_text("upload:own.csv")
    assert dt.datetime.fromisoformat(context.request.get(f"{base}/forecast").json()["issued_at"]) == own_issue
    expect(said).to_have_count(0)  # every time carried its offset


def test_recording_sample_downloaded_and_analysed_back(context, page, server, tmp_path) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    vessel = _post(context, api, "/vessels", exship1_vessel_body(name="Sample Maru"))
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    page.click("[data-testid=recordings-link]")
    page.wait_for_selector("[data-testid=recording-upload]")
    with page.expect_download() as download:
        page.locator("[data-testid=recording-sample]").click()
    sample = tmp_path / download.value.suggested_filename
    download.value.save_as(sample)
    assert sample.read_text().startswith("t,az\n")
    page.set_input_files("[data-testid=recording-file]", str(sample))
    page.fill("#f-speed_kn", "25")
    page.fill("#f-hs_m", "1.0")
    page.click("[data-testid=recording-send]")
    page.wait_for_url(re.compile(r"/vessels/[^/]+/recordings/[^/]+$"))
    expect(page.locator("[data-testid=recording-verdict]").first).to_be_visible()
    shot(page, "samples-02-recording")
    recording = context.request.get(f"{api}/vessels/{vessel['id']}/recordings/{page.url.rsplit('/', 1)[-1]}")
    assert recording.ok, recording.text()
    assert recording.json()["results"]["recording"]["format"] == "generic"
