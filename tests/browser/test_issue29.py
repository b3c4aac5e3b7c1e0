"""Issue 29 in a real Chromium: the briefing's one answer, the review's outcome where it was clicked, a
resubmission that says what changed, Plotly's toolbar in Japanese with nothing to share, and keyboard
access (skip link, the departure grid's scroll region, focus after pasting rows). Screenshots under
/tmp/ux-shots/."""

from __future__ import annotations

import datetime as dt
import re
from pathlib import Path

import pytest
from playwright.sync_api import expect

from ..forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from .conftest import OPERATOR, login
from .helpers13 import PHONE, Api, axe_violations, new_vessel

pytestmark = pytest.mark.browser

SHOTS = Path("/tmp/ux-shots")
JAPANESE = re.compile(r"[\u3040-\u30ff\u4e00-\u9fff]")
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [
    {"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}}
    for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))
]


def _shot(page, name: str, full_page: bool = True) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / f"{name}.png"), full_page=full_page)


# --- 9: Plotly's toolbar --------------------------------------------------------------------------


def test_plotly_toolbar_speaks_japanese_and_shares_nothing(context, page, server) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Toolbar Maru", PARTICULARS, ROWS)
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    graph = page.locator("[data-testid=graph-limit]")
    buttons = graph.locator(".modebar-btn")
    expect(buttons.first).to_be_attached()
    titles = [b.get_attribute("data-title") or "" for b in buttons.all()]
    assert titles, "the graph has a toolbar"
    # Every tooltip in Japanese, none of Plotly's English left, and no button that sends the chart away.
    english = [t for t in titles if not JAPANESE.search(t) or re.search(r"[a-z]{2,}", t)]
    assert not english, f"English in the toolbar: {english}"
    every = [b.get_attribute("data-title") or "" for b in page.locator(".modebar-btn").all()]
    assert not [t for t in every if not JAPANESE.search(t)], every
    assert page.locator(".modebar-btn--logo, [data-attr=sendChartToCloud], [data-title*=Share]").count() == 0
    assert "グラフを PNG 画像で保存" in titles
    graph.hover()
    png = graph.locator(".modebar-btn[data-title='グラフを PNG 画像で保存']")
    png.hover()
    page.wait_for_timeout(300)
    SHOTS.mkdir(parents=True, exist_ok=True)
    graph.screenshot(path=str(SHOTS / "i29-09-plotly-toolbar-ja.png"))

    # English UI: Plotly's own English, still without the share button.
    page.click("[data-testid=lang-toggle]")
    expect(graph.locator(".modebar-btn[data-title='Download plot as a PNG']")).to_be_attached()
    assert page.locator("[data-attr=sendChartToCloud], [data-title*=Share]").count() == 0


# --- 10: accessibility ----------------------------------------------------------------------------


def test_skip_link_goes_past_the_navigation(context, page, server) -> None:
    login(page, server, OPERATOR)
    page.wait_for_selector("[data-testid=fleet]")
    page.goto(f"{server.url}/")
    page.wait_for_selector("[data-testid=fleet]")
    page.keyboard.press("Tab")
    focused = page.evaluate("() => [document.activeElement.textContent, document.activeElement.getAttribute('href')]")
    assert focused == ["本文へ移動", "#main"], focused
    box = page.locator("[data-testid=skip-link]").bounding_box()
    assert box and box["y"] >= 0, "the skip link shows when focused"
    _shot(page, "i29-10-skip-link-focused", full_page=False)
    page.keyboard.press("Enter")
    inside = page.evaluate("() => document.getElementById('main').contains(document.activeElement)")
    assert inside, "Enter on the skip link moves focus into the main content"
    page.keyboard.press("Tab")
    expect(page.locator(":focus")).to_have_text(re.compile("船舶を追加"))
    # Out of focus, the link is off the screen.
    box = page.locator("[data-testid=skip-link]").bounding_box()
    assert box and box["y"] + box["height"] <= 0


def test_departure_grid_scrolls_from_the_keyboard(browser, server, tmp_path) -> None:
    ctx = browser.new_context(locale="ja-JP", **PHONE)
    try:
        page = ctx.new_page()
        api = Api(ctx, server.url, OPERATOR)
        vessel = new_vessel(api, "Grid Keys Maru", PARTICULARS, ROWS)
        route = api.post(
            f"/vessels/{vessel['id']}/routes",
            {
                "name": "Keys route",
                "length_km": 29.0,
                "waypoints": [{"lat": a, "lon": b} for a, b in WAYPOINTS],
                "timetable": ["07:00", "13:00"],
            },
            expect=201,
        )
        assert route["id"]
        page.goto(f"{server.url}/vessels/{vessel['id']}/departures")
        issued = now_hour() - dt.timedelta(hours=1)
        good = tmp_path / "forecast.csv"
        good.write_bytes(csv_forecast(issued, 60, lambda k: 0.8, lambda k: 5.0, lambda k: 135.0, issued_at=issued))
        page.locator("#f-dep-file").set_input_files(str(good))
        page.locator("[data-testid=departures-send]").click()
        page.locator("[data-testid=departures-grid]").wait_for()
        region = page.locator(".dep-scroll")
        assert region.evaluate("e => e.scrollWidth > e.clientWidth"), "on a phone the grid scrolls sideways"
        ids = [v["id"] for v in axe_violations(page)]
        assert "scrollable-region-focusable" not in ids, ids
        expect(region).to_have_attribute("tabindex", "0")
        expect(region).to_have_attribute("aria-label", re.compile("判断表"))
        region.focus()
        page.keyboard.press("ArrowRight")
        page.keyboard.press("ArrowRight")
        page.wait_for_function("() => document.querySelector('.dep-scroll').scrollLeft > 0")
        _shot(page, "i29-10-departure-grid-focused-phone", full_page=False)
    finally:
        ctx.close()


def test_focus_goes_to_the_first_pasted_row(context, page, server) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Paste Focus Maru", PARTICULARS, ROWS[:1])
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    page.click("[data-testid=paste-open]")
    page.fill("[data-testid=paste-text]", "B\t12\t7.2\nC\t10\t6.4")
    page.locator("[data-testid=paste-apply]").focus()
    page.keyboard.press("Enter")
    expect(page.locator(".rows-table tbody tr[data-row-index]")).to_have_count(3)
    expect(page.locator("input[name='seat_rows.1.label']")).to_be_focused()
    expect(page.locator("input[name='seat_rows.1.label']")).to_have_value("B")
    _shot(page, "i29-10-paste-focus", full_page=False)
