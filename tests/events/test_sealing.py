"""Webhook signing secrets at rest (issue 26, 14): stored sealed under a key from the settings, so that the
database alone cannot sign; the migration seals the secrets already stored (and its downgrade unseals
them); `safespeed reseal-webhook-secrets`'s reseal_all moves every secret to a new key, after which the
old one can go."""

from __future__ import annotations

import uuid

import pytest
from cryptography.fernet import Fernet
from sqlalchemy import select

from tests.conftest import service_settings
from tests.events.conftest import session_on

API = "/api/v1"


def test_a_webhook_secret_is_stored_sealed_and_the_database_alone_cannot_sign(factory, receiver, settings):
    from safespeed.events.models import WebhookEndpoint
    from safespeed.events.sealing import InvalidToken, unseal

    admin = factory.operator("org_admin")
    hook = admin.post(f"{API}/webhooks", json={"url": receiver.url("/sms"), "event_types": ["chart.reissued"]}).json()
    stored = factory.db.scalar(select(WebhookEndpoint.secret).where(WebhookEndpoint.id == uuid.UUID(hook["id"])))
    issued = hook["secret"]
    assert issued.startswith("whsec_") and issued.removeprefix("whsec_") not in stored and "whsec_" not in stored
    assert unseal(settings, stored) == issued
    elsewhere = settings.model_copy(update={"secret_key": "another-secret-key-that-is-long-enough-42"})
    with pytest.raises(InvalidToken):  # the dump, without the installation's key
        unseal(elsewhere, stored)


def test_the_migration_seals_the_stored_secrets_and_resealing_moves_them_to_a_new_key(tmp_path):
    from alembic import command

    from safespeed.accounts.service import create_organisation
    from safespeed.db import alembic_config, migrate
    from safespeed.events.models import WebhookEndpoint
    from safespeed.events.sealing import reseal_all, unseal
    from safespeed.events.service import new_webhook_secret

    url = f"sqlite:///{tmp_path / 'safespeed.db'}"
    settings = service_settings(url)
    command.upgrade(alembic_config(settings), "0005_webhook_leases")
    engine, db = session_on(url)
    try:
        organisation = create_organisation(db, "Sealed Ferry", "operator")
        issued = new_webhook_secret()
        endpoint = WebhookEndpoint(organisation_id=organisation.id, url="http://127.0.0.1:9/x", event_types_json="[]",
                                   secret=issued, enabled=True, consecutive_failures=0, created_by="test")
        db.add(endpoint)
        db.commit()

        def stored() -> str:
            db.expire_all()
            secret = db.scalar(select(WebhookEndpoint.secret).where(WebhookEndpoint.id == endpoint.id))
            db.rollback()  # SQLite: a transaction holds the write lock the migration needs
            return secret

        migrate(settings)
        assert stored() != issued and unseal(settings, stored()) == issued
        command.downgrade(alembic_config(settings), "0005_webhook_leases")
        assert stored() == issued
        migrate(settings)

        new_key = Fernet.generate_key().decode()
        rotated = service_settings(url, webhook_secret_keys=new_key)
        assert reseal_all(db, rotated) == 1
        db.commit()
        assert Fernet(new_key).decrypt(stored().encode()).decode() == issued  # under the new key now
        without_the_old = rotated.model_copy(update={"secret_key": "a-new-secret-key-that-is-long-enough-0042"})
        assert unseal(without_the_old, stored()) == issued
    finally:
        db.close()
        engine.dispose()


def test_a_key_that_is_not_a_fernet_key_is_refused_at_start():
    with pytest.raises(ValueError, match="SAFESPEED_WEBHOOK_SECRET_KEYS"):
        service_settings("sqlite://", webhook_secret_keys="not-a-key")
