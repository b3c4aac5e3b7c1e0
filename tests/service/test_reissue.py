"""Re-issuing every current revision's chart in engine batches (after an engine update)."""

from __future__ import annotations

import json

import pytest
from sqlalchemy import select

from safespeed.method import Hull, SeatRow, build_chart
from safespeed.vessels.models import ChartRecord
from safespeed.vessels.service import reissue_charts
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
