"""Language toggle, validation errors at their field, and the unsaved-changes and conflict guards."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from .conftest import OPERATOR, REVIEWER, login, logout, shot

pytestmark = pytest.mark.browser


def test_language_toggle_shows_japanese_and_english_and_persists(page, server) -> None:
    page.goto(f"{server.url}/login")
    assert page.locator("h1").inner_text() == "ログイン"
    assert page.get_attribute("html", "lang") == "ja"
    shot(page, "10-login-ja")
    page.click("[data-testid=lang-toggle]")
    assert page.locator("h1").inner_text() == "Log in"
    assert page.get_attribute("html", "lang") == "en"
    page.reload()
    assert page.locator("h1").inner_text() == "Log in"
    login(page, server, OPERATOR)
    page.wait_for_selector("[data-testid=fleet]")
    assert page.locator("h1").inner_text() == "Fleet"
    page.locator("[data-testid=fleet] a").first.click()
    page.wait_for_selector("[data-testid=chart-table]")
    assert "Service" in page.locator("[data-testid=chart-table]").inner_text()
    assert "Closed" in page.locator("[data-testid=chart-table]").inner_text()  # the default yellow rule
    shot(page, "11-editor-en")
    page.click("[data-testid=lang-toggle]")
    assert "基準速度" in page.locator("[data-testid=chart-table]").inner_text()
    assert "閉鎖" in page.locator("[data-testid=chart-table]").inner_text()


def _open_demo_vessel(page, server) -> None:
    login(page, server, OPERATOR)
    page.locator("[data-testid=fleet] a", has_text="Demo Ferry 1").click()
    page.wait_for_selector("[data-testid=chart-table]")


def test_validation_errors_show_at_their_field(page, server) -> None:
    _open_demo_vessel(page, server)
    # The API's range check (problem+json naming particulars.lpp_m) shows under the Lpp input.
    page.fill("#f-particulars-lpp_m", "0")
    error = page.locator("[data-error-for='particulars.lpp_m']")
    error.wait_for()
    assert "0" in error.inner_text()
    assert page.get_attribute("#f-particulars-lpp_m", "aria-invalid") == "true"
    # A seat row put outside the hull is named at its own position field.
    page.fill("#f-particulars-lpp_m", "20")
    page.fill("input[name='seat_rows.0.position.value']", "12")
    page.locator("[data-error-for='seat_rows.0.position.value']").wait_for()
    # Not a number: said before anything is sent.
    page.fill("#f-particulars-beam_m", "abc")
    assert page.locator("[data-error-for='particulars.beam_m']").inner_text() == "数値を入力してください"
    shot(page, "12-validation-errors")


def test_leaving_with_unsaved_changes_warns(page, server) -> None:
    _open_demo_vessel(page, server)
    page.fill("#f-particulars-service_speed_kn", "30")
    messages: list[str] = []

    def dismiss(dialog) -> None:
        messages.append(dialog.message)
        dialog.dismiss()

    page.once("dialog", dismiss)
    page.locator(".topbar nav a").first.click()
    assert messages and "保存していない変更" in messages[0]
    assert "/vessels/" in page.url


def test_stale_save_offers_to_reload(context, server) -> None:
    first, second = context.new_page(), context.new_page()
    _open_demo_vessel(first, server)
    second.goto(first.url)
    second.wait_for_selector("[data-testid=chart-table]")
    first.fill("#f-particulars-service_speed_kn", "33")
    first.click("[data-testid=save]")
    first.wait_for_selector(".banner-success")
    second.fill("#f-particulars-service_speed_kn", "31")
    second.click("[data-testid=save]")
    second.wait_for_selector("[data-testid=reload]")
    shot(second, "13-conflict")
    second.click("[data-testid=reload]")
    expect(second.locator("#f-particulars-service_speed_kn")).to_have_value("33")
    expect(second.locator("[data-testid=reload]")).to_have_count(0)


def test_lost_connection_is_said_plainly(context, page, server) -> None:
    _open_demo_vessel(page, server)
    context.set_offline(True)
    page.fill("#f-particulars-service_speed_kn", "30")
    page.click("[data-testid=save]")
    banner = page.locator("[data-testid=connection-lost]")
    banner.wait_for()
    assert "サーバーに接続できません" in banner.inner_text()
    shot(page, "14-connection-lost", full_page=False)
    context.set_offline(False)
    # Back online, the next call clears the banner and the save goes through.
    page.click("[data-testid=save]")
    page.wait_for_selector(".banner-success")
    expect(banner).to_have_count(0)


def test_admin_adds_and_deactivates_a_user(page, server) -> None:
    login(page, server, OPERATOR)
    page.click(".topbar nav a[href='/admin']")
    page.wait_for_selector("[data-testid=users] tr[data-user='operator@demo.example']")
    form = page.locator("form:has(#f-password)")
    page.fill("#f-email", "deckhand@demo.example")
    page.fill("#f-password", "short")
    page.select_option("#f-role", "viewer")
    form.locator("button[type=submit]").click()
    page.locator("[data-error-for=password]").wait_for()
    page.fill("#f-password", "a-long-enough-password")
    form.locator("button[type=submit]").click()
    row = page.locator("[data-testid=users] tr[data-user='deckhand@demo.example']")
    expect(row).to_contain_text("閲覧者")
    expect(row).to_contain_text("有効")
    page.once("dialog", lambda d: d.accept())
    row.locator("button").click()
    expect(row).to_contain_text("無効")
    # The admin cannot lock themselves out from here.
    expect(page.locator("[data-testid=users] tr[data-user='operator@demo.example'] button")).to_have_count(0)


def _save_yellow_rule(page, rule: str) -> None:
    page.click(".topbar nav a[href='/admin']")
    card = page.locator("[data-testid=yellow-rule-card]")
    card.locator(f"[data-testid=yellow-rule-{rule}]").check()
    card.locator("[data-testid=save-yellow-rule]").click()
    expect(card).to_contain_text("黄色の欄の運用を保存しました。")


def test_admin_chooses_what_yellow_means_and_the_chart_legend_says_it(page, server) -> None:
    """Issue 24 item 9: one rule per organisation, default close, in the chart's legend in its words."""
    login(page, server, OPERATOR)
    page.click(".topbar nav a[href='/admin']")
    card = page.locator("[data-testid=yellow-rule-card]")
    expect(card.locator("[data-testid=yellow-rule-close]")).to_be_checked()
    page.click(".topbar nav a[href='/']")
    page.locator("[data-testid=fleet] a").first.click()
    legend = page.locator("[data-testid=legend-yellow]")
    expect(legend).to_have_text("黄「閉鎖」：座席列を閉鎖し、旅客を座らせない範囲（最低速度5ノットでも基準を超える）")
    try:
        _save_yellow_rule(page, "min_speed")
        page.reload()  # the rule comes with the session, as the time zone does
        page.click(".topbar nav a[href='/']")
        page.locator("[data-testid=fleet] a").first.click()
        expect(legend).to_have_text("黄「5ノット以下」：最低速度（5ノット）以下で航行すべき範囲")
        expect(page.locator("[data-testid=chart-table]")).to_contain_text("5ノット以下")
    finally:
        _save_yellow_rule(page, "close")


def test_admin_creates_an_api_token_shown_once(page, server) -> None:
    login(page, server, OPERATOR)
    page.click(".topbar nav a[href='/admin']")
    page.fill("#f-token_name", "SMS integration")
    page.select_option("#f-token_role", "viewer")
    page.click("form:has(#f-token_name) button[type=submit]")
    secret = page.locator("[data-testid=new-token]")
    secret.wait_for()
    assert len(secret.inner_text()) > 20
    row = page.locator("table.list tr", has_text="SMS integration")
    row.wait_for()
    assert "未使用" in row.inner_text()
    shot(page, "15-admin")
    page.once("dialog", lambda d: d.accept())
    row.locator("button").click()
    expect(row.locator(".badge-revoked")).to_have_count(1)


def test_server_error_is_said_plainly(page, server) -> None:
    login(page, server, OPERATOR)
    page.wait_for_selector("[data-testid=fleet]")
    # Fault injection: the real server cannot be made to fail on cue, so one answer is replaced.
    page.route("**/api/v1/vessels?*", lambda route: route.fulfill(
        status=503, content_type="application/problem+json",
        body='{"type":"about:blank","title":"Service Unavailable","status":503,"detail":"The database is unavailable; try again shortly."}',
    ))
    page.reload()
    banner = page.locator("[data-testid=server-error]")
    banner.wait_for()
    assert "サーバーでエラーが発生しました" in banner.inner_text()
    assert page.locator(".banner-error", has_text="サーバーでエラーが発生しました").count() >= 1
    shot(page, "16-server-error", full_page=False)


def test_reviewer_rejects_with_a_comment_and_the_operator_sees_it(context, page, server) -> None:
    login(page, server, OPERATOR)
    # Set-up through the API (same cookie session), so this test owns its vessel.
    csrf = context.request.get(f"{server.url}/api/v1/me").json()["csrf_token"]
    created = context.request.post(
        f"{server.url}/api/v1/vessels",
        headers={"X-CSRF-Token": csrf},
        data={
            "name": "Reject Maru",
            "particulars": {"lpp_m": 18, "beam_m": 4, "deadrise_deg": 15, "service_speed_kn": 28},
            "seat_rows": [{"label": "A", "seats": 12, "position": {"ref": "ss", "value": 6}}],
        },
    )
    assert created.status == 201, created.text()
    page.goto(f"{server.url}/vessels/{created.json()['id']}")
    page.click("[data-testid=submit]")
    page.click("[data-testid=submit-confirm]")  # the submission dialog (issue 29)
    page.wait_for_selector("h1 .badge[data-status=submitted]")
    logout(page)

    login(page, server, REVIEWER)
    page.locator("[data-testid=queue] tr[data-vessel='Reject Maru'] a").click()
    page.click("[data-testid=reject]")
    # Refused at the comment field (issue 29), not in a banner at the top of the page.
    expect(page.locator("[data-error-for=comment]")).to_contain_text("コメントが必要")
    page.fill("#f-comment", "座席Aの位置を確認してください。")
    page.click("[data-testid=reject]")
    page.wait_for_selector("h1 .badge[data-status=rejected]")
    logout(page)

    login(page, server, OPERATOR)
    badge = page.locator("[data-testid=fleet] tr[data-vessel='Reject Maru'] .badge")
    expect(badge).to_have_attribute("data-status", "rejected")
    expect(badge).to_have_text("差し戻し")


def _vessel_page_requests(page, server, vessel_id: str, revisions: int) -> list[str]:
    """The API requests the vessel page makes to show itself with its history of `revisions` rows."""
    seen: list[str] = []

    def record(request) -> None:
        if "/api/v1/" in request.url:
            seen.append(f"{request.method} {request.url.split('/api/v1', 1)[1].split('?', 1)[0]}")

    page.on("request", record)
    page.goto(f"{server.url}/vessels/{vessel_id}")
    page.wait_for_selector("[data-testid=chart-table]")
    expect(page.locator("[data-testid=history] tbody tr")).to_have_count(revisions)
    page.wait_for_load_state("networkidle")
    page.remove_listener("request", record)
    return seen


def test_the_vessel_page_loads_in_the_same_requests_whatever_its_history(context, page, server) -> None:
    """No request per revision: the history's inputs come with the list (?include=inputs)."""
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    rows = [{"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 6.8, 6.0))]
    particulars = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
    created = context.request.post(f"{api}/vessels", headers={"X-CSRF-Token": csrf},
                                   data={"name": "History 12", "particulars": particulars, "seat_rows": rows})
    assert created.status == 201, created.text()
    vessel_id = created.json()["id"]
    one = _vessel_page_requests(page, server, vessel_id, 1)

    for speed in (33.0, 32.0, 31.0):
        etag = context.request.get(f"{api}/vessels/{vessel_id}").headers["etag"]
        edited = context.request.patch(f"{api}/vessels/{vessel_id}", headers={"X-CSRF-Token": csrf, "If-Match": etag},
                                       data={"particulars": {"service_speed_kn": speed}})
        assert edited.status == 200, edited.text()
    four = _vessel_page_requests(page, server, vessel_id, 4)

    assert sorted(set(four)) == sorted(set(one)), (one, four)
    assert [r for r in four if "/revisions" in r] == [f"GET /vessels/{vessel_id}/revisions"]
    # and the history still says what changed, from the list alone
    expect(page.locator("[data-testid=history] tbody tr").first).to_contain_text("31")
    shot(page, "i12-vessel-history-one-request")
