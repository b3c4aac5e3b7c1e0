"""Shared steps of the issue-13 journeys: an API client on the browser context's cookie session,
axe-core injected from the frontend's node_modules (no CDN), and the two device sizes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .conftest import DEMO_PASSWORD, ROOT

AXE = ROOT / "frontend" / "node_modules" / "axe-core" / "axe.min.js"
PHONE = {"viewport": {"width": 390, "height": 844}, "device_scale_factor": 2, "is_mobile": True, "has_touch": True}
TABLET = {"viewport": {"width": 768, "height": 1024}, "device_scale_factor": 2, "is_mobile": True, "has_touch": True}

PARTICULARS = {"lpp_m": 20, "beam_m": 4.2, "deadrise_deg": 14, "service_speed_kn": 32, "min_speed_kn": 5}
ROWS = [
    {"label": "A", "seats": 12, "position": {"ref": "ss", "value": 8.0}},
    {"label": "B", "seats": 12, "position": {"ref": "ss", "value": 6.0}},
    {"label": "C", "seats": 10, "position": {"ref": "ss", "value": 3.0}},
]


class Api:
    """JSON calls with the context's session cookie and CSRF token, for set-up and for the other party."""

    def __init__(self, context, url: str, email: str) -> None:
        self.request = context.request
        self.url = url
        r = self.request.post(f"{url}/api/v1/auth/login", data={"email": email, "password": DEMO_PASSWORD})
        assert r.ok, r.text()
        self.csrf = r.json()["csrf_token"]

    def _check(self, r, expect: int | None) -> Any:
        if expect is not None:
            assert r.status == expect, f"{r.status}: {r.text()}"
        return r.json() if r.body() else None

    def get(self, path: str, expect: int | None = 200) -> Any:
        return self._check(self.request.get(f"{self.url}/api/v1{path}"), expect)

    def post(self, path: str, body: dict | None = None, expect: int | None = 200) -> Any:
        return self._check(self.request.post(f"{self.url}/api/v1{path}", data=body or {}, headers={"X-CSRF-Token": self.csrf}), expect)

    def patch(self, path: str, body: dict, expect: int | None = 200) -> Any:
        etag = self.request.get(f"{self.url}/api/v1{path}").headers["etag"]
        return self._check(self.request.patch(f"{self.url}/api/v1{path}", data=body, headers={"X-CSRF-Token": self.csrf, "If-Match": etag}), expect)


def new_vessel(api: Api, name: str, particulars: dict | None = None, rows: list | None = None) -> dict:
    return api.post("/vessels", {"name": name, "particulars": particulars or PARTICULARS, "seat_rows": rows or ROWS}, expect=201)


def axe_violations(page, *, exclude: list[str] | None = None) -> list[dict]:
    """WCAG 2 A and AA violations on the page as it is now."""
    if not page.evaluate("() => typeof window.axe !== 'undefined'"):
        # Evaluated through the DevTools protocol: the app's CSP (script-src 'self') stays as it is.
        page.evaluate(AXE.read_text() + "\n;true")
    result = page.evaluate(
        """async (exclude) => {
            const r = await window.axe.run({ exclude: exclude.map((s) => [s]) }, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } });
            return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.slice(0, 5).map((n) => n.target.join(' ') + ' :: ' + n.failureSummary) }));
        }""",
        exclude or [],
    )
    return result


LIVE_SETTLE_MS = 600


def assert_accessible(page, where: str) -> None:
    # A chart being recomputed is drawn faded on purpose; judge the page at rest: past the live chart's
    # debounce (VesselEditor's LIVE_DEBOUNCE_MS), with no recompute under way.
    page.wait_for_timeout(LIVE_SETTLE_MS)
    page.wait_for_function("() => !document.querySelector('.chart.busy')")
    violations = axe_violations(page)
    assert not violations, f"axe-core on {where}:\n" + json.dumps(violations, ensure_ascii=False, indent=1)


def page_width(page) -> tuple[int, int]:
    """The document's scroll width against the viewport's: equal when nothing scrolls sideways."""
    return page.evaluate("() => [document.documentElement.scrollWidth, window.innerWidth]")


def pdf_text(path: Path) -> str:
    import subprocess

    return subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True, text=True, check=True).stdout
