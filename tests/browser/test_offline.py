"""The bridge without a network (issue 29): after a first visit online, the vessel's chart (screen and PDF),
its latest briefing and its departures stay readable with the network gone, under a banner that says it
is a copy and since when; nothing that needs the server pretends to work; logging out forgets the copies.
The app is installable (a web app manifest with icons)."""

from __future__ import annotations

import datetime as dt
import re

import pytest
from playwright.sync_api import Error as PlaywrightError
from playwright.sync_api import expect

from ..forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from .conftest import OPERATOR, login, logout, shot

pytestmark = pytest.mark.browser

PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [{"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 7.0, 6.4))]


def _controlled(page) -> None:
    """The page's requests go through the service worker (it claims the page once active)."""
    page.wait_for_function("navigator.serviceWorker.controller !== null", timeout=30_000)


@pytest.fixture
def context(browser):
    """As conftest's, with the service worker allowed."""
    ctx = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True, locale="ja-JP",
                              service_workers="allow")
    ctx.set_default_timeout(45_000)
    yield ctx
    ctx.close()


def test_the_chart_briefing_and_departures_stay_readable_offline(context, page, server, tmp_path) -> None:
    api = f"{server.url}/api/v1"
    manifest = context.request.get(f"{server.url}/manifest.webmanifest")
    assert manifest.ok and {i["sizes"] for i in manifest.json()["icons"]} == {"192x192", "512x512"}
    for icon in manifest.json()["icons"]:
        assert context.request.get(server.url + icon["src"]).headers["content-type"] == "image/png"

    login(page, server, OPERATOR)
    headers = {"X-CSRF-Token": context.request.get(f"{api}/me").json()["csrf_token"]}
    vessel = context.request.post(f"{api}/vessels", headers=headers,
                                  data={"name": "Offline Maru", "particulars": PARTICULARS, "seat_rows": ROWS}).json()
    route = context.request.post(f"{api}/vessels/{vessel['id']}/routes", headers=headers, data={
        "name": "Bridge run", "length_km": 29.0, "waypoints": [{"lat": a, "lon": b} for a, b in WAYPOINTS]}).json()
    issued = now_hour() - dt.timedelta(hours=1)
    forecast = csv_forecast(issued, 30, lambda k: 0.8 + 0.02 * k, lambda k: 4.5, issued_at=issued)
    uploaded = context.request.post(f"{api}/vessels/{vessel['id']}/routes/{route['id']}/forecast", headers=headers,
                                    multipart={"file": {"name": "forecast.csv", "mimeType": "text/csv", "buffer": forecast}})
    assert uploaded.status == 201, uploaded.text()
    valid_until = uploaded.json()["valid_until"]
    _controlled(page)

    # Online, once: the chart, its PDF, a briefing, the departures.
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    expect(page.locator("[data-testid=chart-table]")).to_be_visible()
    chart_text = page.locator("[data-testid=chart-table]").inner_text()
    pdf_online = page.evaluate("async (u) => (await fetch(u)).status", f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert pdf_online == 200
    page.goto(f"{server.url}/vessels/{vessel['id']}/briefing")
    page.locator("#f-hs").fill("1.2")
    page.locator("[data-testid=briefing-run]").click()
    expect(page.locator("[data-testid=briefing-result]")).to_be_visible()
    briefing_text = page.locator("[data-testid=briefing-result]").inner_text()
    page.goto(f"{server.url}/vessels/{vessel['id']}/departures")
    expect(page.locator("[data-testid=departures-grid]")).to_be_visible()
    departures_count = page.locator("[data-testid=departure]").count()
    assert departures_count >= 1
    expect(page.locator("[data-testid=offline-copy]")).to_have_count(0)  # online: no banner

    context.set_offline(True)
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    banner = page.locator("[data-testid=offline-copy]")
    expect(banner).to_be_visible()
    expect(banner).to_contain_text("ネットワークに接続できません")
    expect(banner).to_contain_text("保存や送信はできません")
    assert re.search(r"\d{4}/\d{2}/\d{2} \d{2}:\d{2}", banner.inner_text()), banner.inner_text()  # since when
    expect(page.locator("[data-testid=chart-table]")).to_be_visible()
    assert page.locator("[data-testid=chart-table]").inner_text() == chart_text
    expect(page.locator("main")).not_to_contain_text("network (0)")  # the graphs say it in Japanese
    shot(page, "offline-01-chart")
    pdf = page.evaluate("""async (u) => { const r = await fetch(u);
        return [r.status, r.headers.get('content-type'), (await r.arrayBuffer()).byteLength]; }""",
                        f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert pdf[0] == 200 and pdf[1] == "application/pdf" and pdf[2] > 10_000, pdf

    # The latest briefing, whatever sea is asked now: the saved one, its own sea shown.
    page.goto(f"{server.url}/vessels/{vessel['id']}/briefing")
    page.locator("#f-hs").fill("1.5")
    page.locator("[data-testid=briefing-run]").click()
    expect(page.locator("[data-testid=briefing-result]")).to_be_visible()
    assert page.locator("[data-testid=briefing-result]").inner_text() == briefing_text
    expect(page.locator("[data-testid=offline-copy]")).to_be_visible()
    shot(page, "offline-02-briefing")

    page.goto(f"{server.url}/vessels/{vessel['id']}/departures")
    expect(page.locator("[data-testid=departures-grid]")).to_be_visible()
    expect(page.locator("[data-testid=departure]")).to_have_count(departures_count)
    expect(page.locator("[data-testid=offline-copy]")).to_be_visible()
    expect(page.locator("[data-testid=departures-expired]")).to_have_count(0)
    shot(page, "offline-03-departures")
    # Days at sea later: the copy says its forecast's period is over, and the forecast is old.
    page.clock.set_fixed_time(dt.datetime.fromisoformat(valid_until) + dt.timedelta(hours=1))
    page.goto(f"{server.url}/vessels/{vessel['id']}/departures")
    expired = page.locator("[data-testid=departures-expired]")
    expect(expired).to_contain_text("この予報の期間")
    expect(expired).to_contain_text("判断に使えません")
    expect(page.locator("[data-testid=departures-forecast]")).to_contain_text("予報が古いため使用できません")
    shot(page, "offline-04-departures-expired")

    # What needs the server fails as such: a write is not answered from a copy.
    status = page.evaluate("""async (u) => { try { const r = await fetch(u, {method: 'POST', headers:
        {'Content-Type': 'application/json'}, body: '{}'}); return r.status; } catch (e) { return 'network'; } }""",
                           f"/api/v1/vessels/{vessel['id']}/submissions")
    assert status == "network"
    # A page never opened is not there.
    never = page.evaluate("async (u) => { try { return (await fetch(u)).status; } catch (e) { return 'network'; } }",
                          f"/api/v1/vessels/{vessel['id']}/recordings")
    assert never == "network"

    # Back online, logging out forgets the copies: the next user of the tablet sees none.
    context.set_offline(False)
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    expect(page.locator("[data-testid=chart-table]")).to_be_visible()
    expect(page.locator("[data-testid=offline-copy]")).to_have_count(0)
    logout(page)
    page.wait_for_function("""async () => { const names = await caches.keys(); let kept = 0;
        for (const n of names) kept += (await (await caches.open(n)).keys()).filter(r => r.url.includes('/vessels')).length;
        return kept === 0; }""")
    context.set_offline(True)
    with pytest.raises(PlaywrightError, match="ERR_FAILED"):  # the app itself was forgotten with the rest
        page.goto(f"{server.url}/vessels/{vessel['id']}")
    context.set_offline(False)
