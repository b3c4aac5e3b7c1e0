"""Issue 29 in a real Chromium: the briefing's one answer, the review's outcome where it was clicked, a
resubmission that says what changed, Plotly's toolbar in Japanese with nothing to share, and keyboard
access (skip link, the departure grid's scroll region, focus after pasting rows). Screenshots under
/tmp/ux-shots/."""

from __future__ import annotations

import datetime as dt
import re
from pathlib import Path

import pytest
from playwright.sync_api import expect

from ..forecasts.makers import WAYPOINTS, csv_forecast, now_hour
from .conftest import OPERATOR, login
from .helpers13 import PHONE, Api, axe_violations, new_vessel

pytestmark = pytest.mark.browser

SHOTS = Path("/tmp/ux-shots")
JAPANESE = re.compile(r"[\u3040-\u30ff\u4e00-\u9fff]")
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}
ROWS = [
    {"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}}
    for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))
]


def _shot(page, name: str, full_page: bool = True) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / f"{name}.png"), full_page=full_page)


# --- 9: Plotly's toolbar --------------------------------------------------------------------------


def test_plotly_toolbar_speaks_japanese_and_shares_nothing(context, page, server) -> None:
    api = Api(context, server.url, OPERATOR)
    vessel = new_vessel(api, "Toolbar Maru", PARTICULARS, ROWS)
    page.goto(f"{server.url}/vessels/{vessel['id']}")
    graph = page.locator("[data-testid=graph-limit]")
    buttons = graph.locator(".modebar-btn")
    expect(buttons.first).to_be_attached()
    titles = [b.get_attribute("data-title") or "" for b in buttons.all()]
    assert titles, "the graph has a toolbar"
    # Every tooltip in Japanese, none of Plotly's English left, and no button that sends the chart away.
    english = [t for t in titles if not JAPANESE.search(t) or re.search(r"[a-z]{2,}", t)]
    assert not english, f"English in the toolbar: {english}"
    every = [b.get_attribute("data-title") or "" for b in page.locator(".modebar-btn").all()]
    assert not [t for t in every if not JAPANESE.search(t)], every
    assert page.locator(".modebar-btn--logo, [data-attr=sendChartToCloud], [data-title*=Share]").count() == 0
    assert "グラフを PNG 画像で保存" in titles
    graph.hover()
    png = graph.locator(".modebar-btn[data-title='グラフを PNG 画像で保存']")
    png.hover()
    page.wait_for_timeout(300)
    SHOTS.mkdir(parents=True, exist_ok=True)
    graph.screenshot(path=str(SHOTS / "i29-09-plotly-toolbar-ja.png"))

    # English UI: Plotly's own English, still without the share button.
    page.click("[data-testid=lang-toggle]")
    expect(graph.locator(".modebar-btn[data-title='Download plot as a PNG']")).to_be_attached()
    assert page.locator("[data-attr=sendChartToCloud], [data-title*=Share]").count() == 0
