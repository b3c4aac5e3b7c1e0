"""Re-issuing every current revision's chart in engine batches (after an engine update)."""

from __future__ import annotations

import json
import uuid

import pytest
from sqlalchemy import select

from safespeed.method import Hull, SeatRow, build_chart
from safespeed.vessels.models import ChartRecord, VesselRevision
from safespeed.vessels.stored_charts import reissue_charts
from tests.service.test_cli import cli  # noqa: F401  (the real-database CLI fixture)


def test_reissue_makes_the_missing_default_charts_once(factory, db):
    operator = factory.operator()
    vessels = [factory.vessel(operator, name=f"Ferry {i}") for i in range(3)]
    edited = operator.patch(f"/api/v1/vessels/{vessels[0]['id']}", json={"particulars": {"service_speed_kn": 30.0}},
                            headers={"If-Match": operator.get(f"/api/v1/vessels/{vessels[0]['id']}").headers["ETag"]})
    assert edited.status_code == 200
    before = db.scalar(select(ChartRecord.id).limit(1))
    made = reissue_charts(db)
    assert made >= 3 and reissue_charts(db) == 0  # idempotent
    for vessel in vessels:
        chart = operator.get(f"/api/v1/vessels/{vessel['id']}/chart").json()
        # The API serves the re-issued record for the current revision, and its numbers are the engine's.
        revision = chart["inputs"]["vessel"]["revision"]
        assert revision == (2 if vessel is vessels[0] else 1)
        particulars = chart["inputs"]["particulars"]
        single = build_chart(
            Hull(particulars["lpp_m"], particulars["beam_m"], particulars["deadrise_deg"]),
            [SeatRow(r["ss"], r["label"]) for r in chart["inputs"]["seat_rows"]],
            particulars["service_speed_kn"], min_speed_kn=particulars["min_speed_kn"],
        ).as_dict()
        for got, want in zip(chart["rows"], single["rows"], strict=True):
            for a, b in zip(got["cells"], want["cells"], strict=True):
                assert (a["status"], a["speed_kn"]) == (b["status"], b["speed_kn"])
                if b["speed_exact_kn"] is not None:
                    assert a["speed_exact_kn"] == pytest.approx(b["speed_exact_kn"], abs=1e-7)
    stored = db.scalars(select(ChartRecord)).all()
    assert len({(c.revision_id, c.options_key, c.engine_version) for c in stored}) == len(stored)
    assert all(json.loads(c.result_json)["engine_version"] == c.engine_version for c in stored)
    assert before is None or before in {c.id for c in stored}


def test_reissue_cli_on_a_real_database(cli):
    """`safespeed reissue-charts` against a committed database (the demo vessel), twice."""
    assert cli("migrate")[0] == 0
    assert cli("seed-demo")[0] == 0
    code, out, _ = cli("reissue-charts")
    assert code == 0 and out.startswith("charts issued: 1 ")
    code, out, _ = cli("reissue-charts")
    assert code == 0 and out.startswith("charts issued: 0 ")


def _issue_as_an_older_engine(monkeypatch, db, make_charts) -> None:
    """Stores charts as the previous engine did: same code, an older engine_version."""
    import safespeed.method.chart as chart_module
    import safespeed.vessels.stored_charts as stored_charts

    with monkeypatch.context() as m:
        m.setattr(chart_module, "ENGINE_VERSION", "0.1.0+older")
        m.setattr(stored_charts, "engine_version", "0.1.0+older")
        make_charts()
        db.commit()


def test_reissue_issues_charts_of_an_older_engine_and_never_touches_submitted_or_approved(factory, db, monkeypatch):
    from safespeed.engine_identity import ENGINE_VERSION

    operator, reviewer = factory.operator(), factory.reviewer()
    holder = {}

    def make_charts():
        holder["draft"] = factory.vessel(operator, name="Draft ferry")
        holder["approved"], _ = factory.approved_vessel(operator, reviewer)
        holder["submitted"] = factory.vessel(operator, name="Submitted ferry")
        sub = operator.post(f"/api/v1/vessels/{holder['submitted']['id']}/submissions", json={})
        assert sub.status_code == 201, sub.text
        for key in ("draft", "approved", "submitted"):
            assert operator.get(f"/api/v1/vessels/{holder[key]['id']}/chart").status_code == 200

    _issue_as_an_older_engine(monkeypatch, db, make_charts)
    old = {(c.id, c.revision_id, c.digest, c.result_json) for c in db.scalars(select(ChartRecord)).all()}
    assert old and all(json.loads(r)["engine_version"] == "0.1.0+older" for *_, r in old)
    progress = []
    made = reissue_charts(db, lambda done, total: progress.append((done, total)))
    assert made == 1 and progress == [(0, 1), (1, 1)]  # the draft only
    stored = db.scalars(select(ChartRecord)).all()
    # The older charts are all still there, byte for byte; the one new chart is this engine's.
    assert old <= {(c.id, c.revision_id, c.digest, c.result_json) for c in stored}
    new = [c for c in stored if c.engine_version == ENGINE_VERSION]
    assert len(new) == 1
    draft_revision = db.scalar(select(VesselRevision).where(VesselRevision.vessel_id == uuid.UUID(holder["draft"]["id"])))
    assert new[0].revision_id == draft_revision.id and json.loads(new[0].result_json)["engine_version"] == ENGINE_VERSION
    assert reissue_charts(db) == 0


def test_reissue_cli_shows_a_progress_bar_on_a_terminal_only(cli):
    import os
    import pty
    import subprocess
    import sys
    from pathlib import Path

    assert cli("migrate")[0] == 0 and cli("seed-demo")[0] == 0
    safespeed = str(Path(sys.executable).with_name("safespeed"))
    env = os.environ | {"SAFESPEED_DATABASE_URL": cli.database_url}
    leader, follower = pty.openpty()
    try:
        process = subprocess.run([safespeed, "reissue-charts"], stdout=follower, stderr=subprocess.PIPE, env=env,
                                 timeout=120)
        os.close(follower)
        follower = None
        shown = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:
                break
            if not chunk:
                break
            shown += chunk
    finally:
        os.close(leader)
        if follower is not None:
            os.close(follower)
    assert process.returncode == 0, process.stderr
    text = shown.decode()
    assert "\r[##############################] 1/1 charts" in text and "charts issued: 1 " in text
    piped = subprocess.run([safespeed, "reissue-charts"], capture_output=True, text=True, env=env, timeout=120)
    assert piped.returncode == 0 and piped.stdout.startswith("charts issued: 0 ") and "[" not in piped.stdout
