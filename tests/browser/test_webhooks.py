"""The admin screen's webhooks section in Chromium, against the real server and its delivery worker: add an
endpoint (the secret shown once), watch a delivery arrive signed at a loopback receiver and in the log,
send it again, see the endpoint stopped after failures, resume it, delete it. In Japanese throughout."""

from __future__ import annotations

import re
import time

from playwright.sync_api import expect

from tests.browser.conftest import OPERATOR, login, shot
from tests.browser.helpers13 import assert_accessible
from tests.conftest import exship1_vessel_body
from tests.events.receiver import Receiver

API = "/api/v1"


def _api(page, server, method: str, path: str, body=None):
    csrf = page.request.get(f"{server.url}{API}/me").json()["csrf_token"]
    response = page.request.fetch(f"{server.url}{API}{path}", method=method, data=body, headers={"X-CSRF-Token": csrf})
    assert response.ok, response.text()
    return response.json()


def _wait(condition, timeout_s: float = 30) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline
        time.sleep(0.1)


def test_admin_manages_a_webhook_and_its_delivery_log(page, server) -> None:
    receiver = Receiver()
    try:
        login(page, server, OPERATOR)
        page.click(".topbar nav a[href='/admin']")
        section = page.locator("[data-testid=webhooks]")
        expect(section).to_contain_text("ウェブフック")
        page.fill("#f-url", "ftp://example.test/x")
        section.locator("form button[type=submit]").click()
        page.locator("[data-error-for=url]").wait_for()
        assert_accessible(page, "Admin: the webhook form with a field error")
        page.fill("#f-url", receiver.url("/browser"))
        # Submitted, approved and withdrawn only.
        for label in ("差し戻し", "承認の取消し", "承認の失効（新版承認）", "資料の再発行（計算エンジン更新）", "計測記録の追加"):
            section.locator("[data-testid=webhook-types] label", has_text=re.compile(f"^\\s*{re.escape(label)}\\s*$")).locator("input").uncheck()
        section.locator("form button[type=submit]").click()
        secret = page.locator("[data-testid=new-webhook-secret]")
        secret.wait_for()
        receiver.secrets["/browser"] = secret.inner_text()
        row = section.locator(f"tr[data-webhook='{receiver.url('/browser')}']")
        expect(row).to_contain_text("有効")
        expect(row).to_contain_text("審査申請")
        assert_accessible(page, "Admin: a new webhook and its secret")

        vessel = _api(page, server, "POST", "/vessels", exship1_vessel_body(name="Webhook Ferry", registration_number=None))
        submission = _api(page, server, "POST", f"/vessels/{vessel['id']}/submissions", {})
        got = receiver.wait_for("/browser", 1)
        assert got[0]["type"] == "submission.submitted" and got[0]["data"]["submission_id"] == submission["id"]
        assert all(valid for _p, _i, valid in receiver.requests)

        row.locator("button", has_text="配信履歴").click()
        log = page.locator("[data-testid=delivery-log]")
        entry = log.locator(f"tr[data-delivery='{got[0]['id']}']")
        expect(entry).to_contain_text("配信済み")
        expect(entry).to_contain_text("応答コード 204")
        assert_accessible(page, "Admin: the delivery log")
        entry.locator("button", has_text="再送").click()
        _wait(lambda: len(receiver.requests) == 2)
        assert receiver.requests[-1][1] == got[0]["id"] and len(receiver.processed) == 1  # the same webhook-id, once processed

        # The receiver breaks: two failures in a row stop the endpoint (this server's setting), and the screen says so.
        receiver.fail_first = 1_000
        _api(page, server, "POST", f"/submissions/{submission['id']}/withdraw")
        hook_id = _api(page, server, "GET", "/webhooks")["items"][-1]["id"]
        _wait(lambda: _api(page, server, "GET", f"/webhooks/{hook_id}")["enabled"] is False)
        page.reload()
        stopped = page.locator("[data-testid=webhook-stopped]")
        expect(stopped).to_contain_text("停止しました")
        expect(row).to_contain_text("停止中")
        row.locator("button", has_text="配信履歴").click()
        expect(log.locator("tr", has_text="申請の取下げ")).to_contain_text("配信待ち")
        shot(page, "30-webhooks-stopped")
        assert_accessible(page, "Admin: a stopped webhook")
        text = section.inner_text()
        assert not re.search(r"\b(pending|delivered|failed|Webhook|HTTP)\b", text), text
        # Fixed and resumed: the waiting event goes out.
        receiver.fail_first = 0
        row.locator("button", has_text="再開").click()
        expect(stopped).to_have_count(0)
        got = receiver.wait_for("/browser", 2)
        assert got[1]["type"] == "submission.withdrawn"

        page.once("dialog", lambda d: d.accept())
        row.locator("button", has_text="削除").click()
        expect(row).to_have_count(0)
    finally:
        receiver.close()
