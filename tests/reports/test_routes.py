"""The sheet over HTTP: GET /vessels/{id}/chart.pdf and chart.html, POST /estimate/chart.pdf.
Runs on SQLite and PostgreSQL through the service's fixtures (tests/conftest.py)."""

from __future__ import annotations

import datetime as dt
from zoneinfo import ZoneInfo

import pytest

from safespeed.reports.render import DEFAULT_TIME_ZONE, MAX_SEAT_ROWS

from . import pdftools

PDF = "application/pdf"


def _speeds(chart: dict) -> list[str]:
    return [f"{c['speed_kn']:.1f}" for row in chart["rows"] for c in row["cells"] if c["status"] == "limit"]


def test_draft_vessel_pdf_shows_its_chart_and_draft(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    chart = operator.get(f"/api/v1/vessels/{vessel['id']}/chart").json()

    response = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == PDF
    assert response.headers["content-disposition"] == f'inline; filename="safespeed-chart-{vessel["id"]}-r1-ja.pdf"'
    pdf = response.content
    assert pdftools.info(pdf)["Pages"] == "1"
    text = pdftools.text(pdf)
    assert "Exship One" in text and "123-4567" in text and "DRAFT" in text
    words = text.split()
    assert all(speed in words for speed in _speeds(chart))
    assert chart["digest"][:16] in text  # the stored chart's own digest
    assert pdftools.info(pdf)["CreationDate"] == vessel["current_revision"]["created_at"][:19] + "Z"


def test_approved_pdf_has_number_organisation_qr_link_and_never_changes(factory, settings):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, approved = factory.approved_vessel(operator, reviewer)
    number = approved["approval"]["number"]
    organisation = reviewer.get("/api/v1/me").json()["organisation"]["name"]

    first = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"lang": "en"})
    assert first.status_code == 200, first.text
    text = pdftools.text(first.content)
    assert number in text and organisation in text and "DRAFT" not in text
    assert f"{settings.public_base_url}/verify/{number}" in text
    # The date as the sheet prints it: in the operator's zone (from 15:00 UTC it is already the next day there).
    approved_at = dt.datetime.fromisoformat(approved["approval"]["approved_at"].replace("Z", "+00:00"))
    assert approved_at.astimezone(ZoneInfo(DEFAULT_TIME_ZONE)).date().isoformat() in text

    again = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"lang": "en"})
    by_reviewer = reviewer.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"lang": "en"})
    assert again.content == first.content == by_reviewer.content
    assert again.headers["etag"] == first.headers["etag"]
    japanese = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert japanese.content != first.content and "承認番号" in pdftools.text(japanese.content)


def test_a_new_revision_is_a_draft_and_the_approved_one_stays_downloadable(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, approved = factory.approved_vessel(operator, reviewer)
    approved_pdf = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf").content
    current = operator.get(f"/api/v1/vessels/{vessel['id']}")
    edited = operator.patch(f"/api/v1/vessels/{vessel['id']}", json={"particulars": {"service_speed_kn": 30.0}},
                            headers={"If-Match": current.headers["ETag"]})
    assert edited.status_code == 200, edited.text

    draft = pdftools.text(operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf").content)
    assert "DRAFT" in draft and approved["approval"]["number"] not in draft
    revision_1 = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"revision": 1})
    assert revision_1.content == approved_pdf


def test_a_revoked_approval_is_printed_revoked(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, approved = factory.approved_vessel(operator, reviewer)
    number = approved["approval"]["number"]
    assert reviewer.post(f"/api/v1/approvals/{number}/revoke", json={"reason": "wrong seat plan"}).status_code == 200
    text = pdftools.text(operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"lang": "en"}).content)
    assert "REVOKED" in text and number in text


def test_another_organisation_and_anonymous_callers_get_nothing(factory):
    owner = factory.operator()
    vessel = factory.vessel(owner)
    stranger = factory.operator()
    for path in ("chart.pdf", "chart.html"):
        assert stranger.get(f"/api/v1/vessels/{vessel['id']}/{path}").status_code == 404
        assert factory.anonymous().get(f"/api/v1/vessels/{vessel['id']}/{path}").status_code == 401
    assert owner.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params={"revision": 9}).status_code == 404


def test_token_clients_download_the_pdf(factory):
    organisation = factory.organisation("operator")
    vessel = factory.vessel(factory.operator(organisation=organisation))
    client = factory.token_client(organisation)
    response = client.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf")
    assert response.status_code == 200 and response.content.startswith(b"%PDF-")


@pytest.mark.parametrize("query", [{"lang": "fr"}, {"revision": 0}])
def test_bad_query_is_a_problem(factory, query):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.pdf", params=query)
    assert response.status_code == 422
    assert response.headers["content-type"] == "application/problem+json"


def test_html_view_escapes_names_and_allows_no_fetches(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator, name="<script>alert(1)</script>")
    response = operator.get(f"/api/v1/vessels/{vessel['id']}/chart.html", params={"lang": "en"})
    assert response.status_code == 200
    assert response.headers["content-type"] == "text/html; charset=utf-8"
    assert response.headers["content-security-policy"].startswith("default-src 'none'")
    assert "<script>" not in response.text and "&lt;script&gt;alert(1)&lt;/script&gt;" in response.text
    assert "Operating guide to prevent lumbar spine fractures" in response.text


def _estimate_body(**overrides):
    body = {
        "name": "Estimate Maru",
        "registration_number": "EST-1",
        "lang": "en",
        "generated_at": "2026-12-01T00:00:00Z",
        "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0},
        "seat_rows": [{"label": f"{i + 1}", "position": {"ref": "ss", "value": ss}} for i, ss in enumerate((7.6, 7.2, 6.8))],
        "options": {"mode": "jci2014"},
    }
    body.update(overrides)
    return body


def test_estimate_pdf_is_a_reproducible_draft(factory):
    operator = factory.operator()
    first = operator.post("/api/v1/estimate/chart.pdf", json=_estimate_body())
    assert first.status_code == 200, first.text
    assert first.headers["content-type"] == PDF
    text = pdftools.text(first.content)
    assert "Estimate Maru" in text and "EST-1" in text and "DRAFT" in text
    assert "Generated: 2026-12-01 09:00 JST" in text
    for speed in ("10.6", "12.3", "14.0"):
        assert speed in text.split()
    assert operator.post("/api/v1/estimate/chart.pdf", json=_estimate_body()).content == first.content


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"particulars": {"lpp_m": -1, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5}},
         "particulars.lpp_m"),
        ({"name": ""}, "name"),
        ({"lang": "de"}, "lang"),
        ({"seat_rows": [{"position": {"ref": "ss", "value": 5.0}}] * (MAX_SEAT_ROWS + 1)}, "seat_rows"),
    ],
)
def test_estimate_pdf_bad_input_names_the_field(factory, overrides, field):
    response = factory.operator().post("/api/v1/estimate/chart.pdf", json=_estimate_body(**overrides))
    assert response.status_code == 422, response.text
    assert response.headers["content-type"] == "application/problem+json"
    assert field in [e["field"] for e in response.json()["errors"]]


def test_estimate_pdf_needs_a_caller(factory):
    assert factory.anonymous().post("/api/v1/estimate/chart.pdf", json=_estimate_body()).status_code == 401


def test_sheets_rendered_per_request_are_limited_per_user_or_token(factory, app, monkeypatch):
    """A stateless sheet costs 0.25-2 s of CPU: past the limit a user gets 429 with Retry-After, while
    another user of the same organisation is not held to the first one's count."""
    monkeypatch.setattr(app.state, "settings", app.state.settings.model_copy(update={"render_max_requests_per_principal": 2}))
    org = factory.organisation()
    first, second = factory.operator("editor", organisation=org), factory.operator("editor", organisation=org)
    statuses = [first.post("/api/v1/estimate/chart.pdf", json=_estimate_body()).status_code for _ in range(3)]
    assert statuses == [200, 200, 429]
    refused = first.post("/api/v1/estimate/chart.pdf", json=_estimate_body())
    assert refused.headers["content-type"] == "application/problem+json" and int(refused.headers["Retry-After"]) >= 1
    assert second.post("/api/v1/estimate/chart.pdf", json=_estimate_body()).status_code == 200
