"""The one-page bridge chart PDF, read back with poppler: text, page count, colours, fonts, bytes."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest
from weasyprint import HTML

from safespeed.method import LIMITS, Criterion, Hull, SeatRow, build_chart
from safespeed.reports.render import (
    FONT_URL,
    MAX_BANDS,
    MAX_SEAT_ROWS,
    STATUS_COLOURS,
    InMemoryFetcher,
    RefusedURL,
    _view,
    qr_data_uri,
    render_chart_html,
    render_chart_pdf,
)

from . import pdftools
from .conftest import APPROVAL, exship1_chart, make_sheet

CJK = re.compile(r"[\u3000-\u30ff\u3400-\u9fff\uff00-\uffef]")
COLOUR_TOLERANCE = 3


def _hex_rgb(colour: str) -> tuple[int, int, int]:
    return tuple(int(colour[i : i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]


def _limit_speeds(chart: dict) -> list[str]:
    return [f"{c['speed_kn']:.1f}" for row in chart["rows"] for c in row["cells"] if c["status"] == "limit"]


def _flagged_chart(rows: int = 8) -> dict:
    """Outside the envelope on every count: Lpp 30 m, Lpp/B 7.5, β 8°, 50 kn service speed."""
    ss = [round(9.6 - 8.8 * i / max(rows - 1, 1), 1) for i in range(rows)]
    return build_chart(Hull(30.0, 4.0, 8.0), [SeatRow(s, str(i)) for i, s in enumerate(ss, start=1)], 50.0).as_dict()


# --- text -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("pdf_fixture", ["approved_pdf", "approved_pdf_en"])
def test_text_shows_vessel_approval_and_every_speed_of_table_1(request, pdf_fixture):
    text = pdftools.text(request.getfixturevalue(pdf_fixture))
    assert "高速艇 みさき" in text
    assert "JP-123-4567" in text
    assert APPROVAL["number"] in text and APPROVAL["date"] in text and APPROVAL["organisation"] in text
    assert APPROVAL["verify_url"] in text
    speeds = _limit_speeds(exship1_chart())
    assert speeds == ["10.6", "12.3", "14.0", "16.1", "18.4", "5.9", "21.0", "7.1", "5.1"]
    words = pdftools.text(request.getfixturevalue(pdf_fixture)).split()
    for speed in speeds:
        assert speed in words


def test_exact_sheet_prints_every_limit_rounded_down():
    """Issue 24 item 8: exact mode's 10.59 and 18.38 kn print as 10.5 and 18.3, never above the limit."""
    seats = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]
    chart = build_chart(Hull(20.0, 4.0, 12.5), seats, 34.5).as_dict()
    words = pdftools.text(render_chart_pdf(make_sheet(chart), "ja")).split()
    exact = [c["speed_exact_kn"] for row in chart["rows"] for c in row["cells"] if c["status"] == "limit"]
    assert round(exact[0], 2) == 10.59 and round(exact[4], 2) == 18.38
    for speed in exact:
        printed = f"{int(speed * 10) / 10:.1f}"
        assert printed in words, (speed, printed)
    assert "10.6" not in words and "18.4" not in words


def test_japanese_sheet_has_title_headings_advice_and_disclaimer(approved_pdf):
    text = pdftools.text(approved_pdf).replace("\n", "")
    for phrase in (
        "腰椎骨折事故を防ぐための操船資料",
        "表1",
        "表2",
        "座席位置とSS",
        "シートベルト",
        "クッション",
        "後方の座席",
        "見張り",
        "この資料だけに頼って運航してはならない",
        "閉鎖",
        "基準速度",
        "運航中止",
        # why 1 G injures, and whose data the method rests on (issue 13)
        "座席が1 Gを超えて沈むと体が浮き、戻る座面に叩きつけられて腰椎が潰れる。",
        "JCI 2014年の調査研究（大阪府立大学の水槽試験）",
        "海上技術安全研究所（NMRI）・運輸安全委員会（JTSB）",
    ):
        assert phrase in text, phrase


def test_english_sheet_is_fully_translated():
    sheet = make_sheet(name="Misaki Express", registration="JP-123-4567")
    sheet["approval"]["organisation"] = "Japan Craft Inspection Organization"
    text = pdftools.text(render_chart_pdf(sheet, "en"))
    assert "Operating guide to prevent lumbar spine fractures" in text
    assert not CJK.findall(text), sorted(set(CJK.findall(text)))
    flat = " ".join(text.split())
    for phrase in ("Closed", "Service", "Suspend", "seat belt", "never operate by this sheet alone", "lookout",
                   "dropping away faster than 1 G", "JCI's 2014 study with Osaka Prefecture University's tank tests", "NMRI and the JTSB"):
        assert phrase in flat, phrase


YELLOW_LEGENDS = {
    ("close", "ja"): ("黄「閉鎖」：座席列を閉鎖し、旅客を座らせない範囲（最低速度5ノットでも基準を超える）", "閉鎖"),
    ("min_speed", "ja"): ("黄「5ノット以下」：最低速度（5ノット）以下で航行すべき範囲", "5ノット以下"),
    ("close", "en"): ("Yellow “Closed”: close the row, no passenger sits there", "Closed"),
    ("min_speed", "en"): ("Yellow “5 kn or less”: proceed at the minimum speed (5 kn) or less", "5 kn or less"),
}


@pytest.mark.parametrize(("rule", "lang"), list(YELLOW_LEGENDS))
def test_the_yellow_legend_and_cells_say_the_operators_rule(rule, lang):
    """Issue 24 item 9: the legend prints the organisation's one rule in its words, the yellow cells too."""
    text = pdftools.text(render_chart_pdf(make_sheet(yellow_rule=rule), lang))
    flat = "".join(text.split()) if lang == "ja" else " ".join(text.split())
    legend, cell = YELLOW_LEGENDS[(rule, lang)]
    assert ("".join(legend.split()) if lang == "ja" else legend) in flat
    other_rule, _ = YELLOW_LEGENDS[("min_speed" if rule == "close" else "close", lang)]
    assert ("".join(other_rule.split()) if lang == "ja" else other_rule) not in flat
    assert flat.count(cell) > legend.count(cell)  # in the yellow cells too
    if lang == "ja":  # the legend line is Japanese only
        (line,) = [ln for ln in text.splitlines() if ln.startswith("黄「")]
        assert not re.search(r"[A-Za-z]", line), line


def test_table_2_prints_the_limit_wave_heights_per_speed(approved_pdf):
    layout = pdftools.text(approved_pdf, layout=True)
    wave = exship1_chart()["limit_wave"]
    for speed, heights in zip(wave["speeds_kn"], wave["limit_hs_m"]):
        row = r"\s+".join([f"{speed:g}ノット"] + [re.escape(f"{h:.1f}") for h in heights])
        assert re.search(row, layout), row
    assert re.search(r"ss8\s+ss7\s+ss6\s+ss5", layout)


def _header_text(pdf: bytes) -> str:
    """The header's left part (title, vessel, particulars), beside the approval box, in reading order."""
    words = pdftools.words(pdf)
    box = next(w for w in words if w.text in ("承認", "Approval", "未承認（DRAFT）", "DRAFT"))
    table1 = next(w for w in words if w.text in ("表1", "Table") and w.y_min > box.y_min)
    return " ".join(pdftools.text(pdf, layout=True, crop=(0, 0, box.x_min - 8, table1.y_min - 2)).split())


def test_header_has_particulars_criterion_mode_engine_and_digest(approved_sheet, approved_pdf):
    # pdftotext drops the narrow spaces between a label and its value: compare without spaces.
    text = "".join(_header_text(approved_pdf).split())
    for phrase in ("腰椎骨折事故を防ぐための操船資料", "高速艇 みさき", "登録番号: JP-123-4567",
                   "Lpp 20 m", "B 4 m", "Lpp/B 5.00", "β 12.5°", "基準速度 34.5ノット", "最低速度 5ノット",
                   "下向き加速度", "JCI 2014互換", "safespeed 0.1.0", approved_sheet["chart_digest"][:16]):
        assert "".join(phrase.split()) in text, phrase


@pytest.mark.parametrize(
    "criterion, ja, en",
    [
        (Criterion("upward", 5.0), "上向き加速度（1/1000最大期待値）が 5 G", "seat upward acceleration (expected 1/1000 maximum) of 5 G"),
        (Criterion("hsc", lcg_ss=4.5), "重心位置（ss 4.5）", "at the LCG (ss 4.5"),
        (Criterion(route_length_km=30), "航路 30 km での最大期待値", "expected maximum over a 30 km route"),
    ],
)
def test_every_criterion_is_named_in_both_languages(criterion, ja, en):
    seats = [SeatRow(ss) for ss in (7.6, 6.0)]
    chart = build_chart(Hull(20.0, 4.0, 12.5), seats, 34.5, criterion=criterion).as_dict()
    for lang, phrase in (("ja", ja), ("en", en)):
        text = "".join(_header_text(render_chart_pdf(make_sheet(chart), lang)).split())
        assert "".join(phrase.split()) in text, (lang, phrase)


# --- page -------------------------------------------------------------------------------------------


def test_a4_landscape_one_page_with_metadata_from_the_data(approved_pdf):
    info = pdftools.info(approved_pdf)
    assert info["Pages"] == "1"
    assert info["Page size"].startswith("841.89 x 595.276 pts (A4)")
    assert info["Title"] == "腰椎骨折事故を防ぐための操船資料 — 高速艇 みさき"
    assert info["Author"] == APPROVAL["organisation"]
    assert info["CreationDate"] == info["ModDate"] == "2026-12-01T00:30:00Z"


@pytest.mark.parametrize("rows", [1, 6, 14, MAX_SEAT_ROWS])
@pytest.mark.parametrize("lang", ["ja", "en"])
def test_exactly_one_page_up_to_the_most_rows_with_the_longest_texts(rows, lang):
    sheet = make_sheet(_flagged_chart(rows), name="長い船名の高速旅客船" * 20, registration="R" * 40)
    sheet["approval"]["organisation"] = "O" * 200
    assert pdftools.info(render_chart_pdf(sheet, lang))["Pages"] == "1"


@pytest.mark.parametrize("bands", [1, MAX_BANDS])
def test_exactly_one_page_up_to_the_most_wave_bands(bands):
    edges = [round(3.0 * (i + 1) / bands, 2) for i in range(bands)]
    ss = [round(9.6 - 8.8 * i / (MAX_SEAT_ROWS - 1), 1) for i in range(MAX_SEAT_ROWS)]
    chart = build_chart(Hull(20.0, 4.0, 12.5), [SeatRow(x) for x in ss], 34.5, bands_m=edges).as_dict()
    pdf = render_chart_pdf(make_sheet(chart, name="長" * 200), "ja")
    assert pdftools.info(pdf)["Pages"] == "1"
    text = pdftools.text(pdf)
    assert all(f"〜{edge:g}" in text for edge in edges)


def test_a_chart_that_cannot_fit_one_page_is_refused_not_split():
    with pytest.raises(ValueError, match="one page"):
        render_chart_pdf(make_sheet(_flagged_chart(60), approved=False), "ja")


def test_cells_are_green_orange_yellow_as_the_chart_says(approved_pdf):
    """Each status label of table 1 is sampled just above the word, inside its cell."""
    chart = exship1_chart()
    words = pdftools.words(approved_pdf)
    ss_header = next(w for w in words if w.text == "ss")
    over_header = next(w for w in words if w.text == "m超")
    table2_title = next(w for w in words if w.text == "表2")
    legend = next(w for w in words if w.text.startswith("緑「基準速度」"))
    cells = [
        w for w in words
        if ss_header.x_max < w.x_min and w.x_max < table2_title.x_min and over_header.y_max < w.y_min < legend.y_min
    ]
    # "suspend" is black and hatched, never the yellow of a closed row (issue 13)
    expected_colour = {"基準速度": "green", "閉鎖": "yellow", "運航中止": "suspend"}
    expected_colour.update({speed: "orange" for speed in _limit_speeds(chart)})
    assert {w.text for w in cells} <= set(expected_colour), {w.text for w in cells} - set(expected_colour)

    statuses = [c["status"] for row in chart["rows"] for c in row["cells"]]
    counts = {colour: sum(1 for w in cells if expected_colour[w.text] == colour) for colour in [*STATUS_COLOURS, "suspend"]}
    assert counts == {
        "green": statuses.count("service"),
        "orange": statuses.count("limit"),
        "yellow": statuses.count("below_min"),
        "suspend": 1,  # the merged "over 2.0 m" cell
    }

    page = pdftools.raster(approved_pdf)
    for word in cells:
        sampled = page.rgb(word.x_mid, word.y_min - 3)
        if expected_colour[word.text] == "suspend":
            assert max(sampled) < 100, (word, sampled)  # dark hatch, far from every band colour
            continue
        wanted = _hex_rgb(STATUS_COLOURS[expected_colour[word.text]])
        assert all(abs(a - b) <= COLOUR_TOLERANCE for a, b in zip(sampled, wanted)), (word, sampled, wanted)


# --- fonts ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("pdf_fixture", ["approved_pdf", "approved_pdf_en", "draft_pdf"])
def test_only_the_bundled_ipaex_font_is_used_embedded_and_subsetted(request, pdf_fixture):
    pdf = request.getfixturevalue(pdf_fixture)
    fonts = pdftools.fonts(pdf)
    assert fonts
    for font in fonts:
        assert re.fullmatch(r"[A-Z]{6}\+SafespeedIPAexGothic(-Bold)?", font["name"]), font
        assert (font["emb"], font["sub"], font["uni"]) == ("yes", "yes", "yes"), font
    assert len(pdf) < 200_000, "the 6 MB font must be subsetted"


def test_a_cold_render_fetches_the_font_from_memory_only(approved_sheet):
    code = (
        "import json, sys\n"
        "from safespeed.reports.render import InMemoryFetcher, render_chart_pdf\n"
        "f = InMemoryFetcher(); render_chart_pdf(json.load(sys.stdin), 'ja', fetcher=f); print(f.requested)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], input=json.dumps(approved_sheet),
                         check=True, capture_output=True, text=True)
    figure = _view(approved_sheet, "ja", 1.0)["figure_uri"]
    assert figure.startswith("data:image/svg+xml;base64,")
    assert out.stdout.strip() == repr([FONT_URL, qr_data_uri(approved_sheet["approval"]["verify_url"]), figure])


# --- reproducibility --------------------------------------------------------------------------------


def test_same_sheet_renders_byte_identical(approved_sheet, approved_pdf, draft_pdf):
    assert render_chart_pdf(approved_sheet, "ja") == approved_pdf
    assert render_chart_pdf(make_sheet(approved=False), "ja") == draft_pdf
    assert approved_pdf != draft_pdf


def test_byte_identical_across_processes(approved_sheet, approved_pdf):
    """A fresh interpreter (cold font cache, another hash seed) given the sheet as JSON (it is plain
    data) writes the same bytes."""
    code = (
        "import json, sys\n"
        "from safespeed.reports.render import render_chart_pdf\n"
        "sys.stdout.buffer.write(render_chart_pdf(json.load(sys.stdin), 'ja'))\n"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", code], input=json.dumps(approved_sheet).encode(),
                         check=True, capture_output=True, env=env)
    assert out.stdout == approved_pdf


def test_the_generation_time_comes_from_the_sheet():
    later = make_sheet(generated_at="2027-01-02T03:04:05Z")
    pdf = render_chart_pdf(later, "en")
    assert pdftools.info(pdf)["CreationDate"] == "2027-01-02T03:04:05Z"
    assert "Generated: 2027-01-02 12:04 JST" in pdftools.text(pdf)


# --- approval ---------------------------------------------------------------------------------------


def test_draft_has_watermark_and_no_approval(draft_pdf):
    text = pdftools.text(draft_pdf)
    assert "DRAFT" in text and "未承認" in text
    assert APPROVAL["number"] not in text
    assert pdftools.info(draft_pdf)["Author"] == "safespeed"


def test_approved_sheet_has_no_draft_mark_and_a_qr_of_the_verify_url(approved_sheet, approved_pdf, draft_pdf):
    assert "DRAFT" not in pdftools.text(approved_pdf)
    assert f'src="{qr_data_uri(APPROVAL["verify_url"])}"' in render_chart_html(approved_sheet, "ja")
    assert 'class="qr"' not in render_chart_html(make_sheet(approved=False), "ja")
    # One image, the QR: a module per pixel, drawn without smoothing so that it scans.
    (qr,) = [image for image in pdftools.images(approved_pdf) if image["type"] == "image"]
    assert qr["width"] == qr["height"] and qr["interp"] == "no"
    assert pdftools.images(draft_pdf) == []


# --- envelope flags ---------------------------------------------------------------------------------


@pytest.mark.parametrize("lang", ["ja", "en"])
def test_envelope_flags_are_footnoted_with_the_engines_wording(lang):
    chart = _flagged_chart()
    assert {"lpp_m", "lpp_over_b", "deadrise_deg", "speed_kn", "froude_extrapolated"} <= set(chart["flags"])
    pdf = render_chart_pdf(make_sheet(chart), lang)
    lines = [" ".join(line.split()) for line in pdftools.text(pdf, layout=True).splitlines()]
    # A long note may wrap onto a second line: compare in reading order, white space removed.
    flowing = "".join(pdftools.text(pdf).split())
    # The sheet does not print seat impact, so the impact model's own flag is no note of it.
    printed = [c for c in LIMITS if c in chart["flags"] and c != "impact_model_range"]
    for number, code in enumerate(printed, start=1):
        assert "".join(f"*{number} {getattr(LIMITS[code], lang)}".split()) in flowing, code
    assert "".join(getattr(LIMITS["impact_model_range"], lang).split()) not in flowing
    # Hull flags mark the particular, not every cell; the speed flags mark the service-speed cells.
    assert "Lpp30m*1" in "".join(_header_text(pdf).split())
    service = "基準速度" if lang == "ja" else "Service"
    assert sum(line.count(f"{service} *4 *5") for line in lines) == sum(
        1 for row in chart["rows"] for c in row["cells"] if c["status"] == "service"
    )


def test_a_chart_inside_the_envelope_has_no_notes(approved_pdf):
    text = pdftools.text(approved_pdf)
    assert "*1" not in text and "手法の適用範囲外" not in text


# --- hostile text -----------------------------------------------------------------------------------

HOSTILE_NAME = "<script>alert(1)</script> url(file:///etc/passwd)"
HOSTILE_REGISTRATION = '"><img src="file:///etc/passwd">'


@pytest.mark.parametrize("lang", ["ja", "en"])
def test_hostile_text_is_printed_literally_and_fetches_nothing(lang):
    sheet = make_sheet(name=HOSTILE_NAME, registration=HOSTILE_REGISTRATION)
    fetcher = InMemoryFetcher()
    text = "".join(_header_text(render_chart_pdf(sheet, lang, fetcher=fetcher)).split())
    assert "".join(HOSTILE_NAME.split()) in text
    assert "".join(HOSTILE_REGISTRATION.split()) in text
    figure = _view(sheet, lang, 1.0)["figure_uri"]
    assert set(fetcher.requested) <= {FONT_URL, qr_data_uri(APPROVAL["verify_url"]), figure}

    html = render_chart_html(sheet, lang)
    assert "<script>" not in html and '<img src="file:' not in html
    assert html.count("<img") == 1  # the QR code
    assert "&lt;script&gt;alert(1)&lt;/script&gt; url(file:///etc/passwd)" in html


@pytest.mark.parametrize(
    "url", ["file:///etc/passwd", "FILE:///etc/passwd", "http://example.com/x.png", "https://example.com/f.ttf",
            "ftp://example.com/x", "safespeed-asset:fonts/../../settings.py", "/etc/passwd"],
)
def test_the_fetcher_refuses_files_and_the_network(url):
    with pytest.raises(RefusedURL):
        InMemoryFetcher().fetch(url)


def test_the_fetcher_serves_the_bundled_font_and_data_uris():
    fetcher = InMemoryFetcher()
    assert fetcher.fetch(FONT_URL).read(4) == b"\x00\x01\x00\x00"
    assert fetcher.fetch("data:text/plain;base64,b2s=").read() == b"ok"


def test_a_refused_url_stops_the_render():
    html = '<p>x</p><img src="file:///etc/passwd">'
    with pytest.raises(RefusedURL):
        HTML(string=html, url_fetcher=InMemoryFetcher()).write_pdf()


# --- HTML view --------------------------------------------------------------------------------------


def test_html_view_is_the_same_sheet_without_the_embedded_font(approved_sheet):
    html = render_chart_html(approved_sheet, "en")
    assert "@font-face" not in html and "safespeed-asset" not in html
    assert '<html lang="en">' in html
    for speed in _limit_speeds(approved_sheet["chart"]):
        assert f">{speed}<" in html
    assert "Operating guide to prevent lumbar spine fractures" in html


def test_unknown_language_is_refused(approved_sheet):
    with pytest.raises(ValueError, match="lang"):
        render_chart_html(approved_sheet, "fr")


def test_times_print_in_the_organisations_zone_with_the_zone_named():
    """Issue 13 item 6: an evening approval in Japan (16:00 UTC = 01:00 JST next day) is dated that
    Japanese day, and the sheet's time says JST; another zone is honoured."""
    from safespeed.reports.render import _view

    approval = {**make_sheet()["approval"]}
    from safespeed.reports.render import sheet_from_chart

    def sheet(tz: str):
        return sheet_from_chart(exship1_chart(), name="x", generated_at="2026-12-01T16:00:00Z",
                                approval={**approval, "date": "2026-12-01T16:00:00Z"}, time_zone=tz)

    tokyo = sheet("Asia/Tokyo")
    assert tokyo["approval"]["date"] == "2026-12-02"
    assert _view(tokyo, "ja", 1.0)["generated"] == "2026-12-02 01:00 JST"
    utc = sheet("UTC")
    assert utc["approval"]["date"] == "2026-12-01" and _view(utc, "en", 1.0)["generated"] == "2026-12-01 16:00 UTC"


def test_the_figure_labels_draw_into_the_page_not_a_form_each(approved_pdf, draft_pdf):
    """A text-anchored SVG label costs WeasyPrint a form XObject (a stream of its own) each: the
    figure's 20-odd labels once made 27 of them. The two left are the page's own."""
    for pdf in (approved_pdf, draft_pdf):
        assert pdf.count(b"/Subtype /Form") <= 2


def test_the_pdf_draws_the_figure_as_an_svg_image_exactly_as_the_inline_svg():
    """The PDF's template has the figure as an SVG data: URI image (cheaper for WeasyPrint: no HTML
    tokenising or cascading of its elements); the page must come out the same as with the inline
    <svg> the browser view keeps (a flagged chart: its notes follow the figure)."""
    from safespeed.reports import render

    approved_sheet = make_sheet(_flagged_chart())
    html = render._html(approved_sheet, "ja", 1.0, for_pdf=True)
    (img,) = re.findall(r'<img src="data:image/svg\+xml;base64,[^"]+" alt="[^"]*">', html)
    assert "<svg" not in html and '<svg class="hull-plan"' in render_chart_html(approved_sheet, "ja")
    inline = html.replace(img, str(_view(approved_sheet, "ja", 1.0)["figure"]))

    def pdf(page: str) -> bytes:
        fetcher = InMemoryFetcher()
        with render._render_lock:
            document = HTML(string=page, url_fetcher=fetcher).render(
                stylesheets=[render.shared_stylesheet("chart.css", fetcher)], font_config=render._shared_font_config()
            )
            return render.write_pdf(document, approved_sheet["chart_digest"])

    as_image, as_inline = pdf(html), pdf(inline)
    assert as_image == render_chart_pdf(approved_sheet, "ja")
    assert pdftools.raster(as_image, dpi=150).pixels == pdftools.raster(as_inline, dpi=150).pixels
    assert pdftools.text(as_image) == pdftools.text(as_inline)


def test_no_white_space_between_the_tables_parts():
    """White space between table rows and cells prints nothing, but WeasyPrint makes (and then drops)
    a box of each piece: the template leaves none (~130 fewer boxes per 12-row chart)."""
    from safespeed.reports.render import _html

    html = _html(make_sheet(_flagged_chart(12)), "ja", 1.0, for_pdf=True)
    tables = re.findall(r"<table.*?</table>", html, re.S)
    assert len(tables) == 2
    for table in tables:
        assert not re.search(r">\s+<", table), re.search(r".{40}>\s+<.{40}", table, re.S)
