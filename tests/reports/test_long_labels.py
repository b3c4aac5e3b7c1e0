"""The longest labels the API accepts (40 characters, wide Japanese ones included) on the most seat
rows (24) and wave bands (8) print on ONE page: chart.pdf, briefing.pdf and estimate/chart.pdf are
200, never a 500. A label too long for its cell is set smaller, then shortened with "…"."""

from __future__ import annotations

import pytest

from safespeed.method import Hull, SeatRow, build_chart
from safespeed.reports.render import MAX_BANDS, MAX_SEAT_ROWS, render_chart_pdf

from . import pdftools
from .conftest import make_sheet

sqlite_only = pytest.mark.parametrize("database", ["sqlite"], indirect=True)
LABEL_MAX = 40  # vessels/schemas.py Label
LABELS = {
    "wide": lambda i: ("客室前方右舷窓側" * 5)[: LABEL_MAX - 2] + f"{i:02d}",
    "latin": lambda i: f"{i:02d}" + "W" * (LABEL_MAX - 2),
    "fullwidth": lambda i: "Ｗ" * (LABEL_MAX - 2) + f"{i:02d}",
}
SS = [round(9.6 - 8.8 * i / (MAX_SEAT_ROWS - 1), 1) for i in range(MAX_SEAT_ROWS)]
BANDS = [round(3.0 * (i + 1) / MAX_BANDS, 2) for i in range(MAX_BANDS)]


def _rows_body(kind: str) -> list[dict]:
    return [{"label": LABELS[kind](i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate(SS)]


def test_labels_are_kept_whole_when_they_fit_and_shortened_only_when_they_cannot():
    from safespeed.reports.render import fit_label

    assert fit_label("row 1", 16.0, 3.0, 6.5) == {"text": "row 1", "pt": 6.5, "max_mm": 2.52}
    fitted = fit_label("客" * 40, 16.0, 3.0, 6.5)
    assert fitted["pt"] == 5.5 and fitted["text"].endswith("…") and 4 < len(fitted["text"]) < 40
    # Room for two lines: wrapped rather than cut.
    assert fit_label("客" * 12, 16.0, 6.0, 6.5)["text"] == "客" * 12


@pytest.mark.parametrize("kind", sorted(LABELS))
@pytest.mark.parametrize("lang", ["ja", "en"])
def test_the_renderer_fits_the_longest_labels_on_the_most_rows_and_bands(kind, lang):
    chart = build_chart(Hull(20.0, 4.0, 12.5), [SeatRow(ss, LABELS[kind](i + 1)) for i, ss in enumerate(SS)], 34.5,
                        bands_m=BANDS).as_dict()
    pdf = render_chart_pdf(make_sheet(chart, name="長い船名の高速旅客船" * 20), lang)
    assert pdftools.info(pdf)["Pages"] == "1"
    text = pdftools.text(pdf).replace("\n", "")
    for i in range(1, MAX_SEAT_ROWS + 1):
        assert LABELS[kind](i)[:4] in text  # every row still shows the start of its own label
    assert "…" in text


@sqlite_only
@pytest.mark.parametrize("kind", ["wide", "latin"])
def test_every_sheet_route_prints_the_longest_labels_on_one_page(factory, kind):
    operator = factory.operator()
    vessel = factory.vessel(operator, name="長" * 200, seat_rows=_rows_body(kind))
    base = f"/api/v1/vessels/{vessel['id']}"
    responses = {
        "chart.pdf": operator.get(f"{base}/chart.pdf", params={"lang": "ja"}),
        "briefing.pdf": operator.get(f"{base}/briefing.pdf", params={"hs": 1.0, "lang": "en"}),
        "estimate/chart.pdf": operator.post("/api/v1/estimate/chart.pdf", json={
            "name": "長" * 200, "lang": "ja", "generated_at": "2026-12-01T00:00:00Z",
            "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0},
            "seat_rows": _rows_body(kind),
            "options": {"bands_m": BANDS}}),
    }
    for name, response in responses.items():
        assert response.status_code == 200, (name, response.text[:300])
        assert response.headers["content-type"] == "application/pdf"
        assert pdftools.info(response.content)["Pages"] == "1", name


# Seat rows from the bow to far aft: at H1/3 1.0 m the rows to close are not one run from the bow (the
# aftmost rows close again), so the verdict once listed 20 labels in full and pushed the sheet onto a
# second page (the second attacker pass of issue 14: a 500 on briefing.pdf).
SS_TO_STERN = [round(9.5 - 0.35 * i, 2) for i in range(MAX_SEAT_ROWS)]


@sqlite_only
@pytest.mark.parametrize("kind", ["wide", "latin"])
def test_a_briefing_closing_rows_that_are_not_one_run_fits_one_page(factory, kind):
    operator = factory.operator()
    rows = [{"label": LABELS[kind](i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}} for i, ss in enumerate(SS_TO_STERN)]
    vessel = factory.vessel(operator, name="長" * 200, seat_rows=rows)
    base = f"/api/v1/vessels/{vessel['id']}"
    brief = operator.get(f"{base}/briefing", params={"hs": 1.0}).json()
    closed = [r["close_at_crossing"] for r in brief["rows"]]
    assert brief["verdict"] == "close_rows" and sum(closed) > 12 and closed != sorted(closed, reverse=True)
    # Named by number, in runs, in both languages: short enough for the verdict box.
    assert "1列目 〜 " in brief["messages"]["ja"]["verdict"] and len(brief["messages"]["ja"]["verdict"]) < 120
    assert "Row 1–" in brief["messages"]["en"]["verdict"]
    for lang in ("ja", "en"):
        response = operator.get(f"{base}/briefing.pdf", params={"hs": 1.0, "lang": lang})
        assert response.status_code == 200, (lang, response.text[:300])
        assert pdftools.info(response.content)["Pages"] == "1", lang
