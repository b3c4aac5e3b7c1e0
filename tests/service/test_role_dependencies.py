"""Who may read the audit log and choose the forecast provider is stated by a dependency of the route
(accounts.deps.AuditReader, ProviderAdministrator), before the query or body is validated; the services
compare no role strings (tests/architecture/test_layers.py)."""

from __future__ import annotations

API = "/api/v1"


def test_the_audit_log_is_for_administrators_and_reviewers(factory):
    organisation = factory.organisation("operator")
    for role in ("viewer", "editor"):
        refused = factory.operator(role, organisation=organisation).get(f"{API}/audit?limit=100000")
        assert refused.status_code == 403, refused.text  # the role, before the bad limit
        assert refused.json()["detail"] == "Only administrators and reviewers read the audit log."
    assert factory.token_client(organisation, "editor").get(f"{API}/audit").status_code == 403
    assert factory.operator("org_admin", organisation=organisation).get(f"{API}/audit").status_code == 200
    assert factory.reviewer().get(f"{API}/audit").status_code == 200


def test_the_forecast_provider_is_chosen_by_the_operators_administrator(factory):
    organisation = factory.organisation("operator")
    for client in (factory.operator("editor", organisation=organisation), factory.token_client(organisation, "editor"),
                   factory.reviewer()):
        refused = client.put(f"{API}/forecast-provider", json={"kind": "no such kind", "extra": 1})
        assert refused.status_code == 403, refused.text  # the role, before the bad body
    admin = factory.operator("org_admin", organisation=organisation)
    assert admin.put(f"{API}/forecast-provider", json={"kind": "upload"}).status_code == 200
    assert admin.put(f"{API}/forecast-provider", json={"kind": "no such kind"}).status_code == 422
