"""Issue 11 case 1 on the screen: the briefing never shows more than the chart, names the chart that
bounds it, and above the chart's top band says suspend with no option table (ja and en)."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from .conftest import OPERATOR, login, shot

pytestmark = pytest.mark.browser

VESSEL = "Ceiling 11"
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [{"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))]


def test_briefing_is_bounded_by_the_chart_and_suspends_above_it(context, page, server) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    created = context.request.post(f"{api}/vessels", headers={"X-CSRF-Token": csrf},
                                   data={"name": VESSEL, "particulars": PARTICULARS, "seat_rows": ROWS})
    assert created.status == 201, created.text()
    vessel_id = created.json()["id"]
    page.goto(f"{server.url}/vessels/{vessel_id}/briefing")
    page.wait_for_selector("[data-testid=briefing]")

    page.fill("#f-hs", "1.2")
    page.click("[data-testid=briefing-run]")
    page.wait_for_selector("[data-testid=briefing-result]")
    row1 = page.locator("[data-testid=briefing-row][data-label='1']")
    row6 = page.locator("[data-testid=briefing-row][data-label='6']")
    expect(row1).to_have_attribute("data-status", "below_min")
    expect(row1.locator("[data-testid=briefing-max-speed]")).to_contain_text("閉鎖")  # the default yellow rule
    expect(row6.locator("[data-testid=briefing-max-speed]")).to_have_text("7.0 kn")  # 7.06, rounded down
    expect(row6.locator("[data-testid=briefing-today]")).to_have_text("12.2 kn")  # shown, not used
    expect(row6.locator("[data-testid=briefing-chart-cell]")).to_have_text("7.0 kn")
    expect(page.locator("[data-testid=briefing-ceiling]").first).to_contain_text("未承認")
    expect(page.locator("[data-testid=briefing-ceiling]").first).to_have_attribute("data-approved", "false")
    speeds = page.locator("[data-testid=briefing-option] td:nth-child(2)").all_inner_texts()
    assert speeds == ["5.8", "7.0", "5.0 以下"]
    # The other yellow rule, always shown last: every row open at the minimum speed or less.
    other = page.locator("[data-testid=briefing-option]").last
    expect(other).to_have_attribute("data-yellow-open", "true")
    expect(other).to_contain_text("別の運用：黄色の列も最低速度以下で使用")
    shot(page, "i11-01-briefing-ceiling-ja")

    page.fill("#f-hs", "2.5")
    page.click("[data-testid=briefing-run]")
    verdict = page.locator("[data-testid=briefing-verdict]")
    expect(verdict).to_have_attribute("data-verdict", "suspend")
    expect(verdict).to_contain_text("運航中止")
    expect(verdict).to_contain_text("安全な海域へ避難するか港にとどまる")
    expect(page.locator("[data-testid=briefing-options]")).to_have_count(0)
    expect(page.locator("[data-testid=briefing-no-options]")).to_be_visible()
    for label in "123456":
        row = page.locator(f"[data-testid=briefing-row][data-label='{label}']")
        expect(row.locator("[data-testid=briefing-max-speed]")).to_have_text("運航中止")
        expect(row.locator("[data-testid=briefing-chart-cell]")).to_have_text("最上段超")
        expect(row.locator("[data-testid=briefing-today]")).to_have_text("–")
    shot(page, "i11-02-briefing-suspend-ja")

    page.click("[data-testid=lang-toggle]")
    expect(verdict).to_contain_text("make for sheltered water or stay in port")
    expect(page.locator("[data-testid=briefing-ceiling]").first).to_contain_text("NOT approved")
    expect(page.locator("[data-testid=briefing-row][data-label='1'] [data-testid=briefing-max-speed]")).to_have_text("Suspend")
    shot(page, "i11-03-briefing-suspend-en")
