"""The A4 morning-briefing sheet (issue 6) as PDF and as HTML, from a sheet of primitives.

The sheet is the briefing API's own answer (GET /vessels/{id}/briefing) plus the registration and the
forecast's issue time, so the PDF prints exactly the numbers the API gives. It reuses the bridge chart's
machinery (render.py): the Jinja environment with autoescape, the in-memory fetcher, the bundled font
and the render lock. The same sheet gives the same bytes: the only time printed is the issue time
from the sheet, and the PDF identifier is the sheet's digest.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable, Mapping
from typing import Any

from weasyprint import HTML

from .. import __version__
from ..method.constants import TIED_SEA_T1_PER_SQRT_H
from ..vessels.engine import BRIEFING_FLAG_FIELDS, warnings_for
from .render import (
    DEFAULT_TIME_ZONE,
    LABEL_LINE_HEIGHT,
    PT_MM,
    InMemoryFetcher,
    _environment,
    _height,
    _iso_datetime,
    _Notes,
    _num,
    _render_lock,
    _shared_font_config,
    chart_digest,
    fit_label,
    local_time,
    shared_stylesheet,
    vessel_name_pt,
    write_pdf,
)
from .texts import BRIEFING_TEXT, LANGS, TEXT

# A 200-character route name, or a verdict naming 24 rows of 40 characters, would push the tables off
# the page: each is printed in at most two lines (the verdict three), shortened with "…" beyond.
ROUTE_NAME_MM = (72.0, 2)
VERDICT_MM = (180.0, 3)
VERDICT_PT = {False: 10.0, True: 13.0}
"""The verdict's type size (briefing.css), and for a suspension."""
VALUE_PT = 10.5
# The other options beside the headline: one line at most, shortened with "…" beyond (the table below
# lists them all).
ALTERNATIVES_MM = (180.0, 1)
ALTERNATIVES_PT = 8.5


def _shortened(text: str, box: tuple[float, int], pt: float = VALUE_PT) -> str:
    """`text` as it fits `box` (width in mm, lines) at `pt`, shortened with "…" where it does not."""
    width_mm, lines = box
    return str(fit_label(text, width_mm, lines * pt * PT_MM * LABEL_LINE_HEIGHT + 0.01, pt, min_pt=pt)["text"])


CRITERION_G = 1.0
"""The briefing's criterion: build_briefing's default, the seat's downward 1 G."""
# The two tables share this height (the verdict box above them takes the rest); fewer rows get taller
# rows and larger type, up to a maximum.
TABLES_HEIGHT_MM = 128.0
ROW_HEIGHT_MAX_MM = 13.0
SHRINK_STEPS: tuple[float, ...] = (1.0, 0.85, 0.7)
MAX_SEAT_ROWS = 24
"""The most seat rows the one-page briefing is promised to hold (with a 200-character name)."""
# The text widths of the label cells (briefing.css: the tables' widths less their fixed columns and
# the cells' padding); labels are fitted to them (render.fit_label) so that a row keeps its height.
ROW_LABEL_TEXT_MM = 27.5
CLOSED_ROWS_TEXT_MM = 34.0

MODEL_NOTE = "Constant speed straight into head seas with no avoiding action (the severest case)."


def briefing_answer(
    result: Mapping[str, Any],
    *,
    service_speed_kn: float,
    min_speed_kn: float,
    vessel: Mapping[str, Any] | None = None,
    route: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The briefing's answer as the API (GET /vessels/{id}/briefing) and `safespeed briefing --json`
    give it: the engine's briefing (Briefing.as_dict()) with the vessel, speeds, route, warnings, the
    model's assumption and the ja/en messages."""
    answer = {
        **result,
        "vessel": None if vessel is None else dict(vessel),
        "service_speed_kn": service_speed_kn,
        "min_speed_kn": min_speed_kn,
        "route": None if route is None else dict(route),
        "warnings": warnings_for(result["flags"], BRIEFING_FLAG_FIELDS),
        "model_note": MODEL_NOTE,
    }
    answer["recommended_option"] = recommended_option(answer)
    return {**answer, "messages": briefing_messages(answer)}


def recommended_option(briefing: Mapping[str, Any]) -> int | None:
    """The option the briefing leads with (its index in `options`): of the organisation's rule's own
    options (under the close rule, not the other rule's one), the fastest — the crossing speed itself,
    with the rows it closes, when that can be sailed; else the speed nearest to it. None when the
    verdict is suspend."""
    if briefing["verdict"] == "suspend":
        return None
    own = [
        i
        for i, o in enumerate(briefing["options"])
        if not (o["opens_yellow_rows"] and briefing["yellow_rule"] == "close")
    ]
    return max(own, key=lambda i: briefing["options"][i]["speed_kn"]) if own else None


# A verdict naming more closed rows than this (long labels, rows that are not one run from the bow) names
# them by number instead, in runs ("1〜16列目"), so that the verdict box keeps the one-page sheet on one page.
VERDICT_ROWS_MAX_CHARS = 120
# An option's rows are named by their first and last label; longer than this, by number ("1〜6列目").
OPTION_ROWS_MAX_CHARS = 40


def _numbered_runs(numbers: list[int], row_label: str, dash: str) -> list[str]:
    runs: list[list[int]] = []
    for n in numbers:
        if runs and n == runs[-1][-1] + 1:
            runs[-1].append(n)
        else:
            runs.append([n])
    return [
        row_label.format(n=r[0]) if len(r) == 1 else f"{row_label.format(n=r[0])}{dash}{row_label.format(n=r[-1])}"
        for r in runs
    ]


def briefing_messages(briefing: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Per language, the briefing's verdict and the chart(s) bounding it, in the sheet's own words: the
    API answers these, the screen shows them and the PDF prints them."""
    sea, charts = briefing["sea"], briefing["bounding_charts"]
    labels = [r["label"] for r in briefing["rows"]]
    closed = [r["label"] for r in briefing["rows"] if r["close_at_crossing"]]
    # The front rows in a run (the usual case) by their first and last, as the options table names them.
    run = closed == labels[: len(closed)] and len(closed) > 2
    numbers_closed = [n for n, r in enumerate(briefing["rows"], start=1) if r["close_at_crossing"]]
    recommended = recommended_option(briefing)

    def rows_of(names: list[str], lang: str) -> str:
        # Options close the front rows: the first and the last name them all.
        dash, comma = (" 〜 ", "、") if lang == "ja" else ("–", ", ")
        text = names[0] if len(names) == 1 else f"{names[0]}{dash}{names[-1]}"
        if len(text) > OPTION_ROWS_MAX_CHARS and all(n in labels for n in names):
            numbers = [labels.index(n) + 1 for n in names]
            text = comma.join(_numbered_runs(numbers, TEXT[lang]["row_label"], dash))
        return text

    out = {}
    for lang in LANGS:
        b = BRIEFING_TEXT[lang]
        if briefing["verdict"] == "suspend":
            verdict = b[f"verdict_suspend_{briefing['suspend_reason']}"].format(
                h=_num(sea["hs_m"], 2),
                top=_height(min(c["bands_m"][-1] for c in charts)),
                m=_num(briefing["min_speed_kn"]),
            )
        elif recommended is not None and briefing["verdict"] == "close_rows":
            # The answer to "which rows, what speed": the recommended option, in one sentence.
            verdict = _option_sentence(briefing, recommended, lang, rows_of, lead=True)
        elif briefing["verdict"] == "close_rows":
            dash, comma = (" 〜 ", "、") if lang == "ja" else ("–", ", ")
            rows = f"{closed[0]}{dash}{closed[-1]}" if run else comma.join(closed)
            if len(rows) > VERDICT_ROWS_MAX_CHARS:
                rows = comma.join(_numbered_runs(numbers_closed, TEXT[lang]["row_label"], dash))
            verdict = b["verdict_close_rows"].format(v=_num(briefing["crossing_speed_kn"]), rows=rows)
        else:
            verdict = b["verdict_sail"].format(v=_num(briefing["crossing_speed_kn"]))
        alternatives = [
            _option_sentence(briefing, i, lang, rows_of, lead=False)
            for i in range(len(briefing["options"]))
            if i != recommended and not (briefing["verdict"] == "sail" and i == 0)
        ]
        first = charts[0]
        bound = [
            b[f"ceiling_{first['source']}"].format(
                n=first["approval_number"], r=first["revision"], d=(first["digest"] or "")[:16]
            )
        ]
        bound += [b["ceiling_also"].format(n=c["approval_number"], r=c["revision"]) for c in charts[1:]]
        out[lang] = {"verdict": verdict, "alternatives": alternatives, "bounding_chart": bound}
    return out


def _option_sentence(
    briefing: Mapping[str, Any], index: int, lang: str, rows_of: Callable[[list[str], str], str], *, lead: bool
) -> str:
    """An option in words: the headline (lead) or one of the alternatives beside it."""
    b = BRIEFING_TEXT[lang]
    o = briefing["options"][index]
    speed = _num(o["speed_kn"], 1)
    crossing = briefing["crossing_speed_kn"]
    if o["closed_rows"]:
        rows = rows_of(o["closed_rows"], lang)
        text = b["option_close_rows"].format(rows=rows, s=speed)
    else:
        text = b["option_all_open"].format(s=speed)
    if o["opens_yellow_rows"]:
        text += b["option_yellow_open_other" if briefing["yellow_rule"] == "close" else "option_yellow_open"]
    if not lead:
        return text
    if o["speed_kn"] >= crossing:
        if o["closed_rows"]:
            return b["headline_close_at_crossing"].format(rows=rows_of(o["closed_rows"], lang), v=_num(crossing))
        return b["verdict_sail"].format(v=_num(crossing))
    text = text[:1].upper() + text[1:]
    return b["headline_slower"].format(option=text, v=_num(crossing))


def sheet_from_briefing(
    briefing: Mapping[str, Any], *, issued_at: dt.datetime | str, time_zone: str = DEFAULT_TIME_ZONE
) -> dict[str, Any]:
    """The renderer's input. briefing: the briefing API's JSON (vessel, sea, crossing speed, route, rows,
    options, flags, service and minimum speed). issued_at: the forecast's issue time, printed as the
    sheet's time, so the same forecast prints the same sheet."""
    vessel = briefing["vessel"]
    registration = vessel.get("registration_number")
    route = briefing.get("route")
    sheet = {
        "vessel": {
            "name": str(vessel["name"]),
            "registration": None if registration is None else str(registration),
            "revision": vessel.get("revision"),
        },
        "service_speed_kn": float(briefing["service_speed_kn"]),
        "min_speed_kn": float(briefing["min_speed_kn"]),
        "sea": {
            "hs_m": float(briefing["sea"]["hs_m"]),
            "t1_s": float(briefing["sea"]["t1_s"]),
            "tied": bool(briefing["sea"]["tied"]),
        },
        "crossing_speed_kn": float(briefing["crossing_speed_kn"]),
        "route": None if route is None else {"name": str(route["name"]), "length_km": float(route["length_km"])},
        "rows": [
            {
                "label": str(r["label"]),
                "ss": float(r["ss"]),
                "max_speed_kn": None if r["max_speed_kn"] is None else float(r["max_speed_kn"]),
                "status": str(r["status"]),
                "close_at_crossing": bool(r["close_at_crossing"]),
                "flags": [str(f) for f in r["flags"]],
            }
            for r in briefing["rows"]
        ],
        "options": [
            {
                "closed_rows": [str(c) for c in o["closed_rows"]],
                "speed_kn": float(o["speed_kn"]),
                "passage_min": None if o["passage_min"] is None else float(o["passage_min"]),
                "delay_min": None if o["delay_min"] is None else float(o["delay_min"]),
                "opens_yellow_rows": bool(o["opens_yellow_rows"]),
            }
            for o in briefing["options"]
        ],
        "yellow_rule": str(briefing["yellow_rule"]),
        "flags": [str(f) for f in briefing["flags"]],
        "verdict": str(briefing["verdict"]),
        "suspend_reason": None if briefing["suspend_reason"] is None else str(briefing["suspend_reason"]),
        "bounding_charts": [
            {
                "source": str(c["source"]),
                "approval_number": None if c["approval_number"] is None else str(c["approval_number"]),
                "revision": None if c["revision"] is None else int(c["revision"]),
                "digest": None if c["digest"] is None else str(c["digest"]),
                "bands_m": [float(h) for h in c["bands_m"]],
            }
            for c in briefing["bounding_charts"]
        ],
        "issued_at": _iso_datetime(issued_at),
        "time_zone": str(time_zone),
    }
    sheet["digest"] = chart_digest(sheet)
    return sheet


def _row_label(label: str, number: int, t: Mapping[str, str]) -> str:
    return label if label and label != str(number) else t["row_label"].format(n=number)


def _closed_text(closed: list[str], b: Mapping[str, str]) -> str:
    # Options always close the front rows, so the first and the last name them all.
    if not closed:
        return b["closed_none"]
    return closed[0] if len(closed) == 1 else f"{closed[0]} 〜 {closed[-1]}"


def _minutes(value: float | None, template: str) -> str:
    return "—" if value is None else template.format(m=f"{value:.0f}")


def _rows_size(row_count: int, shrink: float) -> dict[str, float]:
    height = min(ROW_HEIGHT_MAX_MM, TABLES_HEIGHT_MM / max(row_count, 1)) * shrink
    return {
        "height_mm": round(height, 2),
        "number_pt": round(max(7.0, min(16.0, height * 1.5)), 1),
        "text_pt": round(max(6.5, min(10.5, height * 1.05)), 1),
    }


def _view(sheet: Mapping[str, Any], lang: str, shrink: float) -> dict[str, Any]:
    if lang not in LANGS:
        raise ValueError(f"lang must be one of {', '.join(LANGS)}, got {lang!r}")
    t, b = TEXT[lang], BRIEFING_TEXT[lang]
    g = _num(CRITERION_G)
    minimum = _num(sheet["min_speed_kn"])
    notes = _Notes(sheet["flags"], lang)
    # Flags every row has come from the sea or the hull: marked once on the forecast, not on every row.
    common = set.intersection(*(set(r["flags"]) for r in sheet["rows"])) if sheet["rows"] else set()

    recommended = recommended_option(sheet)
    chosen = None if recommended is None else sheet["options"][recommended]
    # The rows table says what the headline says: the rows the recommended option closes, at its speed
    # when that is below the crossing speed (at the crossing speed, the rows to close there).
    follow = chosen is not None and chosen["speed_kn"] < sheet["crossing_speed_kn"]
    closed_by_choice = set(chosen["closed_rows"]) if follow and chosen is not None else None

    size = _rows_size(len(sheet["rows"]), shrink)
    box_mm = size["height_mm"] - 0.9  # the cells' vertical padding and border

    rows = []
    for number, row in enumerate(sheet["rows"], start=1):
        label = _row_label(row["label"], number, t)
        rows.append(
            {
                "number": number,
                "label": label,
                "fit": fit_label(label, ROW_LABEL_TEXT_MM, box_mm, size["text_pt"]),
                "ss": _num(row["ss"], 1),
                "status": row["status"],
                "speed": t["cell_service"]
                if row["status"] == "service"
                else (b["status_suspend"] if row["status"] == "suspend" else _num(row["max_speed_kn"], 1)),
                "below_min": b["speed_below_min"].format(m=minimum) if row["status"] == "below_min" else None,
                "close": row["close_at_crossing"] if closed_by_choice is None else row["label"] in closed_by_choice,
                "marks": notes.marks(set(row["flags"]) - common),
            }
        )

    labels = {r["label"]: _row_label(r["label"], n, t) for n, r in enumerate(sheet["rows"], start=1)}
    numbers: dict[str, int] = {}
    for n, r in enumerate(sheet["rows"], start=1):
        numbers.setdefault(r["label"], n)

    def closed(rows_closed: list[str], yellow_open: bool) -> dict[str, Any]:
        text = _closed_text([labels.get(c, c) for c in rows_closed], b)
        if yellow_open and not rows_closed:
            # Yellow rows open at the minimum speed or less; under the close rule, the other rule's option.
            text = b["closed_yellow_open_other" if sheet["yellow_rule"] == "close" else "closed_yellow_open"]
        fit = fit_label(text, CLOSED_ROWS_TEXT_MM, box_mm, size["text_pt"])
        if fit["text"].endswith("…") and all(c in numbers for c in rows_closed):
            # Long labels: name the rows by number, as the rows table beside it numbers them.
            by_number = [t["row_label"].format(n=numbers[c]) for c in rows_closed]
            fit = fit_label(_closed_text(by_number, b), CLOSED_ROWS_TEXT_MM, box_mm, size["text_pt"])
        return fit

    options = [
        {
            "closed": closed(o["closed_rows"], o["opens_yellow_rows"]),
            "speed": b["speed_or_less"].format(v=_num(o["speed_kn"], 1))
            if o["opens_yellow_rows"]
            else _num(o["speed_kn"], 1),
            "passage": _minutes(o["passage_min"], b["minutes"]),
            "delay": _minutes(o["delay_min"], b["delay"]),
            "recommended": i == recommended,
        }
        for i, o in enumerate(sheet["options"])
    ]

    messages = briefing_messages(sheet)[lang]
    sea = sheet["sea"]
    t1 = _num(sea["t1_s"], 1)
    route = sheet["route"]
    vessel = sheet["vessel"]
    crossing = t["speed_kn"].format(v=_num(sheet["crossing_speed_kn"]))
    issued_text = local_time(sheet["issued_at"], sheet.get("time_zone", DEFAULT_TIME_ZONE))
    ceiling = sheet["bounding_charts"][0]
    return {
        "t": t,
        "b": b,
        "lang": lang,
        "size": size,
        "vessel": vessel,
        "name_pt": vessel_name_pt(vessel["name"]),
        "forecast": [
            {"label": b["issued"], "value": issued_text},
            {"label": b["hs"], "value": f"{_num(sea['hs_m'], 2)} m"},
            {
                "label": b["t1"],
                "value": b["t1_tied" if sea["tied"] else "t1_given"].format(t=t1, k=_num(TIED_SEA_T1_PER_SQRT_H)),
            },
            {"label": b["crossing"], "value": crossing},
            {
                "label": b["route"],
                "value": b["no_route"]
                if route is None
                else b["route_value"].format(
                    name=_shortened(route["name"], ROUTE_NAME_MM), km=_num(route["length_km"])
                ),
            },
            {"label": t["service_speed"], "value": t["speed_kn"].format(v=_num(sheet["service_speed_kn"]))},
            {"label": t["min_speed"], "value": t["speed_kn"].format(v=minimum)},
            {"label": b["yellow_rule"], "value": b[f"yellow_rule_{sheet['yellow_rule']}"].format(v=minimum)},
            {
                "label": b["ceiling"],
                "value": b[f"ceiling_short_{ceiling['source']}"].format(
                    n=ceiling["approval_number"], r=ceiling["revision"]
                )
                + "".join(b["ceiling_short_also"].format(n=c["approval_number"]) for c in sheet["bounding_charts"][1:]),
            },
        ],
        "chart_digest": ceiling["digest"],
        "issued": issued_text,
        "common_marks": notes.marks(common),
        "rows_title": b["rows_title"].format(g=g),
        "col_close": b["col_close_recommended"].format(v=_num(chosen["speed_kn"], 1))
        if follow and chosen is not None
        else b["col_close"].format(v=_num(sheet["crossing_speed_kn"])),
        "rows": rows,
        "options": options,
        "no_options": b["no_options_suspend" if sheet["verdict"] == "suspend" else "no_options"].format(g=g),
        "verdict": sheet["verdict"],
        "messages": messages,
        "verdict_text": _shortened(messages["verdict"], VERDICT_MM, VERDICT_PT[sheet["verdict"] == "suspend"]),
        "alternatives_text": _shortened(
            f"{b['alternatives']}：" + " ／ ".join(messages["alternatives"]), ALTERNATIVES_MM, ALTERNATIVES_PT
        )
        if messages["alternatives"]
        else None,
        "has_route": route is not None,
        "notes": notes.items,
        "advice": [t["advice_speed"], t["advice_belts"], t["advice_cushions"], t["advice_aft"]],
        "disclaimer": [t["disclaimer_method"], t["disclaimer_severest"], t["disclaimer_alone"]],
        "meta": {
            "title": f"{b['title']} — {vessel['name']}",
            "generator": f"safespeed {__version__}",
            "date": sheet["issued_at"],
            "digest": sheet["digest"],
        },
    }


def _html(sheet: Mapping[str, Any], lang: str, shrink: float, *, for_pdf: bool) -> str:
    return _environment().get_template("briefing.html").render(for_pdf=for_pdf, **_view(sheet, lang, shrink))


def render_briefing_html(sheet: Mapping[str, Any], lang: str = "ja") -> str:
    """The sheet as a standalone HTML page (the PDF's template), with the browser's own fonts."""
    return _html(sheet, lang, SHRINK_STEPS[0], for_pdf=False)


def render_briefing_pdf(sheet: Mapping[str, Any], lang: str = "ja", *, fetcher: InMemoryFetcher | None = None) -> bytes:
    """The sheet as a one-page A4 portrait PDF, byte-identical for the same sheet and lang."""
    fetcher = fetcher or InMemoryFetcher()
    with _render_lock:
        for shrink in SHRINK_STEPS:
            document = HTML(string=_html(sheet, lang, shrink, for_pdf=True), url_fetcher=fetcher).render(
                stylesheets=[shared_stylesheet("briefing.css", fetcher)], font_config=_shared_font_config()
            )
            if len(document.pages) == 1:
                break
        else:
            raise ValueError(f"the briefing does not fit on one page ({len(sheet['rows'])} seat rows)")
        return write_pdf(document, sheet["digest"])
