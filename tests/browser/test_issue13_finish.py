"""Issue 13's last items in Chromium against the real server: the seat-row table fits a phone's card
(and a tablet's) with nothing scrolling inside it; a rejected revision says what the operator does next
(not that it is "locked"); the layout editor's undo history outlives a save, and the page says that
what was saved stays saved."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from .conftest import OPERATOR, REVIEWER, shot
from .helpers13 import PHONE, TABLET, Api, assert_accessible, new_vessel, page_width

FIVE_ROWS = [{"label": f"客室 前方 {i + 1} 列", "seats": 12, "position": {"ref": "from_fp_m", "value": round(3.0 + 1.6 * i, 1)}} for i in range(5)]


def _rows(page):
    return page.locator(".rows-table tbody tr[data-row-index]")


@pytest.mark.parametrize("size", ["phone", "tablet"])
def test_the_seat_row_table_fits_its_card(browser, server, size) -> None:
    device = PHONE if size == "phone" else TABLET
    ctx = browser.new_context(**device, locale="ja-JP")
    ctx.set_default_timeout(45_000)
    api = Api(ctx, server.url, OPERATOR)
    vessel = new_vessel(api, f"Narrow Maru {size}", rows=FIVE_ROWS)
    page = ctx.new_page()
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    expect(_rows(page)).to_have_count(5)
    pane = page.locator(".rows-pane")
    pane.scroll_into_view_if_needed()
    scroll, client = pane.evaluate("e => [e.scrollWidth, e.clientWidth]")
    assert scroll <= client, f"the seat-row table scrolls inside its card: {scroll} > {client}"
    sw, iw = page_width(page)
    assert sw <= iw, f"the page scrolls sideways: {sw} > {iw}"
    # Every field of every row lies inside the card, and is big enough for a finger.
    card = page.locator(".rows-pane").bounding_box()
    for field in page.locator(".rows-table tbody input, .rows-table tbody select, .rows-table tbody button").all():
        box = field.bounding_box()
        assert card["x"] - 0.5 <= box["x"] and box["x"] + box["width"] <= card["x"] + card["width"] + 0.5, (field.get_attribute("name"), box, card)
        assert box["height"] >= 24, (field.get_attribute("name"), box)
    if size == "phone":  # stacked: each field says which column it is
        label = page.locator(".rows-table tbody tr[data-row-index='0'] td.col-seats")
        assert label.evaluate("e => getComputedStyle(e, '::before').content") == '"座席数"'
    # Typed into by touch: tap the seat count of the last row, enter a number, the station table follows.
    seats = page.locator("input[name='seat_rows.4.seats']")
    seats.tap()
    seats.fill("9")
    expect(page.locator("[data-testid=unsaved], .tag-unsaved").first).to_be_visible()
    shot(page, f"13-finish-{size}-seat-rows")
    assert_accessible(page, f"{size} vessel editor with five seat rows")
    ctx.close()


def test_a_rejected_revision_says_what_to_do_next_and_undo_outlives_a_save(browser, context, page, server) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Sent Back Maru")
    submission = api.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    note = page.locator("[data-testid=revision-note]")
    expect(note).to_have_attribute("data-status", "submitted")
    expect(note).to_contain_text("第1版は審査中")

    rctx = browser.new_context(locale="ja-JP")
    Api(rctx, server.url, REVIEWER).post(f"/submissions/{submission['id']}/reject", {"comment": "座席位置を見直してください。"})
    rctx.close()
    page.reload()
    expect(note).to_have_attribute("data-status", "rejected")
    expect(note).to_have_text("第1版は差し戻されました。下の内容を直して保存すると第2版になり、再申請できます。")
    main = page.locator("main")
    expect(main).not_to_contain_text("変更できません")
    expect(main).not_to_contain_text("ロック")
    expect(page.locator("input[name='seat_rows.0.seats']")).to_be_editable()
    shot(page, "13-finish-rejected-ja")
    page.click("[data-testid=lang-toggle]")
    expect(note).to_have_text("Revision 1 was sent back. Correct it below and save: that makes revision 2, which you can submit again.")
    expect(main).not_to_contain_text("locked")
    shot(page, "13-finish-rejected-en")
    page.click("[data-testid=lang-toggle]")

    # Correct a row and save: revision 2, a draft that can be submitted.
    seats = page.locator("input[name='seat_rows.0.seats']")
    seats.fill("10")
    page.click("[data-testid=save]")
    notice = page.locator("[data-testid=editor-notice]")
    expect(notice).to_have_text("保存しました（第2版）。")
    expect(note).to_have_count(0)
    expect(page.locator("[data-testid=submit]")).to_be_enabled()

    # Undo past the save: the field goes back, the page says that this is unsaved and revision 2 stays.
    seats.focus()
    page.keyboard.press("Control+z")
    expect(seats).to_have_value("12")
    expect(page.locator(".tag-unsaved")).to_be_visible()
    expect(page.locator("[data-testid=changed-since-save]")).to_have_text(
        "第2版は保存済みのままです。その後の変更（元に戻した分を含む）はまだ保存されていません。保存すると第3版になります。")
    expect(page.locator("[data-testid=submit]")).to_be_disabled()
    expect(page.locator("[data-testid=pdf-ja]")).to_be_disabled()
    stored = api.get(f"/vessels/{vessel['id']}")
    assert stored["current_revision"]["number"] == 2 and stored["current_revision"]["seat_rows"][0]["seats"] == 10
    shot(page, "13-finish-undo-past-save")
    assert_accessible(page, "vessel page after an undo past a save")
    # Redo returns to what was saved: nothing unsaved any more.
    page.keyboard.press("Control+Shift+z")
    expect(seats).to_have_value("10")
    expect(page.locator(".tag-unsaved")).to_have_count(0)
    expect(page.locator("[data-testid=changed-since-save]")).to_have_count(0)
    expect(page.locator("[data-testid=submit]")).to_be_enabled()
    # Undo again and save: the old value becomes revision 3 (the saved revisions stay as they were).
    page.keyboard.press("Control+z")
    expect(seats).to_have_value("12")
    page.click("[data-testid=save]")
    expect(notice).to_have_text("保存しました（第3版）。")
    expect(page.locator("[data-testid=changed-since-save]")).to_have_count(0)
    assert api.get(f"/vessels/{vessel['id']}/revisions/2")["seat_rows"][0]["seats"] == 10
    assert api.get(f"/vessels/{vessel['id']}/revisions/3")["seat_rows"][0]["seats"] == 12
