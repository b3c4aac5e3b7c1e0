"""The plan-view figure: hull to scale (Lpp × B; the outline between is schematic), the seat rows at
their stations and the ss scale, AP (ss 0) left, FP (ss 10) right. Returns inline SVG markup."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from math import floor

from markupsafe import Markup, escape

# Drawing box in CSS px (1/96 in); the template sizes the <svg> by its viewBox.
WIDTH_PX = 440.0
MAX_HULL_HEIGHT_PX = 120.0
MARGIN_X_PX = 22.0
TOP_PX = 18.0
SCALE_GAP_PX = 12.0
OUTLINE_POINTS = 48
FONT_SIZE_PX = 9.0
SEAT_LINES_APART_PX = 4.0
"""Seat lines (1.6 px strokes) this far apart share no pixel down to 72 dpi and are drawn as one path."""
SCALE_BAR_STEPS_M = (1.0, 2.0, 5.0, 10.0)
# Inside the SVG: WeasyPrint styles inline SVG from its own <style>, not from the page's stylesheet.
# No text-anchor: the labels are centred (or end-aligned) here, from the font's advance widths, at the
# x WeasyPrint would shift them to. WeasyPrint 70 draws each anchored <text> into a PDF form XObject of
# its own to measure and shift it: 27 of the 12-row bridge chart's 40 PDF streams, each written and
# compressed (twice, before render._pdf_streams_serialised_once). The browser view gets the same SVG:
# there it is drawn in the browser's sans-serif, with the characters at the bundled font's advances.
SVG_STYLE = (
    f"text{{font-family:SafespeedIPAexGothic,sans-serif;font-size:{FONT_SIZE_PX:g}px;fill:#000}}"
    ".hull{fill:#eef2f6;stroke:#1f2d3d;stroke-width:1.4}"
    ".centreline{stroke:#8a97a6;stroke-width:0.6;stroke-dasharray:4 3}"
    ".seat{stroke:#b3261e;stroke-width:1.6}"
    f".seat-label{{font-size:{FONT_SIZE_PX:g}px;font-weight:bold;fill:#b3261e}}"
    ".axis,.tick{stroke:#000;stroke-width:0.8}"
    ".end-label{font-weight:bold}"
    ".scale-bar{fill:#000}"
)


def _half_breadth(t: float) -> float:
    """Fraction of B/2 at t = x/Lpp: nearly parallel aft, a fine pointed bow (a typical planing plan)."""
    if t <= 0.5:
        return 0.9 + 0.1 * t / 0.5
    u = (t - 0.5) / 0.5
    return 1.0 - u * u


def _n(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def hull_plan_svg(
    lpp_m: float,
    beam_m: float,
    seat_ss: Sequence[float],
    *,
    bow_label: str,
    scale_label: str,
    advances: Mapping[int, float],
) -> Markup:
    """scale_label is a format string with {v} for the scale bar's length in metres. advances: the
    advance width in em of each character of the figure's font (render._advances), to centre labels."""

    def labels(cls: str, y: float, placed: Sequence[tuple[float, str]], anchor: str = "start") -> str:
        """One <text> for labels on one baseline, each at its x as text-anchor `anchor` would place it
        (a label's width is the sum of its characters' advances: WeasyPrint sets SVG text letter by
        letter), every character at an x of its own. WeasyPrint's cost is per <text> as well as per
        letter, so the 23 seat-row and station numbers are three <text>s, not 23."""
        if not placed:
            return ""
        xs, chars = [], []
        for x, label in placed:
            # Pango's advances, in its units of 1/1024 px, and the x WeasyPrint would start the label at
            widths = [floor(advances.get(ord(char), 1.0) * FONT_SIZE_PX * 1024 + 0.5) / 1024 for char in label]
            cursor = float(_n(x)) - {"start": 0.0, "middle": sum(widths) / 2, "end": sum(widths)}[anchor]
            for char, width in zip(label, widths):
                xs.append(repr(cursor))
                chars.append(char)
                cursor += width
        return f'<text class="{cls}" x="{" ".join(xs)}" y="{_n(y)}">{escape("".join(chars))}</text>'

    def text(cls: str, x: float, y: float, label: str, anchor: str = "start") -> str:
        return labels(cls, y, [(x, label)], anchor)

    px_per_m = min((WIDTH_PX - 2 * MARGIN_X_PX) / lpp_m, MAX_HULL_HEIGHT_PX / beam_m)
    length_px, breadth_px = lpp_m * px_per_m, beam_m * px_per_m
    x0 = (WIDTH_PX - length_px) / 2
    centre_y = TOP_PX + breadth_px / 2

    def x_at(ss: float) -> float:
        return x0 + ss / 10.0 * length_px

    upper, lower = [], []
    for i in range(OUTLINE_POINTS + 1):
        t = i / OUTLINE_POINTS
        half = _half_breadth(t) * breadth_px / 2
        upper.append(f"{_n(x0 + t * length_px)},{_n(centre_y - half)}")
        lower.append(f"{_n(x0 + t * length_px)},{_n(centre_y + half)}")
    outline = " ".join(upper + lower[::-1])

    parts = [
        f'<polygon class="hull" points="{outline}"/>',
        f'<line class="centreline" x1="{_n(x0)}" y1="{_n(centre_y)}" x2="{_n(x0 + length_px)}" y2="{_n(centre_y)}"/>',
    ]
    above: list[tuple[float, str]] = []
    below: list[tuple[float, str]] = []
    seats = []
    for number, ss in enumerate(seat_ss, start=1):
        x = x_at(ss)
        half = _half_breadth(ss / 10.0) * breadth_px / 2 * 0.86
        seats.append((x, f"M{_n(x)} {_n(centre_y - half)}V{_n(centre_y + half)}"))
        (above if number % 2 else below).append((x, str(number)))
    # One <path> of all the seat lines (WeasyPrint's cost is per element), when no two come near enough
    # to share a pixel: where strokes overlap, one path paints the overlap once and lines paint it twice.
    apart = sorted(x for x, _ in seats)
    if all(b - a > SEAT_LINES_APART_PX for a, b in zip(apart, apart[1:])):
        parts.append(f'<path class="seat" d="{"".join(d for _, d in seats)}"/>')
    else:
        parts.extend(f'<path class="seat" d="{d}"/>' for _, d in seats)
    # Odd rows' numbers above the hull, even rows' below (clear of the seat lines: the order of painting
    # does not matter).
    parts.append(labels("seat-label", TOP_PX - 5, above, "middle"))
    parts.append(labels("seat-label", centre_y + breadth_px / 2 + 9, below, "middle"))

    scale_y = TOP_PX + breadth_px + SCALE_GAP_PX
    parts.append(f'<line class="axis" x1="{_n(x_at(0))}" y1="{_n(scale_y)}" x2="{_n(x_at(10))}" y2="{_n(scale_y)}"/>')
    ticks = "".join(f"M{_n(x_at(ss))} {_n(scale_y - 3)}V{_n(scale_y + 3)}" for ss in range(11))
    parts.append(f'<path class="tick" d="{ticks}"/>')  # the 11 ticks, one element
    parts.append(labels("tick-label", scale_y + 12, [(x_at(ss), str(ss)) for ss in range(11)], "middle"))
    parts.append(text("end-label", x_at(0), scale_y + 23, "AP", "middle"))
    parts.append(text("end-label", x_at(10), scale_y + 23, "FP", "middle"))
    parts.append(text("axis-label", x_at(5), scale_y + 23, "ss", "middle"))
    bar_m = max((m for m in SCALE_BAR_STEPS_M if m <= lpp_m / 3), default=SCALE_BAR_STEPS_M[0])
    bar_y = scale_y + 34
    bar_x = x_at(0)
    parts.append(
        f'<rect class="scale-bar" x="{_n(bar_x)}" y="{_n(bar_y - 2)}" width="{_n(bar_m * px_per_m)}" height="3"/>'
    )
    parts.append(text("scale-label", bar_x + bar_m * px_per_m + 4, bar_y + 2, scale_label.format(v=f"{bar_m:g}")))
    parts.append(text("bow-label", x_at(10), bar_y + 2, f"{bow_label} →", "end"))
    height = bar_y + 8
    body = f"<style>{SVG_STYLE}</style>" + "".join(parts)
    return Markup(
        f'<svg class="hull-plan" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_n(WIDTH_PX)} {_n(height)}" '
        f'width="{_n(WIDTH_PX)}" height="{_n(height)}">{body}</svg>'
    )
