"""The service commands of `safespeed`, against a real (committed) database on both backends."""

from __future__ import annotations

import io
import sys

import pytest
from fastapi.testclient import TestClient

from safespeed.app import create_app
from safespeed.cli import main
from tests.conftest import TEST_SECRET_KEY, service_settings


@pytest.fixture
def cli(monkeypatch, capsys, empty_database_url):
    monkeypatch.setenv("SAFESPEED_DATABASE_URL", empty_database_url)
    monkeypatch.setenv("SAFESPEED_ENVIRONMENT", "test")
    monkeypatch.setenv("SAFESPEED_SECRET_KEY", TEST_SECRET_KEY)
    monkeypatch.setenv("SAFESPEED_DEMO_PASSWORD", "a demo password")
    monkeypatch.setenv("SAFESPEED_PASSWORD_HASH_TIME_COST", "1")
    monkeypatch.setenv("SAFESPEED_PASSWORD_HASH_MEMORY_KIB", "1024")

    def run(*args: str, stdin: str = "") -> tuple[int, str, str]:
        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
        code = main(list(args))
        out, err = capsys.readouterr()
        return code, out, err

    run.database_url = empty_database_url
    return run


def test_migrate_create_org_user_token_and_use_them(cli):
    assert cli("migrate")[0] == 0
    assert cli("migrate")[0] == 0  # idempotent
    assert cli("create-org", "--name", "Seto Ferry", "--kind", "operator")[0] == 0
    code, _, err = cli("create-org", "--name", "Seto Ferry", "--kind", "operator")
    assert code == 2 and "exists" in err

    code, out, _ = cli("create-user", "--org", "Seto Ferry", "--email", "captain@seto.example", "--role", "editor",
                       "--password-stdin", stdin="a long enough password\n")
    assert code == 0 and "captain@seto.example" in out
    code, _, err = cli("create-user", "--org", "Seto Ferry", "--email", "x@seto.example", "--role", "editor")
    assert code == 2 and "--password-stdin" in err
    code, _, err = cli("create-user", "--org", "Seto Ferry", "--email", "r@seto.example", "--role", "reviewer",
                       "--password-stdin", stdin="a long enough password\n")
    assert code == 2 and "role" in err
    code, _, err = cli("create-user", "--org", "Nobody", "--email", "n@x.example", "--role", "editor", "--password-stdin", stdin="pw pw pw pw pw\n")
    assert code == 2 and "organisation" in err

    code, out, err = cli("create-token", "--org", "Seto Ferry", "--name", "SMS")
    token = out.strip()
    assert code == 0 and token.startswith("sst_") and "once" in err

    with TestClient(create_app(service_settings(cli.database_url))) as client:
        assert client.get("/api/v1/me", headers={"Authorization": f"Bearer {token}"}).json()["organisation"]["name"] == "Seto Ferry"
        login = client.post("/api/v1/auth/login", json={"email": "captain@seto.example", "password": "a long enough password"})
        assert login.status_code == 200 and login.json()["user"]["role"] == "editor"


def test_seed_demo_is_idempotent(cli):
    assert cli("migrate")[0] == 0
    code, out, _ = cli("seed-demo")
    assert code == 0 and "operator@demo.example" in out and "reviewer@jci.example" in out and "a demo password" in out
    assert cli("seed-demo")[0] == 0
    with TestClient(create_app(service_settings(cli.database_url))) as client:
        login = client.post("/api/v1/auth/login", json={"email": "operator@demo.example", "password": "a demo password"})
        assert login.status_code == 200
        vessels = client.get("/api/v1/vessels").json()
        assert vessels["total"] == 1
        vessel = vessels["items"][0]
        assert vessel["current_revision"]["particulars"]["lpp_m"] == 20.0
        assert [r["ss"] for r in vessel["current_revision"]["seat_rows"]] == [7.6, 7.2, 6.8, 6.4, 6.0, 5.6]
        reviewer = client.post("/api/v1/auth/login", json={"email": "reviewer@jci.example", "password": "a demo password"})
        organisation = reviewer.json()["user"]["organisation"]
        assert organisation == {"id": organisation["id"], "name": "JCI", "kind": "inspector", "time_zone": "Asia/Tokyo",
                                    "yellow_rule": "close"}


def test_seed_demo_needs_a_password_outside_development(cli, monkeypatch):
    monkeypatch.delenv("SAFESPEED_DEMO_PASSWORD")
    assert cli("migrate")[0] == 0
    code, _, err = cli("seed-demo")
    assert code == 2 and "SAFESPEED_DEMO_PASSWORD" in err


def test_serve_refuses_the_default_secret_key_outside_development(monkeypatch, capsys):
    monkeypatch.setenv("SAFESPEED_ENVIRONMENT", "production")
    monkeypatch.delenv("SAFESPEED_SECRET_KEY", raising=False)
    assert main(["serve", "--port", "1"]) == 2
    assert "SAFESPEED_SECRET_KEY must be set" in capsys.readouterr().err
