"""Issue 13 in a real Chromium: the review loop as operators and reviewers live it (decisions, the
sheets that stay printable, the reviewer's chart diff), the suspend style, and axe-core on each screen."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from .conftest import ARTIFACTS, OPERATOR, REVIEWER, login, shot
from .helpers13 import ROWS, Api, assert_accessible, new_vessel, pdf_text

pytestmark = pytest.mark.browser


def _download(page, testid: str, name: str):
    with page.expect_download() as d:
        page.click(f"[data-testid={testid}]")
    path = ARTIFACTS / name
    ARTIFACTS.mkdir(exist_ok=True)
    d.value.save_as(path)
    return path


def test_review_loop_decisions_sheets_and_chart_diff(browser, context, page, server) -> None:
    """1, 2, 3: every decision is in front of the operator; the reviewer sees the exact sheet and the
    cells that change; every approved revision keeps its PDF; status changes arrive without a reload."""
    op = Api(context, server.url, OPERATOR)
    vessel = new_vessel(op, "Loop Maru")
    vid = vessel["id"]
    s1 = op.post(f"/vessels/{vid}/submissions", {}, expect=201)

    rev_ctx = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True, locale="ja-JP")
    rev_ctx.set_default_timeout(45_000)
    reviewer = Api(rev_ctx, server.url, REVIEWER)
    approval1 = reviewer.post(f"/submissions/{s1['id']}/approve", {"comment": "初回承認"})["approval"]["number"]

    # Revision 2: slower service speed and row A moved forward, so chart cells change.
    op.patch(f"/vessels/{vid}", {"particulars": {"lpp_m": 20, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": 30, "min_speed_kn": 5},
                                 "seat_rows": [{**ROWS[0], "position": {"ref": "ss", "value": 8.6}}, ROWS[1], {"label": "D", "seats": 8, "position": {"ref": "ss", "value": 1.0}}]})
    s2 = op.post(f"/vessels/{vid}/submissions", {}, expect=201)

    # The reviewer's screen: the submitted sheet as PDF (ja, en), input changes beside changed cells.
    rpage = rev_ctx.new_page()
    rpage.goto(f"{server.url}/review/{s2['id']}")
    diff = rpage.locator("[data-testid=chart-diff]")
    expect(diff).to_be_visible()
    changed = diff.locator("td[data-changed=true]")
    assert changed.count() >= 1
    assert "→" in changed.first.inner_text()
    expect(diff.locator("tr[data-diff-row=D]")).to_have_attribute("data-kind", "added")
    expect(diff.locator("tr[data-diff-row=C]")).to_have_attribute("data-kind", "removed")
    expect(rpage.locator("[data-testid=diff] li[data-change=particular]")).to_contain_text("30")
    ja = pdf_text(_download(rpage, "sub-pdf-ja", "issue13-sub-ja.pdf"))
    en = pdf_text(_download(rpage, "sub-pdf-en", "issue13-sub-en.pdf"))
    # The exact submitted sheet: revision 2, its digest, still a draft while under review.
    assert "Loop Maru" in ja and "Loop Maru" in en
    assert "Revision 2" in en and "DRAFT" in en and s2["chart_digest"][:16] in en
    assert s2["chart_digest"][:16] in ja
    assert_accessible(rpage, "review submission")
    shot(rpage, "13-review-diff")
    rpage.fill("#f-comment", "座席Dの位置（ss 1.0）の根拠を示してください。")
    rpage.click("[data-testid=reject]")
    expect(rpage.locator("h1 .badge")).to_have_attribute("data-status", "rejected")

    # The operator: the comment on the vessel page, in the fleet list and in the decision history.
    page.goto(server.url)  # the context already holds the operator's session
    row = page.locator("[data-testid=fleet] tr[data-vessel='Loop Maru']")
    expect(row.locator("[data-testid=fleet-comment]")).to_contain_text("座席Dの位置")
    assert_accessible(page, "fleet")
    row.locator("a").click()
    expect(page.locator("[data-testid=rejection-comment]")).to_contain_text("座席Dの位置（ss 1.0）の根拠を示してください。")
    expect(page.locator("[data-testid=rejection-comment]")).to_contain_text(REVIEWER)
    decisions = page.locator("[data-testid=decisions]")
    expect(decisions.locator("tr[data-revision='2']")).to_contain_text(REVIEWER)
    expect(decisions.locator("tr[data-revision='2'] [data-testid=decision-comment]")).to_contain_text("根拠を示して")
    expect(decisions.locator("tr[data-revision='1'] [data-testid=decision-approval]")).to_have_text(approval1)
    expect(decisions.locator("tr[data-revision='1'] .badge[data-status=valid]")).to_be_visible()
    # The approved revision 1 stays printable although revision 2 is newer.
    sheet1 = pdf_text(_download(page, "sheet-1-ja", "issue13-rev1-ja.pdf"))
    assert approval1 in sheet1 and "DRAFT" not in sheet1
    expect(page.locator("[data-testid=approval-revision]")).to_contain_text("第1版")
    assert_accessible(page, "vessel page")
    shot(page, "13-vessel-decisions")

    # Revision 3 approved while the operator's page stays open: no reload, the polling shows it.
    op.patch(f"/vessels/{vid}", {"particulars": {"lpp_m": 20, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": 30, "min_speed_kn": 5}, "seat_rows": ROWS})
    s3 = op.post(f"/vessels/{vid}/submissions", {}, expect=201)
    approval3 = reviewer.post(f"/submissions/{s3['id']}/approve", {})["approval"]["number"]
    expect(page.locator("[data-testid=approval-number]")).to_have_text(approval3, timeout=25_000)
    expect(page.locator("[data-testid=approval-revision]")).to_contain_text("第3版")
    expect(decisions.locator("tr[data-revision='1'] .badge[data-status=superseded]")).to_be_visible()
    sheet1 = pdf_text(_download(page, "sheet-1-en", "issue13-rev1-en.pdf"))
    assert approval1 in sheet1 and re.search(r"(?i)superseded", sheet1)

    # The reviewer revokes revision 3: the reviewer's header says revoked, the operator's page follows.
    rpage.goto(f"{server.url}/review/{s3['id']}")
    rpage.fill("#f-reason", "座席配置の再確認のため")
    rpage.once("dialog", lambda d: d.accept())
    rpage.click("[data-testid=revoke]")
    expect(rpage.locator("h1 .badge")).to_have_attribute("data-status", "revoked")
    expect(decisions.locator("tr[data-revision='3'] .badge[data-status=revoked]")).to_be_visible(timeout=25_000)
    shot(page, "13-vessel-revoked")
    rev_ctx.close()


def test_rejection_comment_and_approved_revision_on_postgresql(browser, pg_server) -> None:
    """1 and 3 on PostgreSQL: a reviewer rejects in the app, the operator sees the comment on the
    vessel page and in the fleet list; after an approval the decision history keeps the sheet."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, accept_downloads=True, locale="ja-JP")
    ctx.set_default_timeout(45_000)
    op = Api(ctx, pg_server.url, OPERATOR)
    vessel = new_vessel(op, "PG Maru")
    sub = op.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)

    rctx = browser.new_context(viewport={"width": 1280, "height": 900}, locale="ja-JP")
    rctx.set_default_timeout(45_000)
    Api(rctx, pg_server.url, REVIEWER)
    rpage = rctx.new_page()
    rpage.goto(f"{pg_server.url}/review")
    rpage.locator("[data-testid=queue] tr[data-vessel='PG Maru'] a").click()
    rpage.fill("#f-comment", "最前列の座席数を確認してください。")
    rpage.click("[data-testid=reject]")
    expect(rpage.locator("h1 .badge")).to_have_attribute("data-status", "rejected")

    page = ctx.new_page()
    page.goto(pg_server.url)
    expect(page.locator("[data-testid=fleet] tr[data-vessel='PG Maru'] [data-testid=fleet-comment]")).to_have_text("最前列の座席数を確認してください。")
    page.locator("[data-testid=fleet] tr[data-vessel='PG Maru'] a").click()
    expect(page.locator("[data-testid=rejection-comment]")).to_contain_text("最前列の座席数を確認してください。")
    expect(page.locator(f"[data-testid=decisions] tr[data-revision='1']")).to_contain_text(REVIEWER)

    op.patch(f"/vessels/{vessel['id']}", {"name": "PG Maru"} | {"seat_rows": ROWS[:2]})
    sub2 = op.post(f"/vessels/{vessel['id']}/submissions", {}, expect=201)
    rpage.goto(f"{pg_server.url}/review/{sub2['id']}")
    rpage.click("[data-testid=approve]")
    expect(rpage.locator("h1 .badge")).to_have_attribute("data-status", "approved")
    expect(page.locator("[data-testid=decisions] tr[data-revision='2'] .badge[data-status=valid]")).to_be_visible(timeout=25_000)
    expect(page.locator("[data-testid=rejection-comment]")).to_have_count(0)
    assert sub["revision"] == 1
    rctx.close()
    ctx.close()
