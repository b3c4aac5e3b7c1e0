"""The one-page bridge chart (docs/method.md, "The chart") as PDF and as HTML, from a sheet of primitives.

A sheet is plain data (strings, numbers, lists, dicts): the vessel, the engine's chart dict, the
approval (None = draft) and the time the data was generated. The same sheet gives the same bytes:
every date in the PDF comes from the sheet, never from the clock, and nothing is fetched from outside.
"""

from __future__ import annotations

import base64
import datetime as dt
import hashlib
import json
import re
import threading
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from functools import lru_cache
from importlib import resources
from io import BytesIO
from typing import Any

import pydyf  # type: ignore[import-untyped]  # (no stubs; WeasyPrint's own PDF writer)
import segno
import tinyhtml5.inputstream  # type: ignore[import-untyped]  # (no stubs; WeasyPrint's HTML parser)
from jinja2 import Environment, PackageLoader, select_autoescape
from weasyprint import CSS, HTML, Document
from weasyprint.text.fonts import FontConfiguration
from weasyprint.urls import FatalURLFetchingError, URLFetcher, URLFetcherResponse

from .. import __version__
from ..method.chart import DEFAULT_YELLOW_RULE, YellowRule
from ..method.envelope import LIMITS
from .figure import hull_plan_svg
from .texts import HULL_FLAG_FIELDS, LANGS, TEXT

ASSET_SCHEME = "safespeed-asset"
FONT_URL = f"{ASSET_SCHEME}:fonts/ipaexg.ttf"
FONT_FACE_CSS = f"@font-face {{ font-family: SafespeedIPAexGothic; src: url({FONT_URL}); }}"
# Table 1's rows share this height; fewer rows get taller rows and larger type, up to a maximum.
TABLE1_ROWS_HEIGHT_MM = 84.0
ROW_HEIGHT_MAX_MM = 14.0
# Names longer than this many characters are set smaller so that the header keeps to its lines.
NAME_FULL_SIZE_CHARS = 24
NAME_PT = 14.0
# A sheet that still overflows one page (say a very long name) is retried with rows shrunk this much.
SHRINK_STEPS: tuple[float, ...] = (1.0, 0.85, 0.7, 0.55)
SMALLEST_TYPE_SHRINK = 0.75
MAX_SEAT_ROWS = 24
MAX_BANDS = 8
"""The most seat rows and wave bands the one-page sheet is promised to hold (with a 200-character name)."""
FULL_SIZE_BANDS = 5
# Seat-row labels (up to 40 characters, the schema's limit) are set in their cell: wrapped, then smaller
# down to LABEL_MIN_PT, and only then shortened with "…" (the row's number and ss beside it identify it).
LABEL_COL_MM = 18.0
LABEL_COL_WIDE_MM = 30.0
# Table 1 is 57% of the A4 landscape text width; its number, ss and over-top columns take 36 mm, and a
# band column narrower than this wraps its speeds and words onto a third line.
TABLE1_WIDTH_MM = 160.0
TABLE1_FIXED_COLS_MM = 36.0
BAND_COL_MIN_MM = 12.5
LABEL_MIN_PT = 5.5
LABEL_LINE_HEIGHT = 1.1
PT_MM = 25.4 / 72
# Approval states other than valid print the approval struck through by a watermark.
WATERMARKS: dict[str, str] = {"superseded": "SUPERSEDED", "revoked": "REVOKED"}
STATUS_COLOURS: dict[str, str] = {"green": "#8fd694", "orange": "#f7a541", "yellow": "#fff176"}
"""The cell backgrounds of table 1 (CSS); the tests sample the rendered page for exactly these."""


class RefusedURL(FatalURLFetchingError):
    """Raised for any URL but a bundled asset or a data: URI; fatal, so a render never half-succeeds."""


class InMemoryFetcher(URLFetcher):
    """Serves the bundled font and data: URIs only. file://, http(s):// and everything else is refused,
    so no text on a sheet can make the renderer read the server's files or the network."""

    def __init__(self) -> None:
        super().__init__(allowed_protocols=("data",), fail_on_errors=True)
        self.requested: list[str] = []

    def fetch(self, url: str, headers: Mapping[str, str] | None = None) -> URLFetcherResponse:
        self.requested.append(url)
        if url == FONT_URL:
            return URLFetcherResponse(url, BytesIO(_font_bytes()), {"Content-Type": "font/ttf"})
        if url.lower().startswith("data:"):
            return super().fetch(url, headers)
        raise RefusedURL(f"refused to fetch {url!r}: only bundled assets and data: URIs are served")


@lru_cache(maxsize=1)
def _font_bytes() -> bytes:
    return resources.files(__package__).joinpath("fonts/ipaexg.ttf").read_bytes()


@lru_cache(maxsize=1)
def _advances() -> dict[int, float]:
    """Advance width of each character of the bundled font, in em."""
    from fontTools.ttLib import TTFont

    font = TTFont(BytesIO(_font_bytes()), lazy=True)
    units = font["head"].unitsPerEm
    metrics = font["hmtx"].metrics
    return {code: metrics[glyph][0] / units for code, glyph in font.getBestCmap().items()}


def _lines_needed(text: str, line_em: float) -> int:
    """Lines the text takes when broken anywhere (overflow-wrap: anywhere), with a character's worth of
    slack per line for breaks the layout prefers at spaces."""
    advances = _advances()
    lines, used = 1, 0.0
    for char in text:
        width = advances.get(ord(char), 1.0)
        if used + width > line_em - 1.0 and used > 0:
            lines, used = lines + 1, 0.0
        used += width
    return lines


def fit_label(text: str, width_mm: float, height_mm: float, pt: float, min_pt: float = LABEL_MIN_PT) -> dict[str, Any]:
    """The label and the type size that fit a width × height box: the largest size from pt down to
    min_pt at which the wrapped text fits, else the text shortened with "…" at the smallest."""
    size = pt
    while True:
        line_mm = size * PT_MM * LABEL_LINE_HEIGHT
        max_lines = max(1, int(height_mm / line_mm))
        line_em = width_mm / (size * PT_MM)
        if _lines_needed(text, line_em) <= max_lines:
            return {"text": text, "pt": round(size, 2), "max_mm": round(max_lines * line_mm, 2)}
        if size <= min_pt:
            break
        size = max(min_pt, size - 0.5)
    cut = text
    while cut and _lines_needed(cut.rstrip() + "…", line_em) > max_lines:
        cut = cut[:-1]
    return {"text": cut.rstrip() + "…", "pt": round(size, 2), "max_mm": round(max_lines * line_mm, 2)}


@lru_cache(maxsize=1)
def _environment() -> Environment:
    return Environment(
        loader=PackageLoader(__package__, "templates"),
        autoescape=select_autoescape(default=True, default_for_string=True),
        trim_blocks=True,
        lstrip_blocks=True,
    )


# The font configuration (which loads the 6 MB font) and the parsed stylesheet are made once and
# reused, which keeps the warm render fast. Pango and fontconfig are not safe across threads, so
# renders are serialised.
_render_lock = threading.Lock()
_font_config: FontConfiguration | None = None
_stylesheets: dict[str, CSS] = {}


def _shared_font_config() -> FontConfiguration:
    global _font_config
    if _font_config is None:
        _font_config = FontConfiguration()
    return _font_config


def shared_stylesheet(css_name: str, fetcher: InMemoryFetcher) -> CSS:
    """A template's stylesheet with the bundled font face, parsed once per process (the font face is
    loaded into the shared font configuration)."""
    stylesheet = _stylesheets.get(css_name)
    if stylesheet is None:
        static_css = resources.files(__package__).joinpath(f"templates/{css_name}").read_text(encoding="utf-8")
        stylesheet = CSS(string=FONT_FACE_CSS + static_css, url_fetcher=fetcher, font_config=_shared_font_config())
        _stylesheets[css_name] = stylesheet
    return stylesheet


# ---------------------------------------------------------------------------------------------------
# Patches of dependencies' internals: each small, measured, and pinned by tests/reports/test_patches.py,
# which fails loudly when the dependency changes so that the patch no longer applies (or is no longer needed).


@contextmanager
def _pdf_streams_serialised_once() -> Iterator[None]:
    """pydyf 0.13's PDF.write serialises every stream twice: once to write it, and once more, when a
    file identifier is asked for (we give pdf_identifier), to take the md5 of all objects' data for
    the second half of /ID. Each time `Stream.data` joins the stream's operators and compresses them
    with zlib at level 9 (38 compressed streams, 332 KB of operators and font data per 12-row bridge
    chart). While the PDF is written, a stream's data is kept and the second call reuses it: the same
    bytes, ~10 ms less CPU per chart render (paired median of 40; 24 k fewer Python calls). The streams
    are complete by then, so nothing changes between the two calls."""
    plain = pydyf.Stream.data
    serialised: dict[int, tuple[pydyf.Stream, bytes]] = {}

    def data_once(stream: pydyf.Stream) -> bytes:
        kept = serialised.get(id(stream))
        if kept is None:
            kept = serialised[id(stream)] = (stream, plain.fget(stream))  # the stream is kept: its id stays its own
        return kept[1]

    pydyf.Stream.data = property(data_once)
    try:
        yield
    finally:
        pydyf.Stream.data = plain


class _RegexesByCharacters(dict[tuple[Any, bool], "re.Pattern[str]"]):
    """tinyhtml5 2.1's HTMLInputStream.chars_until caches its regex per (characters, opposite) in the
    module's characters_until_regex, but its chained assignment `characters = cache[(characters,
    opposite)] = regex` rebinds `characters` first and files the regex under (regex, opposite): the
    cache never hits, and every call (~1,200 per chart) rebuilds the pattern from the characters and
    looks it up in re's cache. This dict makes the pattern on its first miss, exactly as chars_until
    would, and files it under the key chars_until looks up. The same tree; the 12-row chart's HTML
    parse takes ~12 ms less CPU (16 instead of 28 ms, paired median of 60; 27 k fewer Python calls)."""

    def __missing__(self, key: tuple[Any, bool]) -> re.Pattern[str]:
        characters, opposite = key
        regex = "".join([f"\\x{ord(character):02x}" for character in characters])
        if not opposite:
            regex = f"^{regex}"
        pattern = self[key] = re.compile(f"[{regex}]+")
        return pattern


tinyhtml5.inputstream.characters_until_regex = _RegexesByCharacters()


def write_pdf(document: Document, digest: str) -> bytes:
    """The rendered document as PDF bytes, with the sheet's digest as the file identifier (so the same
    sheet gives the same bytes). Call it holding _render_lock: the patch above is process-wide."""
    with _pdf_streams_serialised_once():
        return document.write_pdf(pdf_identifier=digest[:32].encode(), custom_metadata=True)


# ---------------------------------------------------------------------------------------------------
# The sheet


def chart_digest(chart: Mapping[str, Any]) -> str:
    """SHA-256 of the chart dict in canonical JSON: names exactly the numbers printed."""
    canonical = json.dumps(chart, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(canonical.encode()).hexdigest()


def _iso_datetime(value: dt.datetime | str) -> str:
    moment = dt.datetime.fromisoformat(value) if isinstance(value, str) else value
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=dt.timezone.utc)
    return moment.astimezone(dt.timezone.utc).replace(microsecond=0).isoformat().replace("+00:00", "Z")


DEFAULT_TIME_ZONE = "Asia/Tokyo"


def local_time(iso: str, time_zone: str) -> str:
    """A stored UTC moment as the organisation reads it: '2026-12-01 18:30 JST' (the zone named)."""
    from zoneinfo import ZoneInfo

    moment = dt.datetime.fromisoformat(iso.replace("Z", "+00:00")).astimezone(ZoneInfo(time_zone))
    return f"{moment:%Y-%m-%d %H:%M} {moment.tzname()}"


def _iso_date(value: dt.date | str, time_zone: str = DEFAULT_TIME_ZONE) -> str:
    """The date of a moment in the organisation's zone (an evening approval in Japan is that day), or a
    plain date as it is."""
    if isinstance(value, dt.datetime) or (isinstance(value, str) and len(value) > 10):
        return local_time(_iso_datetime(value), time_zone)[:10]
    return (dt.date.fromisoformat(value) if isinstance(value, str) else value).isoformat()


def sheet_from_chart(
    chart: Mapping[str, Any],
    *,
    name: str,
    generated_at: dt.datetime | str,
    registration: str | None = None,
    approval: Mapping[str, Any] | None = None,
    revision: int | None = None,
    digest: str | None = None,
    time_zone: str = DEFAULT_TIME_ZONE,
    yellow_rule: YellowRule = DEFAULT_YELLOW_RULE,
) -> dict[str, Any]:
    """The renderer's input. chart: `build_chart(...).as_dict()`. yellow_rule: the operator's meaning of a
    yellow cell (method.chart.YELLOW_RULES), which the cells and the legend print. approval: None for a draft, else
    {"number", "date", "organisation", "verify_url", "status" (valid | superseded | revoked; default
    valid)}. generated_at: when the data was made (a revision's or an approval's time), so a
    re-download prints the same time. digest: the stored chart's own digest, if it has one."""
    hull = chart["hull"]
    return {
        "vessel": {"name": str(name), "registration": None if registration is None else str(registration)},
        "particulars": {
            "lpp_m": hull["lpp_m"],
            "beam_m": hull["beam_m"],
            "lpp_over_b": hull["lpp_over_b"],
            "deadrise_deg": hull["deadrise_deg"],
            "service_speed_kn": chart["service_speed_kn"],
            "min_speed_kn": chart["min_speed_kn"],
        },
        "chart": json.loads(json.dumps(chart)),
        "chart_digest": digest or chart_digest(chart),
        "revision": revision,
        "approval": None
        if approval is None
        else {
            "number": str(approval["number"]),
            "date": _iso_date(approval["date"], time_zone),
            "organisation": str(approval["organisation"]),
            "verify_url": str(approval["verify_url"]),
            "status": str(approval.get("status", "valid")),
        },
        "generated_at": _iso_datetime(generated_at),
        "time_zone": str(time_zone),
        "yellow_rule": str(yellow_rule),
    }


# ---------------------------------------------------------------------------------------------------
# What the template prints


def _num(value: float, decimals: int | None = None) -> str:
    return f"{value:.{decimals}f}" if decimals is not None else f"{value:g}"


def _height(value_m: float) -> str:
    """A band edge as printed charts show it, at least one decimal: 1.0, 1.25."""
    text = f"{value_m:g}"
    return text if "." in text else f"{text}.0"


class _Notes:
    """Numbers the envelope flags in the engine's order; each cell shows the numbers of its own flags."""

    def __init__(self, codes: Iterable[str], lang: str) -> None:
        present = set(codes)
        ordered = [c for c in LIMITS if c in present] + sorted(present - set(LIMITS))
        self.number = {code: i for i, code in enumerate(ordered, start=1)}
        self.items = [
            {"mark": f"*{i}", "text": getattr(LIMITS[code], lang) if code in LIMITS else code}
            for code, i in self.number.items()
        ]

    def marks(self, codes: Iterable[str]) -> str:
        return " ".join(f"*{self.number[c]}" for c in sorted(set(codes), key=self.number.__getitem__))


def _criterion_key(kind: str, base: str) -> str:
    return base if kind == "downward" else f"{base}_{kind}"


def vessel_name_pt(name: str) -> float:
    """The vessel name's type size on a sheet: full size up to NAME_FULL_SIZE_CHARS, smaller for longer
    names (down to 9 pt), so the longest allowed name leaves the tables their page."""
    return round(_clamp(NAME_PT * NAME_FULL_SIZE_CHARS / max(len(name), 1), 9.0, NAME_PT), 1)


def _clamp(value: float, low: float, high: float) -> float:
    return max(low, min(high, value))


def _rows_size(row_count: int, band_count: int, shrink: float) -> dict[str, float]:
    height = min(ROW_HEIGHT_MAX_MM, TABLE1_ROWS_HEIGHT_MM / row_count) * shrink
    narrow = min(1.0, FULL_SIZE_BANDS / band_count)  # more bands, narrower cells
    smallest = 6.5 * max(shrink, SMALLEST_TYPE_SHRINK)
    return {
        "height_mm": round(height, 2),
        "padding_mm": round(_clamp((height - 6.0) / 4, 0.0, 0.8), 2),
        "number_pt": round(_clamp(height * 1.45 * narrow, smallest + 0.5, 20.0), 1),
        "status_pt": round(_clamp(height * 0.9 * narrow, smallest, 11.0), 1),
        "label_pt": round(_clamp(height * 0.8, smallest, 11.0), 1),
    }


def _label_column(rows: list[dict[str, Any]], rows_size: Mapping[str, float], band_count: int) -> float:
    """Table 1's label column: the usual width when every label fits it at the rows' type size, else
    wider; each row's label is then fitted to its cell (row["fit"])."""
    box_mm = rows_size["height_mm"] - 2 * rows_size["padding_mm"] - 0.6  # borders
    padding_mm = 2.0

    def fits(width_mm: float) -> list[dict[str, Any]]:
        return [fit_label(r["label"], width_mm - padding_mm, box_mm, rows_size["label_pt"]) for r in rows]

    fitted = fits(LABEL_COL_MM)
    width = LABEL_COL_MM
    if any(f["text"] != r["label"] or f["pt"] < rows_size["label_pt"] for f, r in zip(fitted, rows)):
        room = TABLE1_WIDTH_MM - TABLE1_FIXED_COLS_MM - BAND_COL_MIN_MM * band_count
        width = round(_clamp(room, LABEL_COL_MM, LABEL_COL_WIDE_MM), 1)
        fitted = fits(width)
    for row, fit in zip(rows, fitted):
        row["fit"] = fit
    return width


def _view(sheet: Mapping[str, Any], lang: str, shrink: float) -> dict[str, Any]:
    if lang not in LANGS:
        raise ValueError(f"lang must be one of {', '.join(LANGS)}, got {lang!r}")
    t = TEXT[lang]
    chart = sheet["chart"]
    part = sheet["particulars"]
    criterion = chart["criterion"]
    g = _num(criterion["threshold_g"])
    minimum = _num(chart["min_speed_kn"])
    # The yellow cell's words, and the legend's, are the operator's rule.
    closed = sheet["yellow_rule"] == "close"
    yellow_key = "_close" if closed else ""
    hull_codes = {c for c in chart["flags"] if c in HULL_FLAG_FIELDS}
    # Notes for the numbers this sheet prints (cells, the wave table, the particulars): the seat-impact
    # estimate is not on the sheet, so its own flags (impact_model_range) would be a note without a mark.
    printed = (
        hull_codes
        | {f for row in chart["rows"] for cell in row["cells"] for f in cell["flags"]}
        | {f for row in chart["limit_wave"]["flags"] for cell in row for f in cell}
    )
    notes = _Notes([c for c in chart["flags"] if c in printed], lang)

    def cell_marks(codes: Iterable[str]) -> str:
        return notes.marks(set(codes) - hull_codes)

    rows = []
    for number, row in enumerate(chart["rows"], start=1):
        cells = []
        for cell in row["cells"]:
            if cell["status"] == "service":
                text = t["cell_service"]
            elif cell["status"] == "below_min":
                text = t["cell_below_min" + yellow_key].format(v=minimum)
            else:
                text = _num(cell["speed_kn"], 1)
            cells.append({"status": cell["status"], "text": text, "marks": cell_marks(cell["flags"])})
        label = row["label"]
        rows.append(
            {
                "number": number,
                "label": label if label and label != str(number) else t["row_label"].format(n=number),
                "ss": _num(row["ss"], 1),
                "cells": cells,
            }
        )

    rows_size = _rows_size(len(rows), len(chart["bands_m"]), shrink)
    label_col_mm = _label_column(rows, rows_size, len(chart["bands_m"]))

    over = chart["over_top_band"]
    top = _height(over["above_m"])
    if over["advice"] == "suspend":
        over_text, over_legend = t["over_suspend"], t["legend_over_suspend"].format(h=top)
    else:
        over_text = t["cell_below_min_close"] if closed else t["over_min_speed"].format(v=minimum)
        over_legend = t["legend_over_min_speed" + yellow_key].format(h=top, v=minimum)

    wave = chart["limit_wave"]
    wave_rows = [
        {
            "speed": t["speed_kn"].format(v=_num(speed)),
            "cells": [
                {"text": t["not_reached"] if h is None else _num(h, 1), "marks": cell_marks(codes)}
                for h, codes in zip(values, flags)
            ],
        }
        for speed, values, flags in zip(wave["speeds_kn"], wave["limit_hs_m"], wave["flags"])
    ]

    kind = criterion["kind"]
    over_route = criterion.get("statistic") == "voyage_max"
    criterion_text = t[f"criterion_{kind}" + ("_route" if over_route else "")].format(
        g=g,
        lcg="" if criterion.get("lcg_ss") is None else _num(criterion["lcg_ss"]),
        km=_num(criterion["route_length_km"]) if over_route else "",
    )
    hull_marks = {field: notes.marks([code]) for code, field in HULL_FLAG_FIELDS.items() if code in hull_codes}
    approval = sheet["approval"]
    digest = sheet["chart_digest"]
    figure = hull_plan_svg(
        part["lpp_m"],
        part["beam_m"],
        [r["ss"] for r in chart["rows"]],
        bow_label=t["figure_bow"],
        scale_label=t["figure_scale"],
        advances=_advances(),
    )

    return {
        "t": t,
        "lang": lang,
        "rows_size": rows_size,
        "label_col_mm": label_col_mm,
        "side_size": {
            "figure_pct": round(100 * shrink),
            "wave_pt": round(11 * shrink, 1),
            "wave_padding_mm": round(0.8 * shrink, 2),
        },
        "colours": STATUS_COLOURS,
        "vessel": sheet["vessel"],
        "name_pt": vessel_name_pt(sheet["vessel"]["name"]),
        "particulars": [
            {"label": t["lpp"], "value": f"{_num(part['lpp_m'])} m", "marks": hull_marks.get("lpp", "")},
            {"label": t["beam"], "value": f"{_num(part['beam_m'])} m", "marks": ""},
            {"label": t["lpp_over_b"], "value": _num(part["lpp_over_b"], 2), "marks": hull_marks.get("lpp_over_b", "")},
            {
                "label": t["deadrise"],
                "value": f"{_num(part['deadrise_deg'])}°",
                "marks": hull_marks.get("deadrise", ""),
            },
            {"label": t["service_speed"], "value": t["speed_kn"].format(v=_num(part["service_speed_kn"])), "marks": ""},
            {"label": t["min_speed"], "value": t["speed_kn"].format(v=_num(part["min_speed_kn"])), "marks": ""},
        ],
        "method": [
            {"label": t["criterion"], "value": criterion_text},
            {"label": t["mitigation"], "value": t["mitigation_on" if chart["mitigation"] else "mitigation_off"]},
            {"label": t["mode"], "value": t.get(f"mode_{chart['mode']}", chart["mode"])},
            {"label": t["engine"], "value": f"safespeed {chart['engine_version']}"},
            {"label": t["digest"], "value": digest[:16]},
        ],
        "revision": sheet["revision"],
        "table1_title": t[_criterion_key(kind, "table1_title")].format(g=g),
        "bands": [t["band"].format(h=_height(b)) for b in chart["bands_m"]],
        "over_band": t["over_band"].format(h=top),
        "over_text": over_text,
        # suspend has its own black hatched style: it is not the yellow "minimum speed" band
        "over_status": "suspend" if over["advice"] == "suspend" else "below_min",
        "rows": rows,
        "legend": [
            {"color": "green", "text": t["legend_service"].format(v=_num(chart["service_speed_kn"]))},
            {"color": "orange", "text": t["legend_limit"]},
            {"color": "yellow", "text": t["legend_below_min" + yellow_key].format(v=minimum)},
        ],
        "over_legend": over_legend,
        "table2_title": t[_criterion_key(kind, "table2_title")].format(g=g),
        "wave_ss": [f"ss{_num(s)}" for s in wave["ss"]],
        "wave_rows": wave_rows,
        "wave_has_gaps": any(h is None for values in wave["limit_hs_m"] for h in values),
        "figure": figure,
        "figure_uri": svg_data_uri(figure),
        "advice": [t["advice_why"], t["advice_speed"], t["advice_belts"], t["advice_cushions"], t["advice_aft"]],
        "disclaimer": [
            t["disclaimer_method"],
            t["disclaimer_severest"],
            t["disclaimer_alone"],
            t["disclaimer_sources"],
        ],
        "notes": notes.items,
        "approval": approval,
        "approval_invalid": None
        if approval is None or approval["status"] == "valid"
        else t[f"status_{approval['status']}"],
        "watermark": "DRAFT" if approval is None else WATERMARKS.get(approval["status"]),
        "qr": None if approval is None else qr_data_uri(approval["verify_url"]),
        "generated": local_time(sheet["generated_at"], sheet.get("time_zone", DEFAULT_TIME_ZONE)),
        "meta": {
            "title": f"{t['title']} — {sheet['vessel']['name']}",
            "author": approval["organisation"] if approval else "safespeed",
            "generator": f"safespeed {__version__}",
            "date": sheet["generated_at"],
            "digest": digest,
            "approval_number": approval["number"] if approval else "DRAFT",
            "approval_status": approval["status"] if approval else "draft",
        },
    }


def svg_data_uri(svg: str) -> str:
    """The figure as an SVG data: URI for the PDF's <img>: drawn exactly as the inline <svg> (the same
    SVG renderer), but its 57 elements are neither tokenised by the HTML parser nor cascaded with the
    page's stylesheets; only the SVG's own <style> applies to it either way."""
    return "data:image/svg+xml;base64," + base64.b64encode(svg.encode()).decode("ascii")


def qr_data_uri(url: str) -> str:
    """The QR code as a one-pixel-per-module PNG data: URI, scaled up without smoothing by the page.
    (As inline SVG its path took WeasyPrint a fifth of the whole render.)"""
    out = BytesIO()
    segno.make(url, error="m").save(out, kind="png", scale=1, border=2, light=None)
    return "data:image/png;base64," + base64.b64encode(out.getvalue()).decode("ascii")


def _html(sheet: Mapping[str, Any], lang: str, shrink: float, *, for_pdf: bool) -> str:
    return _environment().get_template("chart.html").render(for_pdf=for_pdf, **_view(sheet, lang, shrink))


def render_chart_html(sheet: Mapping[str, Any], lang: str = "ja") -> str:
    """The sheet as a standalone HTML page (the PDF's template) for the browser; it uses the
    browser's own Japanese font rather than downloading the bundled one."""
    return _html(sheet, lang, SHRINK_STEPS[0], for_pdf=False)


def render_chart_pdf(sheet: Mapping[str, Any], lang: str = "ja", *, fetcher: InMemoryFetcher | None = None) -> bytes:
    """The sheet as a one-page A4 landscape PDF. Byte-identical for the same sheet and lang.
    fetcher: pass one to inspect what the renderer asked for."""
    fetcher = fetcher or InMemoryFetcher()
    with _render_lock:
        for shrink in SHRINK_STEPS:
            html = _html(sheet, lang, shrink, for_pdf=True)
            document = HTML(string=html, url_fetcher=fetcher).render(
                stylesheets=[shared_stylesheet("chart.css", fetcher)], font_config=_shared_font_config()
            )
            if len(document.pages) == 1:
                break
        else:
            raise ValueError(f"the chart does not fit on one page ({len(sheet['chart']['rows'])} seat rows)")
        return write_pdf(document, sheet["chart_digest"])
