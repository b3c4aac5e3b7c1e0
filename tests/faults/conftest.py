"""Real processes for the fault tests: a private PostgreSQL cluster (initdb into a temporary
directory, its own port and socket directory, so that stopping it never touches the machine's shared
server on 5432) and uvicorn subprocesses serving the app on a free loopback port."""

from __future__ import annotations

import glob
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.conftest import TEST_SECRET_KEY

REPOSITORY = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _pg_bin(name: str) -> str:
    found = sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))
    if not found:
        pytest.fail(f"PostgreSQL server binaries ({name}) are not installed", pytrace=False)
    return found[-1]


def _as_postgres(args: list[str]) -> list[str]:
    # The server refuses to run as root; the Debian packages provide the postgres user for it.
    return ["runuser", "-u", "postgres", "--", *args] if os.geteuid() == 0 else args


class PrivatePostgres:
    """A throw-away cluster that tests may stop and start at will."""

    def __init__(self) -> None:
        self.root = Path(tempfile.mkdtemp(prefix="safespeed-pg-"))
        self.data = self.root / "data"
        self.port = free_port()
        if os.geteuid() == 0:
            shutil.chown(self.root, "postgres")
        subprocess.run(
            _as_postgres([_pg_bin("initdb"), "-D", str(self.data), "-U", "postgres", "-A", "trust", "-E", "UTF8", "--no-sync"]),
            check=True, capture_output=True, timeout=120,
        )

    @property
    def url(self) -> str:
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/postgres"

    def start(self) -> None:
        options = f"-p {self.port} -k {self.root} -c listen_addresses=127.0.0.1"
        subprocess.run(
            _as_postgres([_pg_bin("pg_ctl"), "-D", str(self.data), "-o", options, "-l", str(self.root / "log"), "-w", "-t", "60", "start"]),
            check=True, capture_output=True, timeout=90,
        )

    def stop(self) -> None:
        subprocess.run(_as_postgres([_pg_bin("pg_ctl"), "-D", str(self.data), "-m", "fast", "-w", "stop"]),
                       check=True, capture_output=True, timeout=90)

    def running(self) -> bool:
        status = subprocess.run(_as_postgres([_pg_bin("pg_ctl"), "-D", str(self.data), "status"]), capture_output=True)
        return status.returncode == 0

    def destroy(self) -> None:
        if self.running():
            self.stop()
        shutil.rmtree(self.root, ignore_errors=True)


@pytest.fixture(scope="session")
def private_postgres() -> Iterator[PrivatePostgres]:
    cluster = PrivatePostgres()
    cluster.start()
    yield cluster
    cluster.destroy()


@pytest.fixture
def fresh_database(private_postgres) -> Iterator[str]:
    """A new migrated database in the private cluster (which is started if a test left it stopped)."""
    import uuid

    from sqlalchemy import create_engine, text
    from sqlalchemy.pool import NullPool

    from safespeed.db import migrate
    from tests.conftest import service_settings

    if not private_postgres.running():
        private_postgres.start()
    name = f"faults_{uuid.uuid4().hex[:10]}"
    # NullPool: a test may restart the cluster, which would leave a pooled connection dead.
    admin = create_engine(private_postgres.url, isolation_level="AUTOCOMMIT", poolclass=NullPool)
    with admin.connect() as connection:
        connection.execute(text(f'CREATE DATABASE "{name}"'))
    url = private_postgres.url.rsplit("/", 1)[0] + f"/{name}"
    migrate(service_settings(url))
    yield url
    if not private_postgres.running():
        private_postgres.start()
    with admin.connect() as connection:
        connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
    admin.dispose()


class Server:
    """`uvicorn safespeed.app:create_app` in its own process group, on a free loopback port."""

    def __init__(self, database_url: str, workers: int = 1, log_path: Path | None = None) -> None:
        self.database_url = database_url
        self.workers = workers
        self.port = free_port()
        self.base_url = f"http://127.0.0.1:{self.port}"
        self.log_path = log_path or Path(tempfile.mkstemp(prefix="uvicorn-", suffix=".log")[1])
        self.process: subprocess.Popen | None = None

    def start(self, timeout_s: float = 90.0) -> None:
        env = {
            **os.environ,
            "SAFESPEED_DATABASE_URL": self.database_url,
            "SAFESPEED_ENVIRONMENT": "test",
            "SAFESPEED_SECRET_KEY": TEST_SECRET_KEY,
            "SAFESPEED_SESSION_COOKIE_SECURE": "false",
        }
        command = [sys.executable, "-m", "uvicorn", "safespeed.app:create_app", "--factory", "--host", "127.0.0.1",
                   "--port", str(self.port), "--workers", str(self.workers), "--log-level", "info"]
        with open(self.log_path, "ab") as log:
            self.process = subprocess.Popen(command, cwd=REPOSITORY, env=env, stdout=log, stderr=subprocess.STDOUT,
                                            start_new_session=True)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"uvicorn exited with {self.process.returncode}:\n{self.log()}")
            try:
                # ready: the database answers, and the chart engine's and renderer's processes are loaded
                if httpx.get(f"{self.base_url}/readyz", timeout=1).status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.1)
        raise RuntimeError(f"uvicorn did not come up in {timeout_s} s:\n{self.log()}")

    def kill9(self) -> None:
        """SIGKILL to the whole group (master and workers): a crash, with no shutdown of any kind."""
        os.killpg(self.process.pid, signal.SIGKILL)
        self.process.wait(timeout=10)

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=10)

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")


@pytest.fixture
def servers() -> Iterator[list[Server]]:
    """Servers a test starts are stopped afterwards, whatever happened."""
    started: list[Server] = []
    yield started
    for server in started:
        server.stop()


def seed_token(database_url: str, role: str = "editor") -> str:
    """An operator organisation and a bearer token for it, written straight to the database."""
    import uuid

    from safespeed.accounts.service import create_organisation, create_token
    from safespeed.db import make_engine, make_session_factory

    engine = make_engine(database_url)
    try:
        with make_session_factory(engine)() as db:
            org = create_organisation(db, f"Fault Ferry {uuid.uuid4().hex[:6]}", "operator")
            _, secret = create_token(db, None, org, "fault tests", role)
            db.commit()
    finally:
        engine.dispose()
    return secret
