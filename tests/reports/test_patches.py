"""Pins for the patches of dependencies' internals in render.py ("Patches of dependencies' internals").

Each patch is checked three ways: it still applies (the internal it replaces is still there and
still does the work the patch saves), it saves that work, and it changes no byte of the PDF. When a
dependency changes, these fail loudly, naming the patch to revisit or remove."""

from __future__ import annotations

import contextlib
import re
from collections import Counter

import pydyf
import pytest

from safespeed.reports import render
from safespeed.reports.render import render_chart_pdf

# --- pydyf: each stream serialised once per write ---------------------------------------------------


@pytest.fixture
def stream_serialisations(monkeypatch) -> Counter:
    """How many times each stream's bytes are made (joined and compressed) during a render."""
    made: Counter = Counter()
    plain = pydyf.Stream.data
    assert isinstance(plain, property), (
        "pydyf.Stream.data is no longer a property: revisit _pdf_streams_serialised_once"
    )

    def counted(stream: pydyf.Stream) -> bytes:
        made[id(stream)] += 1
        return plain.fget(stream)

    monkeypatch.setattr(pydyf.Stream, "data", property(counted))
    return made


def test_pydyf_still_serialises_each_stream_twice_without_the_patch(monkeypatch, approved_sheet, stream_serialisations):
    monkeypatch.setattr(render, "_pdf_streams_serialised_once", contextlib.nullcontext)
    render_chart_pdf(approved_sheet, "ja")
    twice = sum(1 for n in stream_serialisations.values() if n >= 2)
    assert twice >= 10, (
        "pydyf no longer serialises streams twice for the file identifier: _pdf_streams_serialised_once "
        f"saves nothing now and can go ({dict(Counter(stream_serialisations.values()))})"
    )


def test_with_the_patch_each_stream_is_serialised_once(approved_sheet, stream_serialisations):
    render_chart_pdf(approved_sheet, "ja")
    assert len(stream_serialisations) >= 10
    assert set(stream_serialisations.values()) == {1}, Counter(stream_serialisations.values())
    assert isinstance(pydyf.Stream.data, property) and pydyf.Stream.data.fget.__name__ == "counted", "not restored"


def test_the_patch_changes_no_byte(monkeypatch, approved_sheet, approved_pdf, draft_pdf):
    from .conftest import make_sheet

    monkeypatch.setattr(render, "_pdf_streams_serialised_once", contextlib.nullcontext)
    assert render_chart_pdf(approved_sheet, "ja") == approved_pdf
    assert render_chart_pdf(make_sheet(approved=False), "ja") == draft_pdf


# --- tinyhtml5: the chars_until regex cache hits ----------------------------------------------------

CHART_HTML_SAMPLE = "<p class=\"a\" data-x='y'>表1 &amp; <b>x</b><!-- c --></p><table><tr><td>1</td></tr></table>"


def test_tinyhtml5_still_files_its_regexes_under_the_wrong_key_without_the_patch(monkeypatch):
    import tinyhtml5
    import tinyhtml5.inputstream

    plain: dict = {}
    monkeypatch.setattr(tinyhtml5.inputstream, "characters_until_regex", plain)
    tinyhtml5.parse(CHART_HTML_SAMPLE)
    assert plain, "tinyhtml5 no longer uses inputstream.characters_until_regex: revisit _RegexesByCharacters"
    assert all(isinstance(characters, re.Pattern) for characters, _ in plain), (
        "tinyhtml5's chars_until cache now files its regexes by characters (the bug is fixed): "
        "_RegexesByCharacters can go"
    )


def test_with_the_patch_the_cache_hits_and_gives_the_regexes_tinyhtml5_would_make(monkeypatch):
    import tinyhtml5
    import tinyhtml5.inputstream

    cache = tinyhtml5.inputstream.characters_until_regex
    assert isinstance(cache, render._RegexesByCharacters), "the patch is not installed"
    tinyhtml5.parse(CHART_HTML_SAMPLE)
    assert cache and all(isinstance(key[0], (str, tuple, frozenset)) for key in cache)
    # Each regex is the one tinyhtml5's own miss branch makes for those characters.
    for (characters, opposite), pattern in list(cache.items()):
        plain: dict = {}
        monkeypatch.setattr(tinyhtml5.inputstream, "characters_until_regex", plain)
        tinyhtml5.inputstream.HTMLInputStream("x").chars_until(characters, opposite)
        (made,) = plain.values()
        assert made is pattern or made.pattern == pattern.pattern, (characters, opposite)
    # A parse with the patch makes no regex: every lookup hits.
    monkeypatch.setattr(tinyhtml5.inputstream, "characters_until_regex", cache)
    misses = []
    monkeypatch.setattr(render._RegexesByCharacters, "__missing__", lambda self, key: misses.append(key))
    tinyhtml5.parse(CHART_HTML_SAMPLE)
    assert misses == []
