"""Seat-row labels reach Plotly (legend names, point texts) as text: Plotly's HTML subset in a label
(<a href>, <b style>) must show literally, never become a link or styled markup."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from .conftest import ARTIFACTS, OPERATOR, login

pytestmark = pytest.mark.browser

LINK = '<a href="https://ev.il/x">Row1</a>'
BOLD = '<b style="font-size:60px">Row2</b>'
PARTICULARS = {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}


def test_markup_in_seat_labels_shows_as_text_in_the_graphs(context, page, server) -> None:
    api = f"{server.url}/api/v1"
    login(page, server, OPERATOR)
    csrf = context.request.get(f"{api}/me").json()["csrf_token"]
    rows = [{"label": label, "seats": 4, "position": {"ref": "ss", "value": ss}}
            for label, ss in ((LINK, 7.6), (BOLD, 6.8), ("&lt;i&gt;x", 6.0))]
    created = context.request.post(f"{api}/vessels", headers={"X-CSRF-Token": csrf},
                                   data={"name": "Plot Label Maru", "particulars": PARTICULARS, "seat_rows": rows})
    assert created.status == 201, created.text()
    page.goto(f"{server.url}/vessels/{created.json()['id']}")
    limit = page.locator("[data-testid=graph-limit]")
    acc = page.locator("[data-testid=graph-acc]")
    expect(limit.locator(".legendtext").first).to_be_visible()
    expect(acc.locator(".textpoint").first).to_be_visible()
    graphs = page.locator("section.graphs")
    ARTIFACTS.mkdir(exist_ok=True)
    graphs.screenshot(path=str(ARTIFACTS / "plot-labels-escaped.png"))
    # No link anywhere in either graph, and the label's text is there character for character.
    assert graphs.locator('a[href*="ev.il"], a[*|href*="ev.il"]').count() == 0
    legend = [t for t in limit.locator(".legendtext").all_text_contents()]
    assert f"{LINK} (ss 7.6)" in legend and f"{BOLD} (ss 6.8)" in legend and "&lt;i&gt;x (ss 6.0)" in legend, legend
    points = acc.locator(".textpoint").all_text_contents()
    assert LINK in points and BOLD in points and "&lt;i&gt;x" in points, points
    # Nothing styled: no bold tspan and no 60px text came out of the label.
    styled = graphs.evaluate("""g => [...g.querySelectorAll('text, tspan')].filter(e =>
        (e.getAttribute('style') || '').includes('60px') || e.style.fontWeight === 'bold'
        || e.getAttribute('font-weight') === 'bold').map(e => e.outerHTML)""")
    assert styled == [], styled
