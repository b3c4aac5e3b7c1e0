"""The one-page departures sheet for the morning meeting (issue 16): departures × seat rows in the
bridge chart's colours, with the forecast's source, issue time and age. Built from the planner's own
answer (GET …/departures), so it prints the API's numbers; the same rules as the other sheets (render.py):
Jinja autoescape, primitives only, the in-memory fetcher, the bundled font, the same bytes for the same
sheet (the only times printed come from the sheet: the forecast's issue and the planning start)."""

from __future__ import annotations

import datetime as dt
from collections.abc import Mapping
from typing import Any, Final
from zoneinfo import ZoneInfo

from weasyprint import HTML

from .. import __version__
from .render import (
    STATUS_COLOURS,
    InMemoryFetcher,
    _environment,
    _num,
    _render_lock,
    _shared_font_config,
    chart_digest,
    shared_stylesheet,
    write_pdf,
)
from .texts import LANGS

MAX_DEPARTURES = 48
MAX_SEAT_ROWS = 12
"""What one A4 page holds legibly: two days of hourly departures, twelve seat rows."""
SUSPEND_COLOUR = "#9e9e9e"
CELL_COLOURS: Final[dict[str, str]] = {
    "service": STATUS_COLOURS["green"],
    "limit": STATUS_COLOURS["orange"],
    "below_min": STATUS_COLOURS["yellow"],
    "suspend": SUSPEND_COLOUR,
    "no_basis": "#ffffff",
}

DEPARTURES_TEXT: Final[dict[str, dict[str, str]]] = {
    "ja": {
        "title": "出航判断表",
        "subtitle": "波浪予報による運航前ブリーフィング",
        "route": "航路",
        "forecast": "波浪予報",
        "source": "出典",
        "issued": "発表",
        "age": "経過",
        "age_value": "{h} 時間（計画開始時点）",
        "valid": "予報期間",
        "from": "計画開始",
        "departure": "出航",
        "hs": "有義波高",
        "t1": "平均周期",
        "heading": "波向",
        "verdict": "判断",
        "row": "座席列 {n}",
        "tz": "時刻は {tz}",
        "head": "向波",
        "beam": "横波",
        "following": "追波",
        "no_heading": "—",
        "sail": "通常運航",
        "close_rows": "座席制限",
        "suspend": "運航中止",
        "no_basis": "推定不能",
        "cell_service": "常用",
        "cell_suspend": "中止",
        "cell_no_basis": "—",
        "legend_service": "常用速力で可",
        "legend_limit": "数字の速力（ノット）以下に減速",
        "legend_below_min": "最低速力未満：使用禁止",
        "legend_below_min_min_speed": "最低速力未満：最低速力以下で航行",
        "legend_suspend": "運航中止",
        "legend_no_basis": "推定の根拠なし（予報値が手法の範囲外）",
        "t1_from": "平均周期の求め方",
        "note_sea": "航行中に出会う予報の海象をすべて評価し、座席列ごとに最も厳しいものを採る（減速時はその航行時間で再評価）。表の波高・周期は最も厳しい海象。",
        "note_model": "速力は向波・一定速力・回避操船なし（最も厳しい条件）。承認済み操船資料を上限とする。",
        "uncovered": "予報期間外の出航 {n} 便：判断なし",
        "bounding": "上限とする資料",
        "approved": "承認番号 {n}",
        "default": "未承認（既定の資料）",
    },
    "en": {
        "title": "Departure planner",
        "subtitle": "briefing from the wave forecast",
        "route": "Route",
        "forecast": "Wave forecast",
        "source": "Source",
        "issued": "Issued",
        "age": "Age",
        "age_value": "{h} h (at planning start)",
        "valid": "Valid",
        "from": "Planning from",
        "departure": "Departure",
        "hs": "H1/3",
        "t1": "T1",
        "heading": "Waves",
        "verdict": "Verdict",
        "row": "Row {n}",
        "tz": "Times in {tz}",
        "head": "head",
        "beam": "beam",
        "following": "following",
        "no_heading": "—",
        "sail": "sail",
        "close_rows": "close rows",
        "suspend": "SUSPEND",
        "no_basis": "no basis",
        "cell_service": "svc",
        "cell_suspend": "stop",
        "cell_no_basis": "—",
        "legend_service": "service speed fine",
        "legend_limit": "slow to the number (kn)",
        "legend_below_min": "below minimum speed: close",
        "legend_below_min_min_speed": "below minimum speed: at the minimum speed or less",
        "legend_suspend": "suspend",
        "legend_no_basis": "no basis (forecast outside the method)",
        "t1_from": "T1 from",
        "note_sea": "Every forecast sea met on the passage is briefed and each row takes the most restrictive (re-sought over the longer passage when slowing); the sea shown is the most severe.",
        "note_model": "Speeds assume head seas, constant speed, no avoiding action (the severest case); the approved chart is the ceiling.",
        "uncovered": "{n} departure(s) beyond the forecast: no verdict",
        "bounding": "Bounded by",
        "approved": "approval {n}",
        "default": "not approved (default chart)",
    },
}


def sheet_from_departures(plan: Mapping[str, Any]) -> dict[str, Any]:
    """The renderer's input: primitives from the departures answer."""
    forecast = plan["forecast"]
    first_chart = next((d.get("bounding_chart") for d in plan["departures"] if d.get("bounding_chart")), None)
    # Every departure is briefed under the operator's one yellow rule.
    yellow_rule = next((d["yellow_rule"] for d in plan["departures"] if d.get("yellow_rule")), "close")
    sheet = {
        "vessel": {
            "name": str(plan["vessel"]["name"]),
            "registration": plan["vessel"].get("registration_number"),
            "revision": plan["vessel"].get("revision"),
        },
        "route": {
            "name": str(plan["route"]["name"]),
            "length_km": float(plan["route"]["length_km"]),
            "timezone": str(plan["route"].get("timezone") or "Asia/Tokyo"),
        },
        "forecast": {
            "format": str(forecast["format"]),
            "source": str(forecast["source"]),
            "issued_at": str(forecast["issued_at"]),
            "valid_from": str(forecast["valid_from"]),
            "valid_until": str(forecast["valid_until"]),
        },
        "from": str(plan["from"]),
        "labels": [str(r["label"]) for r in (plan["departures"][0]["rows"] if plan["departures"] else [])],
        "bounding": None if first_chart is None else {"approval_number": first_chart.get("approval_number")},
        "departures": [
            {
                "at": str(d["departure_at"]),
                "hs_m": float(d["sea"]["hs_m"]),
                "t1_s": float(d["sea"]["t1_s"]),
                "t1_from": {
                    "field": str(d["sea"]["t1_from"]["field"]),
                    **{lang: str(d["sea"]["t1_from"]["text"][lang]) for lang in LANGS},
                },
                "heading": d["sea"]["heading"],
                "verdict": str(d.get("verdict", "no_basis")),
                "cells": [
                    {
                        "status": str(r["status"]),
                        "speed_kn": None if r["max_speed_kn"] is None else float(r["max_speed_kn"]),
                    }
                    for r in d["rows"]
                ],
            }
            for d in plan["departures"]
        ],
        "uncovered": len(plan["uncovered_departures"]),
        "yellow_rule": str(yellow_rule),
    }
    sheet["digest"] = chart_digest(sheet)
    return sheet


def _local(moment: str, zone: ZoneInfo) -> dt.datetime:
    return dt.datetime.fromisoformat(moment).astimezone(zone)


def _view(sheet: Mapping[str, Any], lang: str) -> dict[str, Any]:
    if lang not in LANGS:
        raise ValueError(f"lang must be one of {', '.join(LANGS)}, got {lang!r}")
    d = DEPARTURES_TEXT[lang]
    zone = ZoneInfo(sheet["route"]["timezone"])
    fc = sheet["forecast"]
    start = _local(sheet["from"], zone)
    issued = _local(fc["issued_at"], zone)
    age_h = (start - issued).total_seconds() / 3600
    fmt = "%m-%d %H:%M"
    # How each departure's T1 came from the forecast's period, listed once and numbered when several.
    sources = list(dict.fromkeys((dep["t1_from"][lang], dep["t1_from"]["field"]) for dep in sheet["departures"]))
    rows = []
    for dep in sheet["departures"]:
        cells = []
        for cell in dep["cells"]:
            status = cell["status"]
            text = {"service": d["cell_service"], "suspend": d["cell_suspend"]}.get(
                status, "—" if cell["speed_kn"] is None else _num(cell["speed_kn"], 1)
            )
            cells.append({"status": status, "text": text})
        if dep["verdict"] == "no_basis":
            cells = [{"status": "no_basis", "text": d["cell_no_basis"]} for _ in sheet["labels"]]
        rows.append(
            {
                "at": _local(dep["at"], zone).strftime(fmt),
                "hs": _num(dep["hs_m"], 2),
                "t1": _num(dep["t1_s"], 1)
                + (
                    f" ({sources.index((dep['t1_from'][lang], dep['t1_from']['field'])) + 1})"
                    if len(sources) > 1
                    else ""
                ),
                "heading": d.get(dep["heading"] or "", d["no_heading"]),
                "verdict": dep["verdict"],
                "verdict_text": d[dep["verdict"]],
                "cells": cells,
            }
        )
    bounding = sheet["bounding"]
    count = max(len(rows), 1)
    return {
        "d": d,
        "lang": lang,
        "colours": CELL_COLOURS,
        "row_mm": round(min(6.0, 200.0 / count), 2),
        "cell_pt": round(max(6.0, min(9.0, 200.0 / count * 1.3)), 1),
        "vessel": sheet["vessel"],
        "route": sheet["route"],
        "facts": [
            {"label": d["route"], "value": f"{sheet['route']['name']} ({_num(sheet['route']['length_km'])} km)"},
            {"label": d["source"], "value": f"{fc['source']} ({fc['format']})"},
            {"label": d["issued"], "value": issued.strftime("%Y-%m-%d %H:%M")},
            {"label": d["age"], "value": d["age_value"].format(h=_num(age_h, 1))},
            {
                "label": d["valid"],
                "value": f"{_local(fc['valid_from'], zone).strftime(fmt)} – {_local(fc['valid_until'], zone).strftime(fmt)}",
            },
            {"label": d["from"], "value": start.strftime("%Y-%m-%d %H:%M")},
            {
                "label": d["t1_from"],
                "value": "; ".join(
                    (f"({n}) " if len(sources) > 1 else "") + f"{text} — {field}"
                    for n, (text, field) in enumerate(sources, start=1)
                ),
            },
            {
                "label": d["bounding"],
                "value": d["default"]
                if not bounding or not bounding["approval_number"]
                else d["approved"].format(n=bounding["approval_number"]),
            },
        ],
        "tz": d["tz"].format(tz=sheet["route"]["timezone"]),
        "labels": [
            d["row"].format(n=i) if label in ("", str(i)) else label for i, label in enumerate(sheet["labels"], start=1)
        ],
        "rows": rows,
        "uncovered": d["uncovered"].format(n=sheet["uncovered"]) if sheet["uncovered"] else None,
        "legend": [
            (s, d[f"legend_{s}" + ("_min_speed" if s == "below_min" and sheet["yellow_rule"] == "min_speed" else "")])
            for s in ("service", "limit", "below_min", "suspend", "no_basis")
        ],
        "meta": {
            "title": f"{d['title']} — {sheet['vessel']['name']}",
            "generator": f"safespeed {__version__}",
            "date": sheet["from"],
            "digest": sheet["digest"],
        },
    }


def render_departures_html(sheet: Mapping[str, Any], lang: str = "ja") -> str:
    return _environment().get_template("departures.html").render(for_pdf=False, **_view(sheet, lang))


def render_departures_pdf(
    sheet: Mapping[str, Any], lang: str = "ja", *, fetcher: InMemoryFetcher | None = None
) -> bytes:
    """One A4 landscape page, byte-identical for the same sheet and lang."""
    if len(sheet["departures"]) > MAX_DEPARTURES or len(sheet["labels"]) > MAX_SEAT_ROWS:
        raise ValueError(f"the sheet holds at most {MAX_DEPARTURES} departures and {MAX_SEAT_ROWS} seat rows")
    fetcher = fetcher or InMemoryFetcher()
    with _render_lock:
        html = _environment().get_template("departures.html").render(for_pdf=True, **_view(sheet, lang))
        document = HTML(string=html, url_fetcher=fetcher).render(
            stylesheets=[shared_stylesheet("departures.css", fetcher)], font_config=_shared_font_config()
        )
        if len(document.pages) != 1:
            raise ValueError("the departures sheet does not fit on one page")
        return write_pdf(document, sheet["digest"])
