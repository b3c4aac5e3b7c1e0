"""Webhook signing secrets at rest: sealed with Fernet (AES-128-CBC and HMAC-SHA256, the `cryptography`
library) under keys from the settings, never stored as issued, so that a dump of the database alone
cannot sign. SAFESPEED_WEBHOOK_SECRET_KEYS lists Fernet keys: the first seals, every one unseals; a key
derived from SAFESPEED_SECRET_KEY is always the last (it seals when none is listed). Rotation
(docs/deploy.md): list a new key first, run `safespeed reseal-webhook-secrets`, then drop the old."""

from __future__ import annotations

import base64
from functools import lru_cache

from cryptography.fernet import Fernet, InvalidToken, MultiFernet
from cryptography.hazmat.primitives import hashes
from cryptography.hazmat.primitives.kdf.hkdf import HKDF
from sqlalchemy import select
from sqlalchemy.orm import Session

from ..settings import Settings
from .models import WebhookEndpoint

__all__ = ["InvalidToken", "reseal_all", "seal", "unseal"]


@lru_cache(maxsize=8)
def _fernet(listed: str, secret_key: str) -> MultiFernet:
    derived = HKDF(algorithm=hashes.SHA256(), length=32, salt=None, info=b"safespeed webhook secrets").derive(
        secret_key.encode()
    )
    keys = [k.strip() for k in listed.split(",") if k.strip()]
    return MultiFernet([*(Fernet(k) for k in keys), Fernet(base64.urlsafe_b64encode(derived))])


def _keys(settings: Settings) -> MultiFernet:
    return _fernet(settings.webhook_secret_keys, settings.secret_key)


def seal(settings: Settings, secret: str) -> str:
    return _keys(settings).encrypt(secret.encode()).decode()


def unseal(settings: Settings, sealed: str) -> str:
    """InvalidToken: sealed under a key the settings no longer list."""
    return _keys(settings).decrypt(sealed.encode()).decode()


def reseal_all(db: Session, settings: Settings) -> int:
    """Every endpoint's secret sealed again under the first key (deleted endpoints too: nothing stays
    under a key about to be dropped); the caller commits. Returns how many."""
    endpoints = db.scalars(select(WebhookEndpoint).with_for_update()).all()
    for endpoint in endpoints:
        endpoint.secret = _keys(settings).rotate(endpoint.secret.encode()).decode()
    return len(endpoints)
