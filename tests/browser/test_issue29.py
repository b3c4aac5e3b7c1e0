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
from .conftest import OPERATOR, REVIEWER, login
from .helpers13 import PHONE, Api, assert_accessible, axe_violations, new_vessel, pdf_text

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


# --- 1: the briefing's one answer -----------------------------------------------------------------

MIN6 = {**PARTICULARS, "min_speed_kn": 6}


def _no_space(text: str) -> str:
    return re.sub(r"\s+", "", text)


def _run_briefing(page, speed: str) -> None:
    page.fill("#f-hs", "1.2")
    page.fill("#f-t1", "5")
    page.fill("#f-speed", speed)
    with page.expect_response(lambda r: "/briefing?" in r.url):
        page.click("[data-testid=briefing-run]")
    page.wait_for_selector("[data-testid=briefing-result]")


def _shown_closed(page) -> dict[str, bool]:
    rows = page.locator("[data-testid=briefing-row]")
    out = {}
    for i in range(rows.count()):
        row = rows.nth(i)
        text = row.locator("[data-testid=briefing-close-cell]").inner_text()
        assert ("使用禁止" in text) != ("使用可" in text), text
        out[row.get_attribute("data-label")] = "使用禁止" in text
    return out


def test_briefing_leads_with_the_recommended_option_and_agrees_with_its_tables(context, page, server, tmp_path) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "One Answer Maru", MIN6, ROWS)
    page.goto(f"{server.url}/vessels/{vessel['id']}/briefing")
    page.wait_for_selector("[data-testid=briefing]")

    # 1.2 m / 5 s at 30 kn: no row may go 30 kn. The headline is the option to sail, not "close all six".
    _run_briefing(page, "30")
    answer = api.get(f"/vessels/{vessel['id']}/briefing?hs=1.2&t1=5&speed=30")
    rec = answer["recommended_option"]
    assert rec is not None and answer["options"][rec]["closed_rows"] == ["1", "2", "3", "4", "5"]
    assert answer["options"][rec]["speed_kn"] == 7.0
    headline = page.locator("[data-testid=briefing-verdict]")
    expect(headline).to_have_text(answer["messages"]["ja"]["verdict"])
    expect(headline).to_contain_text("座席列 1 〜 5 を閉鎖し、7.0 ノット以下で航行する")
    expect(headline).not_to_contain_text("1 〜 6")
    # The other option beside it, and the recommended one highlighted in the options table.
    alternatives = page.locator("[data-testid=briefing-alternative]")
    expect(alternatives).to_have_count(1)
    expect(alternatives.first).to_contain_text("全座席列を使用し、6.0 ノット以下")
    recommended = page.locator("[data-testid=briefing-option][data-recommended=true]")
    expect(recommended).to_have_count(1)
    expect(recommended).to_have_attribute("data-speed", "7")
    expect(recommended).to_contain_text("推奨")
    assert recommended.evaluate("e => getComputedStyle(e.querySelector('td')).fontWeight") == "700"
    # The rows table says the same: rows 1-5 closed, row 6 open, at the recommended speed.
    assert _shown_closed(page) == {"1": True, "2": True, "3": True, "4": True, "5": True, "6": False}
    expect(page.locator("[data-testid=briefing-close-head]")).to_have_text("推奨案（7.0 ノット以下）で")
    _shot(page, "i29-01-briefing-30kn-ja")
    assert_accessible(page, "the briefing with its recommended option")

    # The PDF leads with the same sentence, before its tables, and marks the same option.
    with page.expect_download() as download:
        page.click("[data-testid=briefing-pdf-ja]")
    pdf = tmp_path / "briefing.pdf"
    download.value.save_as(pdf)
    text = _no_space(pdf_text(pdf))
    sentence = _no_space(answer["messages"]["ja"]["verdict"])
    assert sentence in text, text[:600]
    assert text.index(sentence) < text.index("表1"), "the headline comes before the tables"
    assert _no_space("ほかの選択肢：全座席列を使用し、6.0ノット以下") in text
    assert "◎推奨" in text
    import subprocess

    subprocess.run(
        ["pdftoppm", "-png", "-r", "60", "-singlefile", str(pdf), str(SHOTS / "i29-01-briefing-30kn-pdf")], check=True
    )

    # At 5 kn (below the 6 kn minimum): no "suspend" over rows the table shows open.
    _run_briefing(page, "5")
    answer5 = api.get(f"/vessels/{vessel['id']}/briefing?hs=1.2&t1=5&speed=5")
    expect(headline).to_have_text(answer5["messages"]["ja"]["verdict"])
    expect(headline).not_to_contain_text("運航中止")
    expect(headline).to_contain_text("座席列 1 〜 5 を閉鎖し")
    shown = _shown_closed(page)
    assert shown["6"] is False and all(shown[label] for label in "12345"), shown
    assert answer5["verdict"] == "close_rows"
    _shot(page, "i29-01-briefing-5kn-ja")

    # English: the server's English sentence, the same option marked.
    _run_briefing(page, "30")
    page.click("[data-testid=lang-toggle]")
    expect(headline).to_have_text(answer["messages"]["en"]["verdict"])
    expect(headline).to_contain_text("Close seat rows 1–5 and sail at 7.0 kn or less")
    expect(recommended).to_contain_text("Recommended")
    page.click("[data-testid=lang-toggle]")


def test_briefing_at_a_reachable_speed_names_the_rows_to_close_at_it(context, page, server) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Reachable Maru", PARTICULARS, ROWS)
    page.goto(f"{server.url}/vessels/{vessel['id']}/briefing")
    page.fill("#f-hs", "0.8")
    page.fill("#f-speed", "20")
    page.click("[data-testid=briefing-run]")
    answer = api.get(f"/vessels/{vessel['id']}/briefing?hs=0.8&speed=20")
    rec = answer["options"][answer["recommended_option"]]
    assert rec["speed_kn"] == 20.0
    headline = page.locator("[data-testid=briefing-verdict]")
    expect(headline).to_have_text(answer["messages"]["ja"]["verdict"])
    expect(headline).to_contain_text("を閉鎖し、予定速力 20 ノットで航行する")
    # At the crossing speed the table's column is the crossing speed's, and agrees with the headline.
    expect(page.locator("[data-testid=briefing-close-head]")).to_have_text("20 ノットで")
    shown = _shown_closed(page)
    assert {k for k, v in shown.items() if v} == set(rec["closed_rows"])
    expect(page.locator("[data-testid=briefing-alternative]")).to_have_count(len(answer["options"]) - 1)
    _shot(page, "i29-01-briefing-20kn-ja")


# --- 2: the outcome where the reviewer clicked ----------------------------------------------------


def _reviewer_page(browser, server):
    ctx = browser.new_context(viewport={"width": 1400, "height": 900}, locale="ja-JP")
    ctx.set_default_timeout(45_000)
    api = Api(ctx, server.url, REVIEWER)
    return ctx, api, ctx.new_page()


def test_the_reviewer_sees_the_outcome_where_they_clicked(browser, context, server) -> None:
    op = Api(context, server.url, OPERATOR)
    vessel = new_vessel(op, "Outcome Maru", PARTICULARS, ROWS)
    sub = op.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    rctx, reviewer, rpage = _reviewer_page(browser, server)
    try:
        rpage.goto(f"{server.url}/review/{sub['id']}")
        reject = rpage.locator("[data-testid=reject]")
        reject.scroll_into_view_if_needed()
        assert rpage.evaluate("() => document.documentElement.scrollHeight") > 1500, (
            "a long page: buttons far below the top"
        )
        # An empty comment: refused at the comment field, which gets the focus.
        reject.click()
        field_error = rpage.locator("[data-error-for=comment]")
        expect(field_error).to_have_text("差し戻しにはコメントが必要です。")
        expect(field_error).to_be_in_viewport()
        expect(rpage.locator("#f-comment")).to_be_focused()
        expect(rpage.locator("#f-comment")).to_have_attribute("aria-invalid", "true")
        assert reviewer.get(f"/submissions/{sub['id']}")["status"] == "submitted"
        _shot(rpage, "i29-02-reject-empty-comment", full_page=False)
        assert_accessible(rpage, "the refused rejection")

        # Approve: the number is said by the buttons, focused, announced as a status.
        rpage.locator("[data-testid=approve]").click()
        outcome = rpage.locator("[data-testid=decision-outcome]")
        number = reviewer.get(f"/submissions/{sub['id']}")["approval"]["number"]
        expect(outcome).to_have_text(f"第1版を承認しました。承認番号：{number}")
        expect(outcome).to_have_attribute("role", "status")
        expect(outcome).to_be_focused()
        expect(outcome).to_be_in_viewport()
        _shot(rpage, "i29-02-approved-outcome", full_page=False)
        assert_accessible(rpage, "the submission after approval")
    finally:
        rctx.close()


# --- 3: a resubmission that says what changed -----------------------------------------------------


def test_a_resubmission_shows_the_rejection_and_the_change_and_takes_a_comment(browser, context, page, server) -> None:
    op = Api(context, server.url, OPERATOR)
    vessel = new_vessel(op, "Resubmit Maru", PARTICULARS, ROWS)
    vid = vessel["id"]
    first = op.post(f"/vessels/{vid}/submissions", {}, expect=201)
    rctx, reviewer, rpage = _reviewer_page(browser, server)
    try:
        reviewer.post(f"/submissions/{first['id']}/reject", {"comment": "基準速度の根拠を示してください。"})
        op.patch(f"/vessels/{vid}", {"particulars": {**PARTICULARS, "service_speed_kn": 30}})

        # The operator submits revision 2 through a dialog with a comment field.
        page.goto(f"{server.url}/vessels/{vid}")
        page.locator("[data-testid=submit]").click()
        dialog = page.locator("[data-testid=submit-dialog]")
        expect(dialog).to_be_visible()
        expect(dialog).to_contain_text("第2版を承認申請")
        expect(page.locator("#f-submit_comment")).to_be_attached()
        # Cancel: nothing sent, the dialog gone from the page, focus back on the button.
        page.locator("[data-testid=submit-cancel]").click()
        expect(dialog).to_have_count(0)
        expect(page.locator("[data-testid=submit]")).to_be_focused()
        assert len(op.get(f"/submissions?vessel_id={vid}")["items"]) == 1
        page.locator("[data-testid=submit]").click()
        expect(dialog).to_be_visible()
        page.fill("#f-submit_comment", "基準速度を実測の 30 ノットに直しました。")
        _shot(page, "i29-03-submit-dialog", full_page=False)
        assert_accessible(page, "the submission dialog")
        page.locator("[data-testid=submit-confirm]").click()
        expect(page.locator("h1 .badge[data-status=submitted]")).to_be_visible()
        expect(dialog).not_to_be_visible()
        subs = op.get(f"/submissions?vessel_id={vid}")["items"]
        second = next(s for s in subs if s["revision"] == 2)
        assert second["comment"] == "基準速度を実測の 30 ノットに直しました。"

        # The reviewer: the last rejection, the submitter's comment, and the change since revision 1.
        rpage.goto(f"{server.url}/review/{second['id']}")
        expect(rpage.locator("[data-testid=last-rejection]")).to_contain_text("基準速度の根拠を示してください。")
        expect(rpage.locator("[data-testid=last-rejection]")).to_contain_text("第1版")
        expect(rpage.locator("[data-testid=submitter-comment]")).to_contain_text("実測の 30 ノット")
        diff = rpage.locator("[data-testid=diff]")
        expect(diff).not_to_contain_text("初回申請")
        expect(diff).to_contain_text("34.5 → 30")
        expect(rpage.locator("[data-testid=diff-base]")).to_contain_text("第1版（差し戻し）")
        _shot(rpage, "i29-03-resubmission-review")
        assert_accessible(rpage, "the review of a resubmission")
    finally:
        rctx.close()
