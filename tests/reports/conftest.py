"""Sheets for the PDF tests: the first published vessel (JCI 2014 Table 5-5-1, exship1) in
compatibility mode, approved and as a draft, rendered once per session."""

from __future__ import annotations

import pytest

from safespeed.method import Hull, SeatRow, build_chart

EXSHIP1_SEAT_SS = (7.6, 7.2, 6.8, 6.4, 6.0, 5.6)
APPROVAL = {
    "number": "JCI-2026-0042",
    "date": "2026-12-01",
    "organisation": "日本小型船舶検査機構",
    "verify_url": "https://safespeed.example.jp/verify/JCI-2026-0042",
}


def exship1_chart() -> dict:
    seats = [SeatRow(ss, str(i)) for i, ss in enumerate(EXSHIP1_SEAT_SS, start=1)]
    return build_chart(Hull(20.0, 4.0, 12.5), seats, 34.5, mode="jci2014").as_dict()


def make_sheet(chart: dict | None = None, *, approved: bool = True, name: str = "高速艇 みさき", **kwargs) -> dict:
    from safespeed.reports.render import sheet_from_chart

    return sheet_from_chart(
        chart or exship1_chart(),
        name=name,
        registration=kwargs.pop("registration", "JP-123-4567"),
        generated_at=kwargs.pop("generated_at", "2026-12-01T09:30:00+09:00"),
        approval=APPROVAL if approved else None,
        **kwargs,
    )


@pytest.fixture(scope="session")
def approved_sheet() -> dict:
    return make_sheet()


@pytest.fixture(scope="session")
def approved_pdf(approved_sheet) -> bytes:
    from safespeed.reports.render import render_chart_pdf

    return render_chart_pdf(approved_sheet, "ja")


@pytest.fixture(scope="session")
def approved_pdf_en(approved_sheet) -> bytes:
    from safespeed.reports.render import render_chart_pdf

    return render_chart_pdf(approved_sheet, "en")


@pytest.fixture(scope="session")
def draft_pdf() -> bytes:
    from safespeed.reports.render import render_chart_pdf

    return render_chart_pdf(make_sheet(approved=False), "ja")
