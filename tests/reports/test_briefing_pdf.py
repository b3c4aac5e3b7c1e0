"""The A4 morning-briefing PDF: GET /vessels/{id}/briefing.pdf prints what GET /vessels/{id}/briefing
answers, on one page, the same bytes for the same forecast; and the renderer on its own (long names,
hostile text, 24 rows). HTTP tests run on SQLite and PostgreSQL (tests/conftest.py)."""

from __future__ import annotations

import datetime as dt
import re

import pytest

from safespeed.method import Hull, SeatRow
from safespeed.method.briefing import build_briefing
from safespeed.reports.briefing import MAX_SEAT_ROWS, render_briefing_html, render_briefing_pdf, sheet_from_briefing
from safespeed.reports.render import FONT_URL, InMemoryFetcher

from . import pdftools

ROUTE = {"name": "本渡—三角", "length_km": 30.0}
ISSUED = "2026-12-13T05:00:00Z"
SEAT_TABLE = (0, 0, 315, 842)
"""The left half of the page (points), where table 1 is: table 2 sits to its right on the same lines."""


def _route(client, vessel_id):
    response = client.post(f"/api/v1/vessels/{vessel_id}/routes", json=ROUTE)
    assert response.status_code == 201, response.text
    return response.json()


def _row_line(text: str, label: str) -> str:
    # The table's line: the label followed by its ss (the verdict above the tables names rows too).
    (line,) = [line for line in text.splitlines() if re.search(rf"\s{re.escape(label)}\s+\d+\.\d\s", f" {line} ")]
    return line


@pytest.mark.parametrize(("params", "closed"), [({"hs": 1.0, "speed": 20.0}, 5), ({"hs": 0.5, "speed": 30.0}, 0)])
def test_the_pdf_prints_the_json_briefing_on_one_a4_portrait_page(factory, params, closed):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    query = {**params, "route": route["id"]}
    brief = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params=query).json()

    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={**query, "issued_at": ISSUED})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/pdf"
    assert response.headers["content-disposition"] == (
        f'inline; filename="safespeed-briefing-{vessel["id"]}-2026-12-13T0500-ja.pdf"')
    pdf = response.content
    info = pdftools.info(pdf)
    assert info["Pages"] == "1" and info["Page size"] == "595.276 x 841.89 pts (A4)"  # portrait
    assert info["CreationDate"] == "2026-12-13T05:00:00Z"
    text = pdftools.text(pdf, layout=True)
    assert "Exship One" in text and "123-4567" in text and "本渡—三角（30 km）" in text
    assert "作成日時 2026-12-13 14:00 JST" in text

    assert sum(r["close_at_crossing"] for r in brief["rows"]) == closed
    seat_table = pdftools.text(pdf, layout=True, crop=SEAT_TABLE)
    for row in brief["rows"]:
        line = _row_line(seat_table, row["label"])
        speed = {"service": "基準速度", "suspend": "運航中止"}.get(row["status"]) or f"{row['max_speed_kn']:.1f}"
        assert speed in line.split(), (line, row)
        assert ("閉鎖する" in line) == row["close_at_crossing"] and ("使用可" in line) != row["close_at_crossing"]
    for option in brief["options"]:
        assert f"{option['speed_kn']:.1f}" in text.split()
        assert f"{option['passage_min']:.0f} 分" in text and f"+{option['delay_min']:.0f} 分" in text
    plain = "".join(pdftools.text(pdf).split())  # Japanese lines wrap anywhere
    for line in ("何よりも十分な見張り", "一定速力で直進する、最も厳しい状態", "この資料だけに頼って運航してはならない"):
        assert line in plain
    for font in pdftools.fonts(pdf):  # the bundled font only, embedded
        assert re.fullmatch(r"[A-Z]{6}\+SafespeedIPAexGothic(-Bold)?", font["name"]) and font["emb"] == "yes", font


@pytest.mark.parametrize("lang", ["ja", "en"])
def test_above_the_top_band_the_sheet_says_suspend_and_offers_nothing(factory, lang):
    """Issue 11 case 1 on paper: at 2.5 m ("over 2.0 m: suspend") every row reads suspend, the verdict
    says make for sheltered water or stay in port, there is no option table, and the sheet names the
    (unapproved) chart that bounds it."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    brief = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": 2.5}).json()
    pdf = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf",
                       params={"hs": 2.5, "issued_at": ISSUED, "lang": lang}).content
    assert pdftools.info(pdf)["Pages"] == "1"
    plain = "".join(pdftools.text(pdf).split())
    assert "".join(brief["messages"][lang]["verdict"].split()) in plain
    assert ("未承認（版1の標準チャート）" if lang == "ja" else "NOTapproved:rev.1chart") in plain
    if lang == "ja":
        assert "安全な海域へ避難するか港にとどまる" in plain and "未承認" in plain
        assert plain.count("運航中止") >= 1 + len(brief["rows"])
        assert "運航中止のため、減速・閉鎖の選択肢はない。" in plain and "閉鎖する座席列" not in plain
    else:
        assert "makeforshelteredwaterorstayinport" in plain
        assert "Rowstoclose" not in plain
    seat_table = pdftools.text(pdf, layout=True, crop=SEAT_TABLE)
    for row in brief["rows"]:
        assert ("運航中止" if lang == "ja" else "Suspend") in _row_line(seat_table, row["label"])


def test_an_approved_vessels_sheet_names_its_approval(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, submission = factory.approved_vessel(operator, reviewer)
    number = submission["approval"]["number"]
    pdf = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 1.2, "issued_at": ISSUED}).content
    plain = "".join(pdftools.text(pdf).split())
    assert f"承認番号{number}" in plain and "未承認" not in plain


def test_same_forecast_same_bytes_and_english(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}/briefing.pdf"
    first = operator.get(url, params={"hs": 1.0, "issued_at": ISSUED}).content
    assert operator.get(url, params={"hs": 1.0, "issued_at": "2026-12-13T14:00:00+09:00"}).content == first
    later = operator.get(url, params={"hs": 1.0, "issued_at": "2026-12-13T06:00:00Z"}).content
    assert later != first and "2026-12-13 15:00 JST" in pdftools.text(later)

    english = operator.get(url, params={"hs": 1.0, "issued_at": ISSUED, "lang": "en"})
    text = pdftools.text(english.content, layout=True)
    assert pdftools.info(english.content)["Pages"] == "1"
    assert "Morning briefing" in text and "tied sea 3.86√H" in text and "none given" in text
    assert "CLOSE" in text and "never operate by this sheet alone" in " ".join(pdftools.text(english.content).split())
    assert "Give a route to see the passage time" in text


def test_issue_time_defaults_to_this_utc_minute(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    before = dt.datetime.now(dt.timezone.utc).replace(second=0, microsecond=0)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 1.0})
    assert response.status_code == 200, response.text
    created = dt.datetime.fromisoformat(pdftools.info(response.content)["CreationDate"].replace("Z", "+00:00"))
    assert created.second == 0 and before <= created <= before + dt.timedelta(minutes=1)


def test_flags_are_footnotes(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    brief = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": 3.5}).json()
    assert "hs_m" in brief["flags"]
    pdf = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 3.5, "issued_at": ISSUED}).content
    text = pdftools.text(pdf)
    assert "注（手法の適用範囲外の値）" in text and "有義波高が3.0 m超" in text and "*1" in text


def test_another_organisation_gets_404_and_anonymous_401(factory):
    owner = factory.operator()
    vessel = factory.vessel(owner)
    path = f"/api/v1/vessels/{vessel['id']}/briefing.pdf"
    assert factory.operator().get(path, params={"hs": 1}).status_code == 404
    assert factory.anonymous().get(path, params={"hs": 1}).status_code == 401
    other_route = _route(owner, factory.vessel(owner)["id"])  # the owner's, but another vessel's route
    assert owner.get(path, params={"hs": 1, "route": other_route["id"]}).status_code == 404


@pytest.mark.parametrize(
    ("params", "field"),
    [({"hs": 0}, "hs"), ({}, "hs"), ({"hs": "x"}, "hs"), ({"hs": 1, "speed": 40}, "speed"), ({"hs": 1, "t1": -1}, "t1")],
)
def test_bad_input_is_the_json_endpoints_422(factory, params, field):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params=params)
    assert response.status_code == 422 and response.headers["content-type"] == "application/problem+json"
    assert field in [e["field"] for e in response.json()["errors"]]
    assert response.json() == operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params=params).json()


@pytest.mark.parametrize(("params", "field"), [({"lang": "fr"}, "lang"), ({"issued_at": "this morning"}, "issued_at"),
                                               ({"issued_at": "0001-01-01T00:00:00+05:00"}, "issued_at")])
def test_bad_lang_or_issue_time_is_422(factory, params, field):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 1, **params})
    assert response.status_code == 422 and response.headers["content-type"] == "application/problem+json"
    assert field in [e["field"] for e in response.json()["errors"]]


# --- the renderer alone --------------------------------------------------------------------------------


def _sheet(rows: int = 6, name: str = "高速艇 みさき", label: str = "row {i}") -> dict:
    seats = [SeatRow(7.6 - 2.4 * i / max(rows - 1, 1), label.format(i=i + 1)) for i in range(rows)]
    brief = build_briefing(Hull(20.0, 4.0, 12.5), seats, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0,
                           min_speed_kn=5.0).as_dict()
    brief.update(vessel={"name": name, "registration_number": "JP-123-4567", "revision": 3}, service_speed_kn=34.5,
                 min_speed_kn=5.0, route=ROUTE)
    return sheet_from_briefing(brief, issued_at=ISSUED)


def test_the_most_rows_and_a_long_name_keep_to_one_page():
    sheet = _sheet(MAX_SEAT_ROWS, name="高速旅客船 " * 33, label="客室前方 第{i}列 窓側")
    for lang in ("ja", "en"):
        pdf = render_briefing_pdf(sheet, lang)
        assert pdftools.info(pdf)["Pages"] == "1"
        assert f"{sheet['rows'][-1]['max_speed_kn']:.1f}" in pdftools.text(pdf).split()


def test_hostile_text_is_printed_literally_and_fetches_nothing():
    hostile = '<img src="file:///etc/passwd"><link rel=stylesheet href="https://evil.example/x.css">'
    sheet = _sheet(name=hostile, label="<b>{i}</b>")
    html = render_briefing_html(sheet, "en")
    assert "<img src=" not in html and "&lt;img src=&#34;file:///etc/passwd&#34;&gt;" in html
    fetcher = InMemoryFetcher()
    pdf = render_briefing_pdf(sheet, "en", fetcher=fetcher)
    assert all(url == FONT_URL for url in fetcher.requested)
    assert 'file:///etc/passwd' in pdftools.text(pdf) and "<b>1</b>" in pdftools.text(pdf)


def test_more_seat_rows_than_the_page_holds_is_422(factory):
    operator = factory.operator()
    rows = [{"label": f"row {i + 1}", "seats": 4, "position": {"ref": "ss", "value": 7.6 - 0.1 * i}}
            for i in range(MAX_SEAT_ROWS + 1)]
    vessel = factory.vessel(operator, seat_rows=rows)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf", params={"hs": 1.0})
    assert response.status_code == 422 and response.headers["content-type"] == "application/problem+json"
    assert [e["field"] for e in response.json()["errors"]] == ["seat_rows"]


@pytest.mark.parametrize("rule", ["close", "min_speed"])
def test_the_sheet_says_the_yellow_rule_and_shows_the_other_as_an_option(rule):
    """Issue 24 item 9: the briefing sheet names the organisation's yellow rule; under "close" its last
    option is the other rule's (every row open at 5 kn or less), marked so, in Japanese only."""
    seats = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]
    brief = build_briefing(Hull(20.0, 4.0, 12.5), seats, 34.5, 1.2, route_length_km=30.0, yellow_rule=rule).as_dict()
    brief.update(vessel={"name": "高速艇 みさき", "registration_number": None, "revision": 1}, service_speed_kn=34.5,
                 min_speed_kn=5.0, route=ROUTE)
    sheet = sheet_from_briefing(brief, issued_at=ISSUED)
    flat = "".join(pdftools.text(render_briefing_pdf(sheet, "ja")).split())
    said = {"close": "黄の座席列閉鎖する（旅客を座らせない）", "min_speed": "黄の座席列最低速度（5ノット）以下で航行"}
    assert said[rule] in flat and said["min_speed" if rule == "close" else "close"] not in flat
    assert "≤5.0" in flat
    assert ("なし（黄の列も使用・別の運用）" in flat) == (rule == "close")
    assert ("なし（黄の列も使用）" in flat) == (rule == "min_speed")
    (line,) = [ln for ln in pdftools.text(render_briefing_pdf(sheet, "ja"), layout=True).splitlines() if "≤5.0" in ln]
    assert not re.search(r"[A-Za-z]", line), line
    english = " ".join(pdftools.text(render_briefing_pdf(sheet, "en")).split())
    assert ("none (yellow rows open too; the other rule)" in english) == (rule == "close")
