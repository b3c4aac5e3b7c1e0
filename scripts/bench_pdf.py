"""PDF benchmark for `make bench` (scripts/bench.py imports `run`): the warm render of an approved
one-page bridge chart, 12 seat rows, Japanese. Run alone it prints the same line."""

from __future__ import annotations

from bench import HULL, SEATS_12, timed

from safespeed.method import build_chart
from safespeed.reports.render import render_chart_pdf, sheet_from_chart

APPROVAL = {
    "number": "JCI-2026-0001",
    "date": "2026-12-01",
    "organisation": "日本小型船舶検査機構",
    "verify_url": "https://safespeed.example.jp/verify/JCI-2026-0001",
}


def run() -> list[tuple[str, float, str]]:
    chart = build_chart(HULL, SEATS_12, 34.5).as_dict()
    sheet = sheet_from_chart(chart, name="高速艇 みさき", registration="JP-123-4567",
                             generated_at="2026-12-01T09:30:00+09:00", approval=APPROVAL)
    return [("bridge chart PDF, warm render, 12 rows, ja", timed(lambda: render_chart_pdf(sheet, "ja"), 5, 2), "≤ 0.5 s")]


if __name__ == "__main__":
    for name, seconds, target in run():
        print(f"{name}  {seconds * 1000:.1f} ms  {target}")
