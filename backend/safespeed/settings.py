"""Service configuration from the environment (prefix SAFESPEED_), e.g. SAFESPEED_DATABASE_URL."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

DEVELOPMENT_SECRET_KEY = "development-only-secret-key-do-not-use-in-production"
# backend/safespeed/settings.py → repository root; right for a source checkout and an editable install.
REPOSITORY_ROOT = Path(__file__).resolve().parents[2]


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="SAFESPEED_", extra="ignore")

    environment: Literal["development", "test", "production"] = "production"
    database_url: str = f"sqlite:///{REPOSITORY_ROOT / 'var' / 'safespeed.db'}"
    secret_key: str = DEVELOPMENT_SECRET_KEY
    migrations_dir: Path = REPOSITORY_ROOT / "migrations"
    public_base_url: str = "http://127.0.0.1:8000"
    """Where the service is reached from outside: the verification links (QR codes) point here."""

    session_cookie_name: str = "safespeed_session"
    session_cookie_secure: bool | None = None
    """None: secure everywhere but in development (plain-http localhost)."""
    session_max_age_s: int = Field(default=12 * 3600, gt=0)

    login_max_failures_per_email: int = Field(default=5, gt=0)
    login_max_failures_per_client: int = Field(default=20, gt=0)
    login_failure_window_s: int = Field(default=15 * 60, gt=0)

    verify_max_requests_per_client: int = Field(default=60, gt=0)
    verify_window_s: int = Field(default=60, gt=0)
    """The public /verify lookup: at most this many per client address and window (a sheet is checked
    once by a person; sequential approval numbers must not be enumerated quickly)."""

    render_max_requests_per_principal: int = Field(default=30, gt=0)
    render_window_s: int = Field(default=60, gt=0)
    """Sheets rendered for one request (estimate/chart.pdf, briefing.pdf, departures.pdf; 0.25-2 s of CPU
    each): at most this many per user or token and window, across app processes."""

    password_hash_time_cost: int = Field(default=3, ge=1)
    password_hash_memory_kib: int = Field(default=65536, ge=8)
    """argon2id cost (the RFC 9106 low-memory profile by default)."""

    database_pool_size: int = Field(default=8, ge=1)
    database_max_overflow: int = Field(default=4, ge=0)
    """PostgreSQL connections per worker process: up to pool size + overflow. Keep workers × both
    under the server's max_connections (or put PgBouncer in between)."""

    max_request_body_bytes: int = Field(default=1_000_000, gt=0)
    max_recording_body_bytes: int = Field(default=65 * 2**20, gt=0)
    """A recording upload (POST /api/v1/vessels/{id}/recordings): the 64 MiB file and its form fields."""
    max_forecast_body_bytes: int = Field(default=51 * 2**20, gt=0)
    """A forecast upload (POST …/routes/{id}/forecast): its files (at most 50 MB together, a run's GRIB2
    steps one to a file) and its form fields."""
    recording_quota_bytes: int = Field(default=10 * 2**30, gt=0)
    """What an organisation's recordings may take in all, counted as uploaded (10 GiB: ~170 of the largest)."""
    forwarded_allow_ips: str = "127.0.0.1"
    """Proxies trusted for X-Forwarded-Proto/-For (comma-separated IPs/CIDRs, "*" = any; empty = none)."""
    demo_password: str | None = None

    # Events out (safespeed/events/): the delivery worker in each app process, and the webhooks.
    events_worker_enabled: bool = True
    """Run a delivery worker inside each app process (off: run `safespeed deliver-events` instead)."""
    events_worker_poll_s: float = Field(default=1.0, gt=0, le=300)
    webhook_timeout_s: float = Field(default=10.0, gt=0, le=60)
    """The hard deadline of one delivery attempt, over all of it: resolving the host, connecting (5 s at
    most), TLS, sending, the answer's headers and the bit of its body read."""
    webhook_concurrency: int = Field(default=32, ge=1, le=256)
    """Attempts in flight at once in one delivery worker."""
    webhook_concurrency_per_endpoint: int = Field(default=4, ge=1, le=64)
    webhook_concurrency_per_organisation: int = Field(default=8, ge=1, le=256)
    """Attempts in flight at once to one endpoint, and to one organisation's endpoints, over all workers:
    a slow receiver holds no more slots than these, whatever its backlog."""
    webhook_retry_base_s: float = Field(default=10.0, gt=0)
    webhook_retry_max_s: float = Field(default=6 * 3600.0, gt=0)
    webhook_max_attempts: int = Field(default=15, ge=1)
    """After this many failed attempts a delivery is given up ("failed"; "send again" queues it anew)."""
    webhook_disable_after_failures: int = Field(default=20, ge=1)
    webhook_disable_after_s: float = Field(default=24 * 3600.0, ge=0)
    """An endpoint is disabled when its run of consecutive failed attempts is this long in count and in time."""
    webhook_max_endpoints_per_organisation: int = Field(default=25, ge=1, le=1000)
    """Live webhook endpoints an organisation may have (each event is a delivery to each of them)."""
    webhook_secret_keys: str = ""
    """Fernet keys (comma-separated) sealing the webhook signing secrets at rest: the first seals, all
    unseal, and one derived from secret_key is always the last (events/sealing.py; rotation: docs/deploy.md)."""
    webhook_allow_private_networks: bool = False
    """Allow webhook URLs to localhost and non-public addresses (development, tests, a closed network)."""
    forecast_max_age_h: float = Field(default=12.0, gt=0)
    """A forecast issued longer ago than this is refused, never used (upload and planner alike)."""
    forecast_grib2_dir: Path | None = None
    """GRIB2 drop directory: an organisation's files go in <dir>/<organisation id>/. None: uploads only."""
    forecast_open_meteo_url: str | None = None
    """Base URL of an Open-Meteo Marine service (…/v1/marine is appended). None: no forecast is fetched."""
    forecast_fetch_timeout_s: float = Field(default=10.0, gt=0)

    @model_validator(mode="after")
    def _refuse_default_secret(self) -> Settings:
        if self.environment != "development" and self.secret_key == DEVELOPMENT_SECRET_KEY:
            raise ValueError("SAFESPEED_SECRET_KEY must be set outside development (SAFESPEED_ENVIRONMENT=development)")
        if self.environment != "development" and len(self.secret_key) < 32:
            raise ValueError("SAFESPEED_SECRET_KEY must be at least 32 characters")
        return self

    @model_validator(mode="after")
    def _check_webhook_secret_keys(self) -> Settings:
        from cryptography.fernet import Fernet

        for key in filter(None, (k.strip() for k in self.webhook_secret_keys.split(","))):
            try:
                Fernet(key)
            except ValueError:
                raise ValueError(
                    "SAFESPEED_WEBHOOK_SECRET_KEYS: each key must be a Fernet key (32 url-safe base64-encoded bytes)"
                ) from None
        return self

    @property
    def cookie_secure(self) -> bool:
        if self.session_cookie_secure is not None:
            return self.session_cookie_secure
        return self.environment != "development"

    @property
    def is_sqlite(self) -> bool:
        return self.database_url.startswith("sqlite")


@lru_cache
def get_settings() -> Settings:
    return Settings()
