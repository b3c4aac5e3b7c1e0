"""Poppler's command-line tools (poppler-utils) read the PDFs back: text, words with their boxes,
page count, fonts and a raster of the page (PPM, parsed here: no image library needed)."""

from __future__ import annotations

import re
import subprocess
import tempfile
from dataclasses import dataclass
from html import unescape
from pathlib import Path

RASTER_DPI = 72
"""At 72 dpi one pixel is one PDF point, so word boxes from pdftotext index the raster directly."""


def _run(tool: str, pdf: bytes, *args: str, to_stdout: tuple[str, ...] = ()) -> bytes:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sheet.pdf"
        path.write_bytes(pdf)
        return subprocess.run([tool, *args, str(path), *to_stdout], check=True, capture_output=True).stdout


def text(pdf: bytes, *, layout: bool = False, crop: tuple[float, float, float, float] | None = None) -> str:
    """crop: (x, y, width, height) in points from the top left, to read one region of the page."""
    args = ["-layout"] if layout else []
    for flag, value in zip("xyWH", crop or ()):
        args += [f"-{flag}", str(round(value))]
    return _run("pdftotext", pdf, *args, to_stdout=("-",)).decode()


def info(pdf: bytes) -> dict[str, str]:
    lines = _run("pdfinfo", pdf, "-isodates").decode().splitlines()
    return {key.strip(): value.strip() for key, _, value in (line.partition(":") for line in lines)}


def fonts(pdf: bytes) -> list[dict[str, str]]:
    """pdffonts rows: name, type, encoding, emb, sub, uni."""
    lines = _run("pdffonts", pdf).decode().splitlines()[2:]
    rows = []
    for line in lines:
        parts = line.split()
        rows.append({"name": parts[0], "emb": parts[-5], "sub": parts[-4], "uni": parts[-3]})
    return rows


def images(pdf: bytes) -> list[dict[str, str]]:
    """pdfimages -list rows, the columns up to interp: page, num, type, width, height, color, comp,
    bpc, enc, interp."""
    lines = _run("pdfimages", pdf, "-list").decode().splitlines()
    header = lines[0].split()[:10]
    return [dict(zip(header, line.split())) for line in lines[2:]]


@dataclass(frozen=True)
class Word:
    text: str
    x_min: float
    y_min: float
    x_max: float
    y_max: float

    @property
    def x_mid(self) -> float:
        return (self.x_min + self.x_max) / 2


_WORD = re.compile(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">(.*?)</word>')


def words(pdf: bytes) -> list[Word]:
    html = _run("pdftotext", pdf, "-bbox", to_stdout=("-",)).decode()
    return [Word(unescape(m[5]), float(m[1]), float(m[2]), float(m[3]), float(m[4])) for m in _WORD.finditer(html)]


@dataclass(frozen=True)
class Raster:
    width: int
    height: int
    pixels: bytes

    def rgb(self, x: float, y: float) -> tuple[int, int, int]:
        offset = (int(y) * self.width + int(x)) * 3
        return tuple(self.pixels[offset : offset + 3])  # type: ignore[return-value]


def raster(pdf: bytes, dpi: int = RASTER_DPI) -> Raster:
    """Page 1 as binary PPM (P6, maxval 255), pdftoppm's default output."""
    data = _run("pdftoppm", pdf, "-r", str(dpi), "-f", "1", "-l", "1")
    match = re.match(rb"P6\s+(\d+)\s+(\d+)\s+255\s", data)
    assert match, data[:20]
    width, height = int(match[1]), int(match[2])
    pixels = data[match.end() :]
    assert len(pixels) == width * height * 3
    return Raster(width, height, pixels)
