"""`safespeed pdf` and the plan-view figure."""

from __future__ import annotations

import math
import re

from safespeed.cli import main
from safespeed.reports.figure import hull_plan_svg
from safespeed.reports.render import _advances

from . import pdftools

ARGS = ["pdf", "--lpp", "20", "--beam", "4", "--deadrise", "12.5", "--service-speed", "34.5",
        "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6", "--name", "テスト丸", "--mode", "jci2014"]


def test_cli_writes_a_one_page_draft(tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1764547200")  # 2025-12-01T00:00:00Z
    out = tmp_path / "chart.pdf"
    assert main(ARGS + ["--registration", "JP-1", "--out", str(out)]) == 0
    pdf = out.read_bytes()
    info = pdftools.info(pdf)
    assert info["Pages"] == "1"
    assert info["CreationDate"] == "2025-12-01T00:00:00Z"
    text = pdftools.text(pdf)
    assert "テスト丸" in text and "JP-1" in text and "DRAFT" in text
    for speed in ("10.6", "12.3", "14.0", "16.1", "18.4", "5.9", "21.0", "7.1", "5.1"):
        assert speed in text.split()


def test_cli_is_reproducible_under_source_date_epoch(tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1764547200")
    first, second = tmp_path / "a.pdf", tmp_path / "b.pdf"
    assert main(ARGS + ["--lang", "en", "--out", str(first)]) == 0
    assert main(ARGS + ["--lang", "en", "--out", str(second)]) == 0
    assert first.read_bytes() == second.read_bytes()
    assert "Operating guide to prevent lumbar spine fractures" in pdftools.text(first.read_bytes())


def test_cli_writes_to_standard_output(capsysbinary):
    assert main(ARGS + ["--out", "-"]) == 0
    assert pdftools.info(capsysbinary.readouterr().out)["Pages"] == "1"


def test_cli_bad_input_exits_2_with_one_line(tmp_path, capsys):
    out = tmp_path / "chart.pdf"
    bad = list(ARGS)
    bad[bad.index("--lpp") + 1] = "-3"
    assert main(bad + ["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "lpp_m" in err
    assert not out.exists()


def _lines(svg: str, cls: str) -> list[dict[str, float]]:
    """The vertical lines of a class, whether <line>s or the "M x y V y2" segments of <path>s."""
    lines = [
        {k: float(v) for k, v in re.findall(r'(x1|y1|x2|y2)="([\d.]+)"', m)}
        for m in re.findall(rf'<line class="{cls}"([^>]*)/>', svg)
    ]
    for d in re.findall(rf'<path class="{cls}" d="([^"]*)"/>', svg):
        for x, y1, y2 in re.findall(r"M([\d.]+) ([\d.]+)V([\d.]+)", d):
            lines.append({"x1": float(x), "y1": float(y1), "x2": float(x), "y2": float(y2)})
    return lines


def test_figure_is_to_scale_with_seat_rows_on_the_ss_scale():
    svg = str(hull_plan_svg(20.0, 4.0, [7.6, 5.0, 1.0], bow_label="Bow", scale_label="{v} m", advances=_advances()))
    ticks = _lines(svg, "tick")
    assert len(ticks) == 11
    ap, fp = ticks[0]["x1"], ticks[10]["x1"]
    seats = _lines(svg, "seat")
    assert [round((s["x1"] - ap) / (fp - ap) * 10, 2) for s in seats] == [7.6, 5.0, 1.0]
    assert ">AP<" in svg and ">FP<" in svg and ">Bow →<" in svg
    points = [tuple(map(float, p.split(","))) for p in re.search(r'points="([^"]+)"', svg)[1].split()]
    length = max(x for x, _ in points) - min(x for x, _ in points)
    breadth = max(y for _, y in points) - min(y for _, y in points)
    assert abs(length / breadth - 20.0 / 4.0) < 0.01
    assert abs(length - (fp - ap)) < 0.01


def test_figure_escapes_its_labels():
    svg = str(hull_plan_svg(20.0, 4.0, [5.0], bow_label="<b>", scale_label="{v} m", advances=_advances()))
    assert "<b>" not in svg and "&lt;b&gt;" in svg


def test_figure_centres_its_labels_itself_without_text_anchor():
    """WeasyPrint draws each text-anchored <text> into a form XObject of its own, and its cost is per
    <text> as well as per letter: the figure places each character where the anchor would, and sets
    the labels of one baseline (seat-row and station numbers) in one <text>."""
    advances = _advances()
    svg = str(hull_plan_svg(20.0, 4.0, [7.6, 5.0, 1.0], bow_label="Bow", scale_label="{v} m", advances=advances))
    assert "text-anchor" not in svg
    ticks = [t["x1"] for t in _lines(svg, "tick")]
    ((xs, text),) = re.findall(r'<text class="tick-label" x="([\d. ]+)" y="[\d.]+">(\d+)</text>', svg)
    xs = [float(x) for x in xs.split()]
    assert text == "012345678910" and len(xs) == len(text)
    for tick, label in zip(ticks, map(str, range(11))):
        # Exactly where WeasyPrint put them with text-anchor: the centre as written (2 decimals) less
        # half the label's width in Pango's advances (1/1024 px), then advance by advance.
        widths = [math.floor(advances[ord(c)] * 9 * 1024 + 0.5) / 1024 for c in label]
        start, xs = xs[: len(label)], xs[len(label) :]
        assert start[0] == tick - sum(widths) / 2, (label, start, tick)
        assert all(b == a + w for a, b, w in zip(start, start[1:], widths)), (label, start)
    seats = re.findall(r'<text class="seat-label" x="([\d. ]+)" y="[\d.]+">(\d+)</text>', svg)
    assert [text for _, text in seats] == ["13", "2"]  # odd rows above the hull, even rows below
    bow = re.search(r'<text class="bow-label" x="([\d.]+)[\d. ]*"', svg)
    bow_width = sum(math.floor(advances[ord(c)] * 9 * 1024 + 0.5) / 1024 for c in "Bow →")
    assert float(bow[1]) == ticks[10] - bow_width
    one_row = str(hull_plan_svg(20.0, 4.0, [7.6], bow_label="Bow", scale_label="{v} m", advances=advances))
    assert len(re.findall(r'<text class="seat-label"', one_row)) == 1  # no empty <text> below


def test_seat_lines_and_ticks_are_one_path_each_unless_seat_lines_would_overlap():
    """WeasyPrint's cost is per SVG element: the 11 ticks are one <path>, and so are the seat lines
    when no two share a pixel; rows at (almost) one station keep a path each, since one path would
    paint their overlap once where separate lines paint it twice."""
    advances = _advances()
    apart = str(hull_plan_svg(20.0, 4.0, [7.8, 7.6, 7.4, 6.0], bow_label="Bow", scale_label="{v} m", advances=advances))
    assert apart.count('<path class="tick"') == 1 and len(_lines(apart, "tick")) == 11
    assert apart.count('<path class="seat"') == 1 and len(_lines(apart, "seat")) == 4
    close = str(hull_plan_svg(20.0, 4.0, [7.6, 7.56, 6.0], bow_label="Bow", scale_label="{v} m", advances=advances))
    assert close.count('<path class="seat"') == 3 and len(_lines(close, "seat")) == 3
