"""Webhook endpoints per organisation are capped (issue 26, 13: 1,500 of one organisation's slowed every
delivery): past the cap, 409 naming it, nothing stored; another organisation is not counted; a deleted
endpoint frees its place."""

from __future__ import annotations

import pytest

from tests.conftest import service_settings
from tests.events.conftest import FAST

API = "/api/v1"
CAP = 3


@pytest.fixture
def settings(database):
    return service_settings(database.url.render_as_string(hide_password=False), **FAST,
                            webhook_max_endpoints_per_organisation=CAP)


def test_an_organisation_has_at_most_the_cap_of_webhook_endpoints(factory, receiver):
    admin = factory.operator("org_admin")
    body = {"url": receiver.url("/sms"), "event_types": ["chart.reissued"]}
    made = [admin.post(f"{API}/webhooks", json=body) for _ in range(CAP)]
    assert [m.status_code for m in made] == [201] * CAP
    refused = admin.post(f"{API}/webhooks", json=body)
    assert refused.status_code == 409 and refused.headers["content-type"] == "application/problem+json", refused.text
    assert f"({CAP})" in refused.json()["detail"]
    assert admin.get(f"{API}/webhooks").json()["total"] == CAP
    assert factory.operator("org_admin").post(f"{API}/webhooks", json=body).status_code == 201  # not another's
    assert admin.delete(f"{API}/webhooks/{made[0].json()['id']}").status_code == 204
    assert admin.post(f"{API}/webhooks", json=body).status_code == 201
