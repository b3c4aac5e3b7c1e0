"""The operator's and the reviewer's journey through the browser app, in a real Chromium against the
real server: draw a layout (dragging and typing), watch the chart change, download the PDF, submit;
the reviewer approves; the operator sees it approved; the public verify page says valid."""

from __future__ import annotations

import re
import subprocess

import pytest
from playwright.sync_api import expect

from .conftest import ARTIFACTS, OPERATOR, REVIEWER, login, logout, shot

pytestmark = pytest.mark.browser

VESSEL = "Kaiyo Maru 7"
LPP = 20.0


def _bar(page, i: int):
    return page.locator("svg.plan .seat-row").nth(i).locator(".seat-bar")


def _grid_x(page, ss: int) -> float:
    box = page.locator("svg.plan .ss-grid text").nth(ss).bounding_box()
    return box["x"] + box["width"] / 2


def _drag_to(page, i: int, ss: float) -> None:
    # The mouse works in viewport coordinates: bring the plan into view first.
    page.locator("svg.plan").scroll_into_view_if_needed()
    box = _bar(page, i).bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    lo, hi = int(ss), min(int(ss) + 1, 10)
    x = _grid_x(page, lo) + (_grid_x(page, hi) - _grid_x(page, lo)) * (ss - lo)
    page.mouse.move(cx, cy)
    page.mouse.down()
    page.mouse.move(x, cy, steps=12)
    page.mouse.up()


def _row_ss(page, i: int) -> float:
    return float(page.locator("[data-testid=row-ss]").nth(i).inner_text())


def _row_cells(page, i: int) -> list[str]:
    return [c.inner_text() for c in page.locator(f"[data-testid^=cell-{i}-]").all()]


def _set_ref(page, i: int, ref: str) -> None:
    """Changing the reference re-expresses the position; let that land before typing over it
    (fill's select-all would otherwise meet the re-render and append to the new text)."""
    value = page.locator(f"input[name='seat_rows.{i}.position.value']")
    before = value.input_value()
    page.select_option(f"select[name='seat_rows.{i}.position.ref']", ref)
    expect(value).not_to_have_value(before)


def _add_row(page) -> int:
    n = page.locator(".rows-table tbody tr[data-row-index]").count()
    page.click("[data-testid=add-row]")
    page.wait_for_selector(f".rows-table tr[data-row-index='{n}']")
    return n


def test_operator_and_reviewer_journey(page, server) -> None:
    login(page, server, OPERATOR)
    page.wait_for_selector("[data-testid=fleet]")
    shot(page, "01-fleet")

    page.click("[data-testid=new-vessel]")
    page.fill("#f-name", VESSEL)
    page.fill("#f-registration_number", "JP-7777")
    for field, value in {"lpp_m": LPP, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": 32, "min_speed_kn": 5}.items():
        page.fill(f"#f-particulars-{field}", str(value))
    page.wait_for_selector("svg.plan .hull-outline")

    # Three rows typed: as ss, as metres from the FP, as metres from the AP.
    i = _add_row(page)
    page.fill(f"input[name='seat_rows.{i}.position.value']", "7.5")
    page.fill(f"input[name='seat_rows.{i}.seats']", "8")
    i = _add_row(page)
    _set_ref(page, i, "from_fp_m")
    page.fill(f"input[name='seat_rows.{i}.position.value']", "6")
    i = _add_row(page)
    _set_ref(page, i, "from_ap_m")
    page.fill(f"input[name='seat_rows.{i}.position.value']", "12")
    page.fill(f"input[name='seat_rows.{i}.label']", "中央列")
    assert [_row_ss(page, k) for k in range(3)] == [7.5, 7.0, 6.0]

    # Three rows dragged into place; a drag snaps to 0.1 ss.
    for target in (5.0, 4.0, 3.0):
        i = _add_row(page)
        _drag_to(page, i, target)
        ss = _row_ss(page, i)
        assert abs(ss - target) <= 0.15, (target, ss)
        value = float(page.input_value(f"input[name='seat_rows.{i}.position.value']"))
        assert abs(value * 10 - round(value * 10)) < 1e-9, value
    assert page.locator("svg.plan .seat-row").count() == 6

    page.wait_for_selector("[data-testid=cell-5-0]")
    page.wait_for_function("document.querySelectorAll('[data-testid=chart-table] tbody tr').length === 6")
    page.wait_for_timeout(600)
    before = _row_cells(page, 5)
    shot(page, "02-editor-six-rows")

    # Moving the aftmost row forward makes its cells harsher, live, before anything is saved.
    _drag_to(page, 5, 8.5)
    assert _row_ss(page, 5) > 8.3
    page.wait_for_function(
        "before => [...document.querySelectorAll('[data-testid^=cell-5-]')].map(c => c.innerText).join('|') !== before",
        arg="|".join(before),
    )
    after = _row_cells(page, 5)
    assert after != before
    # Mid-drag answers may show on the way; the last one is for where the row was let go.
    expect(page.locator("[data-testid=chart-table] tbody tr").nth(5).locator("th")).to_contain_text(f"ss {_row_ss(page, 5):.1f}")
    page.wait_for_timeout(800)
    shot(page, "03-editor-row-moved-forward")

    # Keyboard: the selected row moves by 0.1 ss per arrow key.
    _bar(page, 0).click()
    start = _row_ss(page, 0)
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("ArrowRight")
    assert _row_ss(page, 0) == pytest.approx(start + 0.2, abs=1e-6)

    page.click("[data-testid=save]")
    page.wait_for_url(re.compile(r"/vessels/[0-9a-f-]{36}$"))
    page.wait_for_selector(".banner-success")
    page.wait_for_selector("h1 .badge[data-status=draft]")

    with page.expect_download() as download:
        page.click("[data-testid=pdf-ja]")
    pdf = ARTIFACTS / "journey-chart-ja.pdf"
    download.value.save_as(pdf)
    assert pdf.read_bytes()[:5] == b"%PDF-"
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    assert VESSEL in text

    page.click("[data-testid=submit]")
    page.click("[data-testid=submit-confirm]")  # the submission dialog (issue 29)
    page.wait_for_selector("h1 .badge[data-status=submitted]")
    shot(page, "04-submitted")
    logout(page)

    login(page, server, REVIEWER)
    page.wait_for_selector(f"[data-testid=queue] tr[data-vessel='{VESSEL}']")
    shot(page, "05-review-queue")
    page.locator(f"[data-testid=queue] tr[data-vessel='{VESSEL}'] a").click()
    page.wait_for_selector("[data-testid=chart-table]")
    page.wait_for_selector("[data-testid=diff]")
    shot(page, "06-review-submission")
    page.fill("#f-comment", "座席配置を確認しました。")
    page.click("[data-testid=approve]")
    number = page.locator("[data-testid=approval-number]").inner_text()
    assert re.fullmatch(r"JCI-\d{4}-\d{6}", number), number
    page.wait_for_selector("h1 .badge[data-status=approved]")
    logout(page)

    login(page, server, OPERATOR)
    badge = page.locator(f"[data-testid=fleet] tr[data-vessel='{VESSEL}'] .badge")
    assert badge.get_attribute("data-status") == "approved"
    assert badge.inner_text() == "承認済み"
    shot(page, "07-fleet-approved")

    # The verify page is public: a fresh browser context, never logged in.
    public = page.context.browser.new_context(viewport={"width": 1000, "height": 700}, locale="ja-JP")
    try:
        anonymous = public.new_page()
        anonymous.goto(f"{server.url}/verify/{number}")
        result = anonymous.locator("[data-testid=verify-result]")
        expect(result).to_have_attribute("data-status", "valid")
        assert "有効な承認です" in result.inner_text()
        assert VESSEL in result.inner_text()
        assert anonymous.locator("[data-testid=who]").count() == 0
        shot(anonymous, "08-verify-valid")
    finally:
        public.close()

    # Editing the approved vessel makes revision 2; history and the reviewer's diff say what changed.
    page.goto(server.url)
    page.locator(f"[data-testid=fleet] tr[data-vessel='{VESSEL}'] a").click()
    page.wait_for_selector("[data-testid=chart-table]")
    page.fill("#f-particulars-service_speed_kn", "30")
    page.click("[data-testid=save]")
    page.wait_for_selector(".banner-success")
    history = page.locator("[data-testid=history] tbody tr").first
    expect(history).to_contain_text("基準速度 [kn]: 32 → 30")
    page.click("[data-testid=submit]")
    page.click("[data-testid=submit-confirm]")  # the submission dialog (issue 29)
    page.wait_for_selector("h1 .badge[data-status=submitted]")
    shot(page, "09-revision-2-submitted")
    logout(page)
    login(page, server, REVIEWER)
    page.locator(f"[data-testid=queue] tr[data-vessel='{VESSEL}'] a").click()
    expect(page.locator("[data-testid=diff]")).to_contain_text("基準速度 [kn]: 32 → 30")
    shot(page, "09-review-diff")

    # Approving revision 2 supersedes the first approval; revoking the second is said on its page.
    page.click("[data-testid=approve]")
    second = page.locator("[data-testid=approval-number]").inner_text()
    assert second != number
    page.fill("#f-reason", "確認のための取消し")
    page.once("dialog", lambda d: d.accept())
    page.click("[data-testid=revoke]")
    expect(page.locator("[data-testid=approval-number] + .badge")).to_have_attribute("data-status", "revoked")
    for approval, status, words in ((number, "superseded", "失効"), (second, "revoked", "取り消されています")):
        page.goto(f"{server.url}/verify/{approval}")
        result = page.locator("[data-testid=verify-result]")
        expect(result).to_have_attribute("data-status", status)
        expect(result).to_contain_text(words)
    shot(page, "09-verify-revoked")
