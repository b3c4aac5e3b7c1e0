"""An address with accounts in two organisations (issue 26 item 11: no cross-organisation address
oracle, so an admin may add any address): the login screen asks which organisation only when the
password opens both, in Japanese, and logs into the one named."""

from __future__ import annotations

from typing import Iterator

import httpx
import pytest
from playwright.sync_api import expect

from .conftest import DEMO_PASSWORD, OPERATOR, REVIEWER, Server, _serve, shot


@pytest.fixture(scope="module")
def own_server(tmp_path_factory) -> Iterator[Server]:
    """A server of this module's own: the shared demo's reviewer must stay one account."""
    tmp = tmp_path_factory.mktemp("login-server")
    yield from _serve(tmp, f"sqlite:///{tmp / 'safespeed.db'}")


def test_the_login_asks_for_the_organisation_only_when_the_password_opens_two(own_server, page):
    admin = httpx.Client(base_url=f"{own_server.url}/api/v1", timeout=60)
    try:
        logged = admin.post("/auth/login", json={"email": OPERATOR, "password": DEMO_PASSWORD})
        admin.headers["X-CSRF-Token"] = logged.json()["csrf_token"]
        # The operator's admin adds the inspector's reviewer address, with the same password.
        added = admin.post("/users", json={"email": REVIEWER, "password": DEMO_PASSWORD, "role": "viewer"})
        assert added.status_code == 201, added.text
    finally:
        admin.close()
    page.goto(f"{own_server.url}/login")
    page.fill("#f-email", REVIEWER)
    page.fill("#f-password", DEMO_PASSWORD)
    page.click("[data-testid=login]")
    expect(page.locator(".banner-error")).to_contain_text("複数の組織のアカウントに一致します")
    expect(page.locator("label[for=f-organisation]")).to_have_text("所属組織名")
    shot(page, "login-which-organisation")
    page.fill("#f-organisation", "JCI")
    page.click("[data-testid=login]")
    page.wait_for_selector("[data-testid=who]")
    me = page.evaluate("() => fetch('/api/v1/me').then(r => r.json())")
    assert me["organisation"]["name"] == "JCI" and me["role"] == "reviewer"
