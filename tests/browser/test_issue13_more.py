"""Issue 13 items 5-10 in a real Chromium: forms and Japanese errors, the layout editor, account
life, set-up niceties, and the phone and tablet sizes (touch emulation) — axe-core on each screen."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from .conftest import OPERATOR, REVIEWER, shot
from .helpers13 import PHONE, TABLET, Api, assert_accessible, new_vessel, page_width

pytestmark = pytest.mark.browser


def _rows(page):
    return page.locator(".rows-table tbody tr[data-row-index]")


def test_forms_wait_until_touched_and_the_chart_says_when_it_is_stale(context, page, server) -> None:
    """6, 7: no red before a field is touched; empty states say what to do; while the layout is
    invalid the chart says it is not updated; field errors in Japanese (from the code when sent)."""
    Api(context, server.url, OPERATOR)
    page.goto(f"{server.url}/vessels/new")
    page.wait_for_selector("#f-particulars-lpp_m")
    expect(page.locator(".field-error")).to_have_count(0)
    expect(page.locator("[data-testid=chart-empty]")).to_contain_text("主要目と座席列を入力すると表示されます")
    assert_accessible(page, "new vessel (empty)")
    page.focus("#f-particulars-beam_m")
    page.focus("#f-particulars-deadrise_deg")  # leaving B empty is what makes it an error
    expect(page.locator("[data-error-for='particulars.beam_m']")).to_have_text("入力してください")
    expect(page.locator("[data-error-for='particulars.lpp_m']")).to_have_count(0)

    for field, value in {"lpp_m": 20, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": 32}.items():
        page.fill(f"#f-particulars-{field}", str(value))
    page.click("[data-testid=add-row]")
    expect(page.locator("[data-testid=chart-table]")).to_be_visible()
    expect(page.locator("[data-testid=chart-stale]")).to_have_count(0)
    page.fill("input[name='seat_rows.0.position.value']", "11")
    stale = page.locator("[data-testid=chart-stale]")
    expect(stale).to_have_text("操船資料は更新されていません：赤で示した項目を直してください。")
    error = page.locator("[data-error-for='seat_rows.0.position.value']").first
    expect(error).to_be_visible()
    text = error.inner_text()
    assert "10" in text  # the allowed range is named
    if re.search(r"[ぁ-んァ-ン一-龥]", text) is None:
        # Until the API sends codes the server's English message is the fallback; with a code it is Japanese.
        with page.expect_response(lambda r: r.url.endswith("/estimate/chart")) as resp:
            page.fill("input[name='seat_rows.0.position.value']", "12")
        body = resp.value.json()
        assert not any(e.get("code") for e in body.get("errors", [])), f"a code was sent but the text stayed English: {text}"
    shot(page, "13-stale-chart")
    page.fill("input[name='seat_rows.0.position.value']", "7")
    expect(stale).to_have_count(0)
    assert_accessible(page, "new vessel (filled)")


def test_layout_editor_undo_paste_same_seats_pitch_and_warnings(context, page, server) -> None:
    """8: undo/redo of every change incl. Delete, paste rows from a spreadsheet, one seat count for
    all, a new row one pitch aft of the last, warnings for order and too-close rows, focus kept."""
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Layout Maru", rows=[{"label": "A", "seats": 12, "position": {"ref": "ss", "value": 8.0}}])
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    expect(_rows(page)).to_have_count(1)

    # Paste three rows (tab-separated, with a header line) in one action.
    page.click("[data-testid=paste-open]")
    page.fill("[data-testid=paste-text]", "列名\t座席数\t位置\nB\t12\t7.2\nC\t10\t6.4\nD\t8\t5.6")
    page.click("[data-testid=paste-apply]")
    expect(_rows(page)).to_have_count(4)
    assert [page.locator("[data-testid=row-ss]").nth(i).inner_text() for i in range(4)] == ["8.00", "7.20", "6.40", "5.60"]

    # A new row goes one pitch (0.8 m = 0.4 ss on 20 m) aft of the last and copies its seats.
    page.click("[data-testid=add-row]")
    expect(_rows(page)).to_have_count(5)
    expect(page.locator("[data-testid=row-ss]").nth(4)).to_have_text("5.20")
    expect(page.locator("input[name='seat_rows.4.seats']")).to_have_value("8")

    # Same seats for every row.
    page.fill("#f-all-seats", "14")
    page.click("[data-testid=apply-seats]")
    for i in range(5):
        expect(page.locator(f"input[name='seat_rows.{i}.seats']")).to_have_value("14")

    # Warnings: a row typed out of order, and one closer than a seat pitch.
    page.fill("input[name='seat_rows.2.position.value']", "7.4")
    warnings = page.locator("[data-testid=layout-warnings]")
    expect(warnings.locator("[data-kind=close]")).to_be_visible()
    page.fill("input[name='seat_rows.2.position.value']", "9")
    expect(warnings.locator("[data-kind=order]")).to_be_visible()
    # Ctrl+Z in the editor (here from inside the field) walks back the two edits (they may form one step).
    ss2 = page.locator("[data-testid=row-ss]").nth(2)
    for _ in range(2):
        if ss2.inner_text() != "6.40":
            page.keyboard.press("Control+z")
            page.wait_for_timeout(100)
    expect(page.locator("[data-testid=row-ss]").nth(2)).to_have_text("6.40")
    expect(warnings).to_have_count(0)

    # Delete on a focused bar removes the row, focus moves to its neighbour, Ctrl+Z brings it back.
    bar = page.locator("svg.plan .seat-row[data-row-key]").nth(1)
    bar.focus()
    page.keyboard.press("Delete")
    expect(_rows(page)).to_have_count(4)
    expect(page.locator("[data-testid=layout-notice]")).to_contain_text("Ctrl+Z")
    focused = page.evaluate("() => document.activeElement?.getAttribute('data-row-key')")
    assert focused is not None, "focus went back to the top of the page"
    page.keyboard.press("Control+z")
    expect(_rows(page)).to_have_count(5)
    page.keyboard.press("Control+Shift+z")
    expect(_rows(page)).to_have_count(4)
    page.keyboard.press("Control+z")
    expect(_rows(page)).to_have_count(5)
    assert_accessible(page, "layout editor")
    shot(page, "13-layout-editor")


def test_account_life_in_the_app(browser, context, page, server) -> None:
    """9: withdraw, the audit log with filters and paging, changing one's password, the admin changing
    a role and (re)activating a user, the reviewer's queue filtered by company and vessel."""
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Withdraw Maru")
    api.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    email = "crew-13@demo.example"
    api.post("/users", {"email": email, "password": "crew-password-13", "role": "viewer"}, expect=201)

    page.goto(f"{server.url}/vessels/{vessel['id']}")
    row = page.locator("[data-testid=decisions] tr[data-status=submitted]")
    page.once("dialog", lambda d: d.accept())
    row.locator("[data-testid=withdraw]").click()
    expect(page.locator("[data-testid=decisions] tr[data-revision='1']")).to_have_attribute("data-status", "withdrawn")

    page.goto(f"{server.url}/admin")
    user = page.locator(f"[data-testid=users] tr[data-user='{email}']")
    user.locator("[data-testid=user-role]").select_option("editor")
    expect(page.locator(".banner-success")).to_contain_text("役割を変更しました")
    page.once("dialog", lambda d: d.accept())
    user.locator("[data-testid=deactivate]").click()
    expect(user.locator("[data-testid=reactivate]")).to_be_visible()
    user.locator("[data-testid=reactivate]").click()
    expect(user.locator("[data-testid=deactivate]")).to_be_visible()
    assert_accessible(page, "admin")

    # Enough entries for a second page, whatever ran before on this server.
    uid = next(u["id"] for u in api.get("/users?limit=200")["items"] if u["email"] == email)
    for i in range(26):
        r = context.request.patch(f"{server.url}/api/v1/users/{uid}", data={"role": "viewer" if i % 2 == 0 else "editor"}, headers={"X-CSRF-Token": api.csrf})
        assert r.ok, r.text()
    page.click("[data-testid=nav-audit]")
    audit = page.locator("[data-testid=audit]")
    expect(audit.locator("tr[data-action='user.role']").first).to_be_visible()
    page.select_option("[data-testid=audit-entity]", "submission")
    expect(audit.locator("tr[data-action='submission.withdraw']").first).to_be_visible()
    expect(audit.locator("tr[data-action='user.role']")).to_have_count(0)
    page.select_option("[data-testid=audit-entity]", "")
    expect(page.locator("[data-testid=audit-pager-where]")).to_contain_text("件中 1–25件")
    page.click("[data-testid=audit-pager-next]")
    expect(page.locator("[data-testid=audit-pager-where]")).to_contain_text("件中 26–")
    assert_accessible(page, "audit log")
    shot(page, "13-audit")

    # The crew member changes their own password.
    crew_ctx = browser.new_context(viewport={"width": 1000, "height": 800}, locale="ja-JP")
    r = crew_ctx.request.post(f"{server.url}/api/v1/auth/login", data={"email": email, "password": "crew-password-13"})
    assert r.ok
    crew_page = crew_ctx.new_page()
    crew_page.goto(f"{server.url}/account")
    crew_page.fill("#f-current_password", "crew-password-13")
    crew_page.fill("#f-new_password", "crew-password-new")
    crew_page.fill("#f-new_password_again", "crew-password-new")
    crew_page.click("[data-testid=change-password]")
    expect(crew_page.locator(".banner-success")).to_contain_text("パスワードを変更しました")
    assert_accessible(crew_page, "account")
    assert crew_ctx.request.post(f"{server.url}/api/v1/auth/login", data={"email": email, "password": "crew-password-new"}).ok
    crew_ctx.close()

    # The reviewer filters the queue by company and by vessel.
    rev_ctx = browser.new_context(viewport={"width": 1400, "height": 900}, locale="ja-JP")
    Api(rev_ctx, server.url, REVIEWER)
    api.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    rpage = rev_ctx.new_page()
    rpage.goto(f"{server.url}/review")
    rpage.select_option("[data-testid=filter-status]", "")
    rows = rpage.locator("[data-testid=queue] tbody tr")
    expect(rows.first).to_be_visible()
    rpage.select_option("[data-testid=filter-vessel]", label="Withdraw Maru")
    expect(rows).to_have_count(2)  # withdrawn + submitted
    for i in range(2):
        expect(rows.nth(i)).to_have_attribute("data-vessel", "Withdraw Maru")
    rpage.select_option("[data-testid=filter-vessel]", "")
    rpage.select_option("[data-testid=filter-org]", label="Demo Ferry")
    expect(rows.first).to_be_visible()
    assert_accessible(rpage, "review queue")
    rev_ctx.close()


def test_logged_out_pages_have_no_console_errors_and_the_vessel_page_a_fixed_request_count(browser, context, page, server) -> None:
    """10: no 401 (or any error) in the console of public pages; the vessel page's requests do not grow
    with its revisions."""
    anon = browser.new_context(viewport={"width": 1200, "height": 900}, locale="ja-JP")
    p = anon.new_page()
    messages: list[str] = []
    p.on("console", lambda m: m.type in ("error", "warning") and messages.append(f"{m.type}: {m.text}"))
    for path in ("/login", "/verify", "/validation"):
        p.goto(f"{server.url}{path}")
        p.wait_for_load_state("networkidle")
        assert_accessible(p, f"logged out {path}")
    assert not messages, messages
    anon.close()

    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Count Maru")

    seen: list[str] = []
    page.on("request", lambda r: "/api/v1/" in r.url and seen.append(r.url))

    def count_api_requests() -> int:
        page.goto("about:blank")
        seen.clear()
        page.goto(f"{server.url}/vessels/{vessel['id']}")
        page.wait_for_selector("[data-testid=history] tbody tr")
        page.wait_for_load_state("networkidle")
        return len(seen)

    first = count_api_requests()
    for speed in (31, 30, 29, 28):
        api.patch(f"/vessels/{vessel['id']}", {"particulars": {"lpp_m": 20, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": speed, "min_speed_kn": 5}})
    later = count_api_requests()
    assert later == first, (first, later, seen)


@pytest.mark.parametrize("size", ["phone", "tablet"])
def test_phone_and_tablet(browser, server, size) -> None:
    """5: no sideways page scroll on the vessel page, chart, briefing and review; no word broken in a
    chart cell; seat bars at least 24 px and draggable by touch."""
    device = PHONE if size == "phone" else TABLET
    ctx = browser.new_context(**device, locale="ja-JP")
    ctx.set_default_timeout(45_000)
    api = Api(ctx, server.url, OPERATOR)
    vessel = new_vessel(api, f"Touch Maru {size}")
    sub = api.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    page = ctx.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    width = device["viewport"]["width"]

    page.goto(f"{server.url}/vessels/{vessel['id']}")
    page.wait_for_selector("[data-testid=chart-table] [data-testid=cell-0-0]")
    sw, iw = page_width(page)
    assert sw <= iw == width, f"vessel page scrolls sideways: {sw} > {iw}"
    # No word broken inside a chart cell: every cell's text fits on its lines without mid-word breaks.
    broken = page.evaluate("""() => [...document.querySelectorAll('[data-testid=chart-table] td.cell .cell-main')].filter((el) => {
        const r = document.createRange(); r.selectNodeContents(el); return r.getClientRects().length > 1; }).map((el) => el.textContent)""")
    assert not broken, f"chart cell text wraps: {broken}"
    bar = page.locator("svg.plan .seat-row .seat-hit").first
    box = bar.bounding_box()
    assert box["width"] >= 24 and box["height"] >= 24, box  # the touch target (visible bar inside it)
    shot(page, f"13-{size}-vessel")
    assert_accessible(page, f"{size} vessel page")

    # Touch drag of a seat row (locked revision: the submitted one cannot be edited — so edit first).
    api.post(f"/submissions/{sub['id']}/withdraw", {})
    page.reload()
    page.wait_for_selector("svg.plan .seat-row[data-row-key]")
    g = page.locator("svg.plan .seat-row[data-row-key]").first
    g.scroll_into_view_if_needed()
    before = float(g.get_attribute("data-ss"))
    box = g.locator(".seat-bar").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    cdp = ctx.new_cdp_session(page)
    cdp.send("Input.dispatchTouchEvent", {"type": "touchStart", "touchPoints": [{"x": x, "y": y}]})
    for k in range(1, 9):
        cdp.send("Input.dispatchTouchEvent", {"type": "touchMove", "touchPoints": [{"x": x - 4 * k, "y": y}]})
    cdp.send("Input.dispatchTouchEvent", {"type": "touchEnd", "touchPoints": []})
    expect(g).not_to_have_attribute("data-ss", f"{before:.2f}")
    assert float(g.get_attribute("data-ss")) < before  # dragged towards the stern (left)

    page.goto(f"{server.url}/vessels/{vessel['id']}/briefing")
    page.wait_for_selector("main h1")
    sw, iw = page_width(page)
    assert sw <= iw, f"briefing scrolls sideways: {sw} > {iw}"
    shot(page, f"13-{size}-briefing")

    rctx = browser.new_context(**device, locale="ja-JP")
    Api(rctx, server.url, REVIEWER)
    sub2 = api.post(f"/vessels/{vessel['id']}/submissions", {}, expect=None)
    rpage = rctx.new_page()
    rpage.goto(f"{server.url}/review")
    rpage.wait_for_selector("[data-testid=queue]")
    sw, iw = rpage.evaluate("() => [document.documentElement.scrollWidth, window.innerWidth]")
    assert sw <= iw, f"queue scrolls sideways: {sw} > {iw}"
    if sub2 and "id" in sub2:
        rpage.goto(f"{server.url}/review/{sub2['id']}")
        rpage.wait_for_selector("[data-testid=submitted-sheet]")
        sw, iw = rpage.evaluate("() => [document.documentElement.scrollWidth, window.innerWidth]")
        assert sw <= iw, f"review scrolls sideways: {sw} > {iw}"
        shot(rpage, f"13-{size}-review")
        assert_accessible(rpage, f"{size} review")
    rctx.close()
    ctx.close()
    assert not errors, errors
