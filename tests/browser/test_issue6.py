"""Issue 6 in the browser: seat-impact shading on the chart, a route and its voyage-exposure chart, the
morning briefing against the API's own answer, and the public validation page."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from .conftest import ARTIFACTS, OPERATOR, login, shot

pytestmark = pytest.mark.browser

VESSEL = "Asagiri 6"
# Like the demo vessel (validation vessel exship1); this test owns it, since other tests edit the demo.
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [{"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))]


def _shot_of(locator, name: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    locator.screenshot(path=str(ARTIFACTS / f"{name}.png"))


def _create_vessel(context, server) -> str:
    api = f"{server.url}/api/v1"
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    created = context.request.post(
        f"{api}/vessels", headers={"X-CSRF-Token": csrf}, data={"name": VESSEL, "particulars": PARTICULARS, "seat_rows": ROWS}
    )
    assert created.status == 201, created.text()
    return created.json()["id"]


def test_risk_routes_and_briefing(context, page, server) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    vessel_id = _create_vessel(context, server)
    page.goto(f"{server.url}/")
    page.locator("[data-testid=fleet] a", has_text=VESSEL).click()
    live = page.locator("[data-testid=live-chart]")
    live.locator("[data-testid=chart-table]").wait_for()

    # Risk shading: the front row (ss 7.6) in the highest band is danger, with its numbers on hover/focus.
    live.locator("[data-testid=risk-toggle]").check()
    expect(live.locator("[data-testid=risk-note]")).to_contain_text("規則波モデル")
    expect(live.locator("[data-testid=risk-note]")).to_contain_text("基準速度")
    bands = live.locator("[data-testid^=cell-0-]").count()
    high = live.locator(f"[data-testid=cell-0-{bands - 1}]")
    expect(high).to_have_attribute("data-risk", "danger")
    expect(high).to_contain_text("危険")
    title = high.get_attribute("title")
    assert "浮き上がり：あり" in title
    # 3.6 G is beyond the accelerations the JTSB tables span (R3): danger, said so, and no velocity.
    assert "着座衝撃が浮き上がりモデルの適用範囲外" in title, title
    assert "着座衝撃速度：– m/s" in title and "最大離間：– m" in title, title
    chart_cell = context.request.get(f"{api}/vessels/{vessel_id}/chart").json()["rows"][0]["cells"][bands - 1]
    assert "impact_model_range" in chart_cell["impact"]["flags"]
    assert chart_cell["impact"]["impact_velocity_mps"] is None
    # Within the model (a lower band of the same row) the numbers are given.
    inside = next(
        t for t in (live.locator(f"[data-testid=cell-0-{j}]").get_attribute("title") or "" for j in range(bands))
        if "浮き上がり：あり" in t and "適用範囲外" not in t
    )
    assert re.search(r"着座衝撃速度：\d+\.\d\d m/s", inside) and re.search(r"最大離間：\d+\.\d\d m", inside), inside
    high.focus()
    expect(high.locator(".risk-tip")).to_be_visible()
    _shot_of(live, "i6-01-risk-shading-ja")

    # The green (service speed) cell of the lowest band: no lift-off.
    green = live.locator("[data-testid=cell-0-0]")
    expect(green).to_have_attribute("data-status", "service")
    expect(green).to_have_attribute("data-risk", "none")
    assert "浮き上がり：なし" in green.get_attribute("title")
    chart = context.request.get(f"{api}/vessels/{vessel_id}/chart").json()
    assert chart["rows"][0]["cells"][bands - 1]["impact"]["risk"] == "danger"
    assert chart["rows"][0]["cells"][0]["impact"]["lift_off"] is False

    # A route, and the chart over its encounters with N in each cell and the criterion said.
    routes = page.locator("[data-testid=routes]")
    routes.scroll_into_view_if_needed()
    page.fill("#f-route-name", "本港–島港")
    # The API's range check shows at the field.
    page.fill("#f-route-length_km", "0")
    page.click("[data-testid=route-add]")
    expect(routes.locator("[data-error-for=route-length_km]")).to_contain_text("0より大きい値")
    page.fill("#f-route-length_km", "30")
    page.fill("#f-route-t1-1", "4.5")
    page.click("[data-testid=route-add]")
    expect(routes.locator("[data-testid=route-row]")).to_have_count(1)
    expect(routes.locator("[data-testid=route-row]")).to_contain_text("4.5 s")
    # A second route, deleted again.
    page.fill("#f-route-name", "臨時便")
    page.fill("#f-route-length_km", "12")
    page.click("[data-testid=route-add]")
    expect(routes.locator("[data-testid=route-row]")).to_have_count(2)
    page.once("dialog", lambda d: d.accept())
    routes.locator("[data-testid=route-row]", has_text="臨時便").locator("[data-testid=route-delete]").click()
    expect(routes.locator("[data-testid=route-row]")).to_have_count(1)
    expect(routes.locator("[data-testid=route-row]")).not_to_contain_text("臨時便")
    route_id = context.request.get(f"{api}/vessels/{vessel_id}/routes").json()["items"][0]["id"]
    routes.locator("[data-testid=route-select]").select_option(route_id)
    voyage = routes.locator("[data-testid=route-chart]")
    voyage.locator("[data-testid=chart-table]").wait_for()
    expect(voyage.locator("[data-testid=voyage-criterion]")).to_contain_text("30")
    expect(voyage.locator("[data-testid=voyage-criterion]")).to_contain_text("本港–島港")
    voyage_chart = context.request.get(f"{api}/vessels/{vessel_id}/chart?route={route_id}").json()
    assert voyage_chart["criterion"]["statistic"] == "voyage_max"
    n = voyage_chart["rows"][0]["cells"][1]["encounters"]
    expect(voyage.locator("[data-testid=cell-0-1] .cell-n")).to_have_text(f"N={round(n):,}")
    _shot_of(routes, "i6-02-route-voyage-chart-ja")
    # Both charts on the page follow one switch.
    voyage.locator("[data-testid=risk-toggle]").uncheck()
    expect(high).not_to_have_attribute("data-risk", "danger")
    expect(high).to_have_class(re.compile(r"\bcell-(green|orange|yellow)\b"))
    live.locator("[data-testid=risk-toggle]").check()
    expect(voyage.locator("[data-testid=cell-0-0]")).to_have_attribute("data-risk", "none")

    # The morning briefing: H1/3 1.0 m at 20 kn, checked against the API's own answer.
    page.click("[data-testid=briefing-link]")
    page.wait_for_selector("[data-testid=briefing]")
    expect(page.locator("#f-speed")).to_have_value("34.5")
    page.fill("#f-hs", "1.0")
    # Faster than the service speed: the API's allowed range at the field.
    page.fill("#f-speed", "40")
    page.click("[data-testid=briefing-run]")
    expect(page.locator("[data-error-for=speed]")).to_contain_text("34.5")
    page.fill("#f-speed", "20")
    page.click("[data-testid=briefing-run]")
    page.wait_for_selector("[data-testid=briefing-result]")
    expected = context.request.get(f"{api}/vessels/{vessel_id}/briefing?hs=1.0&speed=20").json()
    to_close = [r["label"] for r in expected["rows"] if r["close_at_crossing"]]
    assert to_close, "at 1.0 m and 20 kn some rows must close on this hull"
    for r in expected["rows"]:
        row = page.locator(f"[data-testid=briefing-row][data-label='{r['label']}']")
        expect(row).to_have_attribute("data-close", "true" if r["close_at_crossing"] else "false")
        expect(row).to_contain_text("使用禁止" if r["close_at_crossing"] else "使用可")
    # The headline is the recommended option (issue 29): here the crossing speed itself, with its rows.
    expect(page.locator("[data-testid=briefing-verdict]")).to_have_text(expected["messages"]["ja"]["verdict"])
    rec = expected["options"][expected["recommended_option"]]
    assert rec["speed_kn"] == 20.0 and rec["closed_rows"] == to_close
    slowest = min(o["speed_kn"] for o in expected["options"])
    options = page.locator("[data-testid=briefing-option]")
    speeds = [float(options.nth(i).get_attribute("data-speed")) for i in range(options.count())]
    assert min(speeds) == pytest.approx(slowest, abs=0.05)
    assert len(speeds) == len(expected["options"])

    # With the route, the options say the passage time and delay in minutes.
    page.select_option("#f-route", route_id)
    page.click("[data-testid=briefing-run]")
    expect(page.locator("[data-testid=briefing-sea]")).to_contain_text("本港–島港")
    on_route = context.request.get(f"{api}/vessels/{vessel_id}/briefing?hs=1.0&speed=20&route={route_id}").json()
    first = page.locator("[data-testid=briefing-option]").first
    expect(first.locator("td").nth(3)).to_have_text(str(round(on_route["options"][0]["delay_min"])))
    shot(page, "i6-03-briefing-ja")

    # The A4 briefing sheet of exactly this briefing.
    with page.expect_download() as download:
        page.click("[data-testid=briefing-pdf-ja]")
    assert download.value.url.startswith("blob:")
    with open(download.value.path(), "rb") as f:
        assert f.read(5) == b"%PDF-"

    page.click("[data-testid=lang-toggle]")
    expect(page.locator("[data-testid=briefing-verdict]")).to_contain_text("Close seat rows")
    shot(page, "i6-04-briefing-en")


def test_validation_page_is_public(browser, server) -> None:
    ctx = browser.new_context(viewport={"width": 1400, "height": 900}, locale="ja-JP")
    try:
        page = ctx.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(f"{server.url}/login")
        page.click("[data-testid=nav-validation]")
        page.wait_for_selector("[data-testid=validation]")
        report = ctx.request.get(f"{server.url}/api/v1/validation").json()
        expect(page.locator("[data-testid=val-jci2014]")).to_have_text("143 / 144")
        expect(page.locator("[data-testid=val-exact]")).to_have_text("144 / 144")
        expect(page.locator("[data-testid=val-grid]")).to_have_count(6)
        expect(page.locator("[data-testid=val-mismatch]")).to_have_count(1)
        expect(page.locator("[data-testid=val-mismatch]")).to_contain_text("27.9")
        expect(page.locator("[data-testid=val-erratum]")).to_have_count(len(report["errata"]))
        expect(page.locator("[data-testid=val-errata]")).to_contain_text("§5.5")
        expect(page.locator("[data-testid=val-errata]")).to_contain_text("限界波高")
        expect(page.locator("[data-testid=who]")).to_have_count(0)
        shot(page, "i6-05-validation-ja")
        page.click("[data-testid=lang-toggle]")
        expect(page.locator("[data-testid=val-summary]")).to_contain_text("identical to the published charts")
        shot(page, "i6-06-validation-en")
        assert not errors, errors
    finally:
        ctx.close()
