"""The real server on a fresh SQLite database, and Debian's Chromium driven by Playwright.

`playwright install` cannot download browsers here, so the system Chromium is launched directly
with the flags that keep it off the (closed) network."""

from __future__ import annotations

import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.request
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import pytest
from playwright.sync_api import expect

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts"
APP_INDEX = ROOT / "backend" / "safespeed" / "static" / "app" / "index.html"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
DEMO_PASSWORD = "browser-test-" + secrets.token_hex(6)
OPERATOR = "operator@demo.example"
REVIEWER = "reviewer@jci.example"


@dataclass
class Server:
    url: str
    log: Path


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _cli(env: dict[str, str], *args: str) -> None:
    result = subprocess.run([sys.executable, "-m", "safespeed.cli", *args], env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, f"safespeed {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}"


@pytest.fixture(scope="session")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    tmp = tmp_path_factory.mktemp("server")
    yield from _serve(tmp, f"sqlite:///{tmp / 'safespeed.db'}")


@pytest.fixture(scope="session")
def pg_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """The same server on a private PostgreSQL database (tests/conftest.py's helper)."""
    from tests.conftest import private_postgres_database

    with private_postgres_database() as url:
        yield from _serve(tmp_path_factory.mktemp("pg-server"), url)


def _serve(tmp: Path, database_url: str) -> Iterator[Server]:
    if not APP_INDEX.is_file():
        pytest.fail(f"{APP_INDEX} missing: build the browser app with `make install`")
    port = _free_port()
    url = f"http://127.0.0.1:{port}"
    env = {
        **os.environ,
        "SAFESPEED_DATABASE_URL": database_url,
        "SAFESPEED_ENVIRONMENT": "test",
        "SAFESPEED_SECRET_KEY": secrets.token_hex(32),
        # plain http on loopback: the session cookie cannot be Secure here
        "SAFESPEED_SESSION_COOKIE_SECURE": "false",
        "SAFESPEED_DEMO_PASSWORD": DEMO_PASSWORD,
        "SAFESPEED_PUBLIC_BASE_URL": url,
        # test_webhooks.py: a receiver on loopback, fast retries, and an endpoint stopped after two failures
        "SAFESPEED_WEBHOOK_ALLOW_PRIVATE_NETWORKS": "true",
        "SAFESPEED_EVENTS_WORKER_POLL_S": "0.2",
        "SAFESPEED_WEBHOOK_RETRY_BASE_S": "0.1",
        "SAFESPEED_WEBHOOK_DISABLE_AFTER_FAILURES": "2",
        "SAFESPEED_WEBHOOK_DISABLE_AFTER_S": "0",
    }
    _cli(env, "migrate")
    _cli(env, "seed-demo")
    log = tmp / "server.log"
    with log.open("w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "uvicorn", "safespeed.app:create_app", "--factory", "--host", "127.0.0.1", "--port", str(port)],
            env=env, stdout=out, stderr=subprocess.STDOUT,
        )
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"{url}/readyz", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"server did not start:\n{log.read_text()}")
            time.sleep(0.2)
        yield Server(url, log)
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} missing: scripts/install-system-deps.sh installs Debian's chromium")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def context(browser):
    # The app's service worker (frontend/public/sw.js) answers its requests before Playwright's routes can:
    # blocked here, and allowed in the offline test's own context.
    ctx = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True, locale="ja-JP",
                              service_workers="block")
    # Generous: the suite shares two cores with everything else `make test` runs.
    ctx.set_default_timeout(45_000)
    expect.set_options(timeout=30_000)
    yield ctx
    ctx.close()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    if report.when == "call":
        item.browser_failed = report.failed
    return report


@pytest.fixture
def page(context, request):
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    yield pg
    if getattr(request.node, "browser_failed", False):
        shot(pg, f"FAILED-{request.node.name}")
    assert not errors, f"uncaught errors in the page: {errors}"


def shot(page, name: str, full_page: bool = True) -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=full_page)
    return path


def login(page, server: Server, email: str) -> None:
    page.goto(f"{server.url}/login")
    page.fill("#f-email", email)
    page.fill("#f-password", DEMO_PASSWORD)
    page.click("[data-testid=login]")
    page.wait_for_selector("[data-testid=who]")


def logout(page) -> None:
    page.click("[data-testid=logout]")
    page.wait_for_selector("[data-testid=login]")
