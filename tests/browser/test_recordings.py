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


# Latin-script words the Japanese screens may show: units, symbols and product names.
ALLOWED_LATIN = {"G", "Hz", "kn", "s", "m", "ss", "H1", "T1", "MiB", "phyphox", "ZIP", "CSV", "Physics", "Toolbox", "Sensor", "Logger", "AndroSensor",
                 "t", "az", "az_g", "az_mps2",  # the generic CSV's column names
                 "JCI",  # the report cited by name (JCI 2014 §4.2.4.2)
                 "SHA"}  # the evidence's hash named by its algorithm (SHA-256), as CSV and ZIP are

SEAT_ROWS = [row["label"] for row in exship1_vessel_body()["seat_rows"]]  # the user's own labels ("row 1", …)


def _assert_japanese(text: str, *own: str) -> None:
    """No English words in `text` but ALLOWED_LATIN and the user's own strings (file and column names)."""
    for s in own:
        text = text.replace(s, " ")
    text = re.sub(r"\b[0-9a-f]{16}…", " ", text)  # the evidence's hash (its first 16 hex digits): data
    words = set(re.findall(r"[A-Za-z][A-Za-z_0-9]*", text)) - ALLOWED_LATIN
    assert not words, f"English in the Japanese screen: {sorted(words)}\n{text}"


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

    # The Japanese page in Japanese: the time base by its name, no English words beside the file's own
    expect(page.locator("[data-testid=recording-time-base]")).to_have_text("時刻の基準: phyphoxの計測開始からの秒数")
    _assert_japanese(page.locator("[data-lang=ja]").inner_text(), "crossing <img src=x onerror=alert(1)>.zip", *SEAT_ROWS)

    page.click("[data-testid=recording-attach]")
    expect(page.locator("[data-testid=recording-attached]")).to_be_visible()
    # detached again (the recording stays), then attached for the reviewer
    page.click("[data-testid=recording-detach]")
    expect(page.locator("[data-testid=recording-attached]")).to_have_count(0)
    assert _api(page, "GET", f"/submissions/{submission['id']}/recordings") == []
    page.click("[data-testid=recording-attach]")
    expect(page.locator("[data-testid=recording-attached]")).to_be_visible()
    expect(page.locator("[data-testid=recording-detach]")).to_be_visible()
    page.click("[data-testid=lang-toggle]")
    expect(verdicts.nth(0)).to_contain_text(re.compile(r"1/1000 downward measured \d\.\d\d G, predicted \d\.\d\d G at 22 kn, H1/3 1.1 m"))
    expect(page.locator("[data-testid=recording-time-base]")).to_have_text("Time base: phyphox experiment time [s]")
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


def test_a_refused_file_is_explained_in_japanese(page, server, tmp_path):
    """A file with a word where a number belongs: the server's code and params (column, row, value) shown in
    Japanese (English after the toggle); a form field's error under its field; nothing stored."""
    rows = [f"{i / 50:.2f},{1.0 + 0.3 * (-1) ** (i // 25):.2f}" for i in range(50 * 70)]
    rows[40] = "0.80,abc"
    bad = tmp_path / "bad.csv"
    bad.write_text("t,az\n" + "\n".join(rows) + "\n")
    slow = tmp_path / "slow.csv"
    slow.write_text("t,az\n" + "\n".join(f"{i / 10:.1f},1.0" for i in range(1000)) + "\n")
    login(page, server, OPERATOR)
    vessel = _api(page, "POST", "/vessels", exship1_vessel_body(name="Refusal Maru"))
    page.goto(f"{server.url}/vessels/{vessel['id']}/recordings")
    expect(page.locator("[data-testid=recording-file-name]")).to_have_text("選択されていません")
    page.set_input_files("[data-testid=recording-file]", str(bad))
    expect(page.locator("[data-testid=recording-file-name]")).to_have_text("bad.csv")
    page.click("[data-testid=recording-send]")
    error = page.locator("[data-testid=upload-error]")
    expect(error).to_have_text("この記録は使えません： bad.csv の列「az」、42行目：「abc」は数値ではありません。")
    expect(error.locator("[data-code=file_not_a_number]")).to_have_count(1)
    _assert_japanese(page.locator("[data-testid=recording-upload]").inner_text(), "bad.csv", "abc", *SEAT_ROWS)
    shot(page, "rec-05-refused-ja")
    page.click("[data-testid=lang-toggle]")
    expect(error).to_have_text("This recording cannot be used: bad.csv, column “az”, row 42: “abc” is not a number.")
    page.click("[data-testid=lang-toggle]")

    page.set_input_files("[data-testid=recording-file]", str(slow))
    page.click("[data-testid=recording-send]")
    expect(error).to_have_text("この記録は使えません： 列「t」：サンプリング周波数 10 Hz は 20 Hz 未満です。")

    # a form field's problem is shown under that field, in Japanese
    page.fill("#f-hs_m", "-1")
    page.click("[data-testid=recording-send]")
    expect(page.locator("[data-error-for=hs_m]")).to_have_text("0より大きく20以下の値で入力してください")  # above 0: the 0 is refused
    expect(error).to_have_count(0)
    _assert_japanese(page.locator("[data-testid=recording-upload]").inner_text(), "slow.csv", *SEAT_ROWS)
    shot(page, "rec-06-field-error-ja")
    page.fill("#f-hs_m", "")

    # over the file limit: refused in the page, before any of it is sent (a sparse file: no disk, no RAM)
    huge = tmp_path / "huge.csv"
    with huge.open("wb") as out:
        out.truncate(64 * 2**20 + 1)
    uploads: list[str] = []
    page.on("request", lambda request: request.method == "POST" and "/recordings" in request.url and uploads.append(request.url))
    page.set_input_files("[data-testid=recording-file]", str(huge))
    page.click("[data-testid=recording-send]")
    expect(page.locator("[data-testid=recording-upload] .banner")).to_have_text("ファイルが大きすぎます（上限 64 MiB）。")
    assert uploads == []
    assert _api(page, "GET", f"/vessels/{vessel['id']}/recordings")["total"] == 0
    logout(page)


def test_slams_repairs_and_a_gravity_free_file_in_japanese_and_english(page, server, tmp_path):
    """Issue 24: a crossing with slams, a repeated time stamp, a filled hole and a long gap shows its
    slams per leg and what was done to its time stamps; a gravity-free export is refused in words."""
    crossing = synth.crossing(100, 300, sigma_g=0.3, max_down_g=0.94, seed=8, slams=(20, 4.0, 0.05), slam_phase=0.6)
    header, *rows = synth.phyphox_csv(crossing).decode().splitlines()
    rows = rows[:5000] + [rows[5000]] + rows[5000:9000] + rows[9006:20_000] + rows[20_300:]
    path = tmp_path / "slams.csv"
    path.write_text("\n".join([header, *rows]) + "\n")
    free = tmp_path / "Accelerometer.csv"
    free.write_bytes(synth.phyphox_csv(synth.without_gravity(synth.crossing(100, 90, tilt_deg=30, seed=2)), plain_axes=True))
    login(page, server, OPERATOR)
    vessel = _api(page, "POST", "/vessels", exship1_vessel_body(name="Slam Maru"))
    page.goto(f"{server.url}/vessels/{vessel['id']}/recordings")
    page.set_input_files("[data-testid=recording-file]", str(free))
    page.fill("#f-speed_kn", "24")
    page.click("[data-testid=recording-send]")
    error = page.locator("[data-testid=upload-error]")
    expect(error.locator("[data-code=file_no_gravity]")).to_have_count(1)
    expect(error).to_contain_text(re.compile(r"重力成分が 0\.0\d+ G で、1 G 前後（0\.8〜1\.2 G）ではありません"))
    _assert_japanese(page.locator("[data-testid=recording-upload]").inner_text(), "Accelerometer.csv", *SEAT_ROWS)

    page.set_input_files("[data-testid=recording-file]", str(path))
    page.click("[data-testid=recording-send]")
    page.wait_for_url(re.compile(r"/vessels/[^/]+/recordings/[^/]+$"))
    legs = page.locator("[data-testid=recording-legs] tbody tr")
    expect(legs).to_have_count(2)  # the 3 s gap at 200 s: two stretches, a leg each
    slams = page.locator("[data-testid=recording-slams]")
    counts = [int(slams.nth(i).inner_text().split(" ")[0]) for i in range(2)]
    cut = (crossing.slam_t_s > 199.9) & (crossing.slam_t_s < 203.1)  # slams in the 3 s cut out are gone
    assert sum(counts) == int((~cut).sum()) >= 18
    expect(slams.first).to_contain_text("回/分")
    repairs = page.locator("[data-testid=recording-repairs]")
    expect(repairs).to_contain_text("重複した時刻 1 件を除外")
    expect(repairs).to_contain_text("欠落 1 か所（最長 0.07 s）を補間")
    expect(repairs).to_contain_text("時刻 199.99 s の後に 3.01 s の欠落：前後を別区間として解析")
    _assert_japanese(page.locator("[data-lang=ja]").inner_text(), "slams.csv", *SEAT_ROWS)
    shot(page, "rec-07-slams-repairs-ja")
    page.click("[data-testid=lang-toggle]")
    expect(repairs).to_contain_text("1 repeated time stamps left out")
    expect(repairs).to_contain_text("a gap of 3.01 s after 199.99 s: analysed apart either side")
    expect(slams.first).to_contain_text("/min")
    page.click("[data-testid=lang-toggle]")
    logout(page)
