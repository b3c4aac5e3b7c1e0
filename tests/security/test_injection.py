"""SQL-injection, XSS and template-injection payloads in every text field stay inert data: the API
stores and returns them verbatim, nothing else in the database changes, the HTML sheet escapes them
(and may run no script anyway), the PDF shows the literal characters, and the browser app's own code
has no HTML sink that data could reach."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from markupsafe import escape

from tests.conftest import exship1_vessel_body
from tests.reports import pdftools

API = "/api/v1"
# Each at most 40 characters: they go into the shortest fields (registration number, seat labels) too.
PAYLOADS = [
    "'; DROP TABLE vessels; --",
    "Robert'); DELETE FROM users;--",
    '" OR "1"="1',
    "<script>alert(1)</script>",
    '<img src=x onerror="alert(1)">',
    "\"><svg/onload=alert(document.domain)>",
    "{{7*7}} ${7*7} <%= 7*7 %> {% raw %}",
    '<img src="http://127.0.0.1:9/ssrf">',
]
FRONTEND_SRC = Path(__file__).resolve().parents[2] / "frontend" / "src"


def _squeezed(text: str) -> str:
    return "".join(text.split())


@pytest.fixture
def hostile_records(factory):
    """One vessel per payload, the payload in every text field of it, submitted and decided on."""
    operator = factory.operator("org_admin")
    reviewer = factory.reviewer()
    made = []
    for i, payload in enumerate(PAYLOADS):
        body = exship1_vessel_body(name=payload, registration_number=payload, hull_type_note=payload)
        body["seat_rows"][0]["label"] = payload
        body["seat_rows"][1]["label"] = f"{i} {payload}"[:40]
        vessel = operator.post(f"{API}/vessels", json=body)
        assert vessel.status_code == 201, (payload, vessel.text)
        vessel = vessel.json()
        submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={"comment": payload})
        assert submission.status_code == 201, submission.text
        if i % 2:
            decided = reviewer.post(f"{API}/submissions/{submission.json()['id']}/reject", json={"comment": payload})
        else:
            decided = reviewer.post(f"{API}/submissions/{submission.json()['id']}/approve", json={"comment": payload})
        assert decided.status_code == 200, decided.text
        token = operator.post(f"{API}/tokens", json={"name": payload})
        assert token.status_code == 201
        made.append((payload, vessel, decided.json()))
    number = made[0][2]["approval"]["number"]
    revoked = reviewer.post(f"{API}/approvals/{number}/revoke", json={"reason": PAYLOADS[0]})
    assert revoked.status_code == 200
    return {"operator": operator, "reviewer": reviewer, "made": made}


def test_the_api_stores_and_returns_every_payload_verbatim(hostile_records):
    operator = hostile_records["operator"]
    for payload, vessel, decided in hostile_records["made"]:
        got = operator.get(f"{API}/vessels/{vessel['id']}").json()
        assert (got["name"], got["registration_number"], got["hull_type_note"]) == (payload, payload, payload)
        assert got["current_revision"]["seat_rows"][0]["label"] == payload
        chart = operator.get(f"{API}/vessels/{vessel['id']}/chart").json()
        assert chart["rows"][0]["label"] == payload and chart["inputs"]["vessel"]["name"] == payload
        submission = operator.get(f"{API}/submissions/{decided['id']}").json()
        assert submission["comment"] == payload and submission["review_comment"] == payload
        assert submission["vessel_name"] == payload
    names = {t["name"] for t in operator.get(f"{API}/tokens?limit=200").json()["items"]}
    assert set(PAYLOADS) <= names
    listed = operator.get(f"{API}/vessels?limit=200").json()
    assert listed["total"] == len(PAYLOADS) and {v["name"] for v in listed["items"]} == set(PAYLOADS)
    revoked = operator.get(f"{API}/verify/{hostile_records['made'][0][2]['approval']['number']}").json()
    assert revoked["status"] == "revoked" and revoked["vessel_name"] == PAYLOADS[0]
    # The tables the SQL payloads name are all still there and whole.
    assert operator.get(f"{API}/me").status_code == 200
    assert len(operator.get(f"{API}/submissions?limit=200").json()["items"]) == len(PAYLOADS)


# Rendering does not depend on the database; one backend is enough for the sheet and the PDF.
@pytest.mark.parametrize("database", ["sqlite"], indirect=True)
def test_the_html_sheet_escapes_every_payload_and_runs_no_script(hostile_records):
    operator = hostile_records["operator"]
    for payload, vessel, _ in hostile_records["made"]:
        response = operator.get(f"{API}/vessels/{vessel['id']}/chart.html", params={"lang": "en"})
        assert response.status_code == 200 and response.headers["content-type"].startswith("text/html")
        csp = response.headers["content-security-policy"]
        assert "default-src 'none'" in csp or "script-src 'none'" in csp, csp
        html = response.text
        # Jinja's escaping, exactly: the payload is there as text, and nowhere as markup or evaluated.
        assert str(escape(payload)) in html, payload
        assert payload not in html, f"unescaped in the sheet: {payload}"


@pytest.mark.parametrize("database", ["sqlite"], indirect=True)
def test_the_pdf_shows_each_payload_literally(hostile_records):
    operator = hostile_records["operator"]
    for payload, vessel, _ in hostile_records["made"]:
        response = operator.get(f"{API}/vessels/{vessel['id']}/chart.pdf", params={"lang": "en"})
        assert response.status_code == 200 and response.content.startswith(b"%PDF")
        text = _squeezed(pdftools.text(response.content))
        assert _squeezed(payload) in text, (payload, text[:400])


def test_the_browser_app_has_no_html_sink_for_data():
    sinks = re.compile(r"dangerouslySetInnerHTML|\.innerHTML\s*=|\.outerHTML\s*=|insertAdjacentHTML|document\.write|"
                       r"new Function\(|\beval\(|srcdoc")
    sources = [p for p in FRONTEND_SRC.rglob("*") if p.suffix in (".ts", ".tsx", ".js", ".jsx")]
    assert len(sources) >= 5, "the browser app's sources were not found"
    offending = [f"{p.relative_to(FRONTEND_SRC)}:{n}" for p in sources
                 for n, line in enumerate(p.read_text().splitlines(), 1) if sinks.search(line)]
    assert offending == [], offending


# Plotly sets these as its own HTML subset (links, bold, style): in a file that draws with Plotly each must
# be the app's own text (a literal or an i18n t(...)) or data passed through plotText (frontend/src/plotText.ts).
PLOTLY_TEXT_PROPERTIES = re.compile(
    r"\b(name|text|hovertext|hovertemplate|texttemplate|ticktext|legendgrouptitle|meta|customdata)\s*:\s*(.+)")
# A TypeScript type annotation (`{ name: string; … }`) is no value given to Plotly.
SAFE_PLOTLY_VALUE = re.compile(
    r"""^(t\(|"[^"$`]*"|'[^'$`]*'|\{|plotText\(|\w+\.map\(\(\w+\)\s*=>\s*plotText\(|(string|number|boolean)\s*[;,}|])""")


def test_every_plotly_text_property_is_escaped_or_the_apps_own():
    plot_files = [p for p in FRONTEND_SRC.rglob("*.tsx") if "plotly" in p.read_text()]
    plot_files += [p for p in FRONTEND_SRC.rglob("*.ts") if "plotly" in p.read_text() and not p.name.endswith(".test.ts")]
    assert plot_files, "no file draws with Plotly any more: update this test"
    unescaped, checked = [], 0
    for path in plot_files:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            for match in PLOTLY_TEXT_PROPERTIES.finditer(line.split("//")[0]):
                checked += 1
                if not SAFE_PLOTLY_VALUE.match(match.group(2).strip()):
                    unescaped.append(f"{path.relative_to(FRONTEND_SRC)}:{n}: {line.strip()}")
    assert checked >= 5, checked  # the graphs' names, texts and titles were found
    assert unescaped == [], unescaped
