"""PDF benchmark for `make bench` (scripts/bench.py imports `run`): the warm render of an approved
one-page bridge chart and of a morning briefing, 12 seat rows, Japanese. Run alone it prints the same lines."""

from __future__ import annotations

from bench import HULL, SEATS_12, timed

from safespeed.method import build_chart
from safespeed.method.briefing import build_briefing
from safespeed.reports.briefing import render_briefing_pdf, sheet_from_briefing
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
    brief = build_briefing(HULL, SEATS_12, 34.5, 1.0, crossing_speed_kn=20.0, route_length_km=30.0).as_dict()
    brief.update(vessel={"name": "高速艇 みさき", "registration_number": "JP-123-4567", "revision": 1},
                 service_speed_kn=34.5, min_speed_kn=5.0, route={"name": "本渡—三角", "length_km": 30.0})
    briefing = sheet_from_briefing(brief, issued_at="2026-12-13T05:00:00Z")
    return [
        ("bridge chart PDF, warm render, 12 rows, ja", timed(lambda: render_chart_pdf(sheet, "ja"), 5, 2), "≤ 0.5 s"),
        ("briefing PDF, warm render, 12 rows, ja", timed(lambda: render_briefing_pdf(briefing, "ja"), 5, 2), "≤ 0.5 s"),
    ]


if __name__ == "__main__":
    for name, seconds, target in run():
        print(f"{name}  {seconds * 1000:.1f} ms  {target}")
