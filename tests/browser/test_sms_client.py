"""docs/examples/sms_client.py, a safety-management system's script, run with the Python client
generated from the live server's own /api/v1/openapi.json against that server (issue 25 item 5): the
fleet, a chart, today's briefing, the events feed and an approval number verified."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.conftest import exship1_vessel_body
from tests.frontend.generators import GENERATORS_PYTHON, generate_python_client

from .conftest import DEMO_PASSWORD, OPERATOR, REVIEWER, Server, _serve

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "docs" / "examples" / "sms_client.py"


@pytest.fixture(scope="module")
def own_server(tmp_path_factory) -> Iterator[Server]:
    """A server of this module's own: the vessel approved here stays out of the shared demo data."""
    tmp = tmp_path_factory.mktemp("sms-server")
    yield from _serve(tmp, f"sqlite:///{tmp / 'safespeed.db'}")


def _logged_in(server: Server, email: str) -> httpx.Client:
    client = httpx.Client(base_url=f"{server.url}/api/v1", timeout=60)
    answer = client.post("/auth/login", json={"email": email, "password": DEMO_PASSWORD})
    assert answer.status_code == 200, answer.text
    client.headers["X-CSRF-Token"] = answer.json()["csrf_token"]
    return client


def test_the_example_script_runs_with_the_generated_client(own_server, tmp_path):
    operator, reviewer = _logged_in(own_server, OPERATOR), _logged_in(own_server, REVIEWER)
    try:
        vessel = operator.post("/vessels", json=exship1_vessel_body(name="SMS 検証船")).json()
        submission = operator.post(f"/vessels/{vessel['id']}/submissions", json={})
        assert submission.status_code == 201, submission.text
        approved = reviewer.post(f"/submissions/{submission.json()['id']}/approve", json={})
        assert approved.status_code == 200, approved.text
        number = approved.json()["approval"]["number"]
        token = operator.post("/tokens", json={"name": "安全管理システム", "role": "viewer"}).json()["token"]
        document = tmp_path / "openapi.json"
        document.write_bytes(operator.get("/openapi.json").content)
    finally:
        operator.close()
        reviewer.close()
    made = generate_python_client(document, tmp_path / "client")
    assert made.returncode == 0, made.stdout + made.stderr
    env = {**os.environ, "SAFESPEED_URL": own_server.url, "SAFESPEED_TOKEN": token,
           "PYTHONPATH": str(tmp_path / "client")}
    ran = subprocess.run([str(GENERATORS_PYTHON), str(EXAMPLE), number], env=env, capture_output=True, text=True,
                         timeout=300)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    out = ran.stdout
    assert "SMS 検証船: chart" in out and "Demo Ferry 1: chart" in out
    # the typed rows and cells print what the chart's JSON says
    chart = httpx.get(f"{own_server.url}/api/v1/vessels/{vessel['id']}/chart", timeout=60,
                      headers={"Authorization": f"Bearer {token}"}).json()
    first = chart["rows"][0]
    cells = ", ".join(c["status"] if c["speed_kn"] is None else f"{c['status']} {c['speed_kn']} kn"
                      for c in first["cells"])
    assert f"  row {first['label']} (ss {first['ss']}): {cells}" in out
    assert "today at 1.5 m / 5.0 s:" in out and "event submission.approved" in out
    assert f"approval {number}: valid" in out
