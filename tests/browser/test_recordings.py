"""The recordings journey in a real Chromium against the real server: the operator uploads a phyphox
zip (progress shown), lands on the recording page (verdict, legs, time series, histogram), attaches it
to the open submission; the reviewer sees it in the review screen and opens it."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from tests.conftest import exship1_vessel_body
from tests.recordings import synth

from .conftest import OPERATOR, REVIEWER, login, logout, shot
from .helpers13 import assert_accessible

pytestmark = pytest.mark.browser


def _api(page, method: str, path: str, body=None):
    csrf = page.request.get(f"{page.url.split('/', 3)[0]}//{page.url.split('/', 3)[2]}/api/v1/me").json()["csrf_token"]
    base = f"{page.url.split('/', 3)[0]}//{page.url.split('/', 3)[2]}"
    response = page.request.fetch(f"{base}/api/v1{path}", method=method, data=body, headers={"X-CSRF-Token": csrf})
    assert response.ok, response.text()
    return response.json()


def test_upload_progress_recording_page_and_review(page, server, tmp_path):
    crossing = synth.crossing(100, 900, tilt_deg=40, seed=77, speed_steps=((450.0, 22.0), (900.0, 30.0)))
    path = tmp_path / "crossing <img src=x onerror=alert(1)>.zip"  # a file name with markup: shown as text, never as HTML
    path.write_bytes(synth.phyphox_zip(crossing))
    login(page, server, OPERATOR)
    vessel = _api(page, "POST", "/vessels", exship1_vessel_body(name="Recording Maru"))
    submission = _api(page, "POST", f"/vessels/{vessel['id']}/submissions", {})

    page.goto(f"{server.url}/vessels/{vessel['id']}")
    page.click("[data-testid=recordings-link]")
    page.wait_for_selector("[data-testid=recording-upload]")
    assert_accessible(page, "the recordings screen (upload form)")
    page.set_input_files("[data-testid=recording-file]", str(path))
    page.fill("#f-hs_m", "1.1")
    page.click("[data-testid=recording-send]")
    expect(page.locator("[data-testid=upload-progress] progress")).to_be_visible()
    shot(page, "rec-01-uploading")

    page.wait_for_url(re.compile(r"/vessels/[^/]+/recordings/[^/]+$"))
    verdicts = page.locator("[data-testid=recording-verdict]")
    expect(verdicts).to_have_count(2)
    # Japanese first: 1/1000 下向き加速度 実測 … G、推定 … G（22 kn、H1/3 1.1 m）
    expect(verdicts.nth(0)).to_contain_text(re.compile(r"実測 \d\.\d\d G、推定 \d\.\d\d G（22 kn、H1/3 1.1 m）"))
    expect(verdicts.nth(1)).to_contain_text("30 kn")
    expect(page.locator("h1")).to_contain_text("crossing <img src=x onerror=alert(1)>.zip")
    expect(page.locator("[data-testid=recording-legs] tbody tr")).to_have_count(2)
    page.wait_for_selector("[data-testid=recording-series] .main-svg")
    page.wait_for_selector("[data-testid=recording-histogram] .main-svg")
    expect(page.locator("[data-testid=recording-histogram]").first.locator(".bars path")).not_to_have_count(0)
    shot(page, "rec-02-recording-page")
    assert_accessible(page, "the recording page")

    page.click("[data-testid=recording-attach]")
    expect(page.locator("[data-testid=recording-attached]")).to_be_visible()
    page.click("[data-testid=lang-toggle]")
    expect(verdicts.nth(0)).to_contain_text(re.compile(r"1/1000 downward measured \d\.\d\d G, predicted \d\.\d\d G at 22 kn, H1/3 1.1 m"))
    page.click("[data-testid=lang-toggle]")

    page.goto(f"{server.url}/vessels/{vessel['id']}/recordings")
    summary = page.locator("[data-testid=evidence-summary] tbody tr")
    expect(summary).to_have_count(1)
    expect(summary.first).to_contain_text("7.60")
    shot(page, "rec-03-evidence-summary")
    assert_accessible(page, "the recordings list and evidence summary")
    logout(page)

    login(page, server, REVIEWER)
    page.goto(f"{server.url}/review/{submission['id']}")
    attached = page.locator("[data-testid=submission-recordings]")
    expect(attached.locator("[data-testid=recording-verdict]")).to_have_count(2)
    expect(attached).to_contain_text("crossing <img src=x onerror=alert(1)>.zip")
    shot(page, "rec-04-review")
    assert_accessible(page, "the review screen with attached recordings")
    attached.locator("[data-testid=recording-link]").click()
    expect(page.locator("[data-testid=recording-verdict]")).to_have_count(2)
    expect(page.locator("[data-testid=recording-delete]")).to_have_count(0)
    logout(page)
