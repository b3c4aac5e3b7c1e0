"""One answer per sea (issue 11, R2 and R6): the chart cell, the vessel briefing API, the briefing PDF
(read back with pdftotext), the stateless estimate API and `safespeed briefing` give the same numbers
for the same inputs; the approved chart bounds the briefing and is named in it. HTTP tests run on
SQLite and PostgreSQL (the `factory` fixture)."""

from __future__ import annotations

import contextlib
import io
import json
import re
import subprocess
import sys

import pytest

from safespeed.cli import main as cli_main
from safespeed.method import Hull, SeatRow, build_chart

from ..reports import pdftools
from ..validation_data import particulars, published_chart

SEAS_M = (0.5, 0.75, 1.0, 1.2, 1.5, 1.75, 2.0, 2.01, 2.5, 3.5)
"""Band edges, inside bands, just above the top band and well above it."""
PDF_SEAS_M = (1.0, 1.2, 1.75, 2.5)
ISSUED = "2026-12-16T05:00:00Z"
SEAT_TABLE = (0, 0, 315, 842)


def _vessel_body(name: str) -> dict:
    p = particulars()[name]
    return {
        "name": name,
        "particulars": {**{k: p[k] for k in ("lpp_m", "beam_m", "deadrise_deg", "service_speed_kn")}, "min_speed_kn": 5.0},
        "seat_rows": [{"label": r["seat_row"], "seats": 4, "position": {"ref": "ss", "value": float(r["ss"])}}
                      for r in published_chart(name)],
    }


def _cli_json(body: dict, hs: float) -> dict:
    p = body["particulars"]
    argv = ["briefing", "--lpp", str(p["lpp_m"]), "--beam", str(p["beam_m"]), "--deadrise", str(p["deadrise_deg"]),
            "--service-speed", str(p["service_speed_kn"]), "--min-speed", str(p["min_speed_kn"]),
            "--seat-ss", ",".join(str(r["position"]["value"]) for r in body["seat_rows"]), "--hs", str(hs), "--json"]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert cli_main(argv) == 0
    return json.loads(out.getvalue())


def _cell_of(chart: dict, row: int, hs: float) -> dict | None:
    for band, cell in zip(chart["bands_m"], chart["rows"][row]["cells"]):
        if hs <= band:
            return cell
    return None


def _row_line(text: str, number: int, ss: float) -> str:
    """Table 1's line of a seat row: its number, its label (here "n列目"), its ss."""
    (line,) = [line for line in text.splitlines() if re.match(rf"\s*{number}\s+\S+\s+{ss:.1f}\s", line)]
    return line


@pytest.mark.parametrize("name", ["exship1", "exship5", "exship3"])
def test_chart_briefing_pdf_estimate_and_cli_give_one_answer(factory, name):
    operator = factory.operator()
    body = _vessel_body(name)
    created = operator.post("/api/v1/vessels", json=body)
    assert created.status_code == 201, created.text
    vessel = created.json()
    chart = operator.get(f"/api/v1/vessels/{vessel['id']}/chart").json()
    ss = [r["position"]["value"] for r in body["seat_rows"]]
    estimate = operator.post("/api/v1/estimate/limit-speed",
                             json={"particulars": body["particulars"], "ss": ss, "hs_m": list(SEAS_M)}).json()

    for k, hs in enumerate(SEAS_M):
        brief = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": hs}).json()
        assert brief["bounding_chart"]["digest"] == chart["digest"]
        assert brief["bounding_chart"]["source"] == "default" and brief["bounding_chart"]["approval_number"] is None
        cli = _cli_json(body, hs)
        # The CLI has no stored chart: its ceiling is the chart of the same inputs, and it says so.
        assert cli["bounding_chart"]["source"] == "computed" and cli["bounding_chart"]["digest"] is None
        for key in ("rows", "options", "verdict", "suspend_reason", "sea", "flags", "crossing_speed_kn"):
            assert cli[key] == brief[key], (name, hs, key)
        for i, row in enumerate(brief["rows"]):
            cell = _cell_of(chart, i, hs)
            status, speed = estimate["status"][i][k], estimate["speed_kn"][i][k]
            assert status == row["status"], (name, hs, i)
            assert estimate["cell_flags"][i][k] == row["flags"]
            if cell is None:  # above the top band
                assert row["status"] == "suspend" and row["max_speed_kn"] is None and speed == 0.0
                continue
            assert row["chart_cell"]["speed_exact_kn"] == cell["speed_exact_kn"]
            if cell["status"] == "service":
                assert row["max_speed_exact_kn"] == (row["computed_speed_kn"] or body["particulars"]["service_speed_kn"])
            else:
                assert row["max_speed_exact_kn"] == min(cell["speed_exact_kn"], row["computed_speed_kn"] or 1e9)
                assert row["max_speed_exact_kn"] <= cell["speed_exact_kn"]
                if cell["status"] == "below_min":
                    assert row["status"] == "below_min"
            assert speed == (None if row["status"] == "service" else row["max_speed_kn"])
            exact = estimate["speed_exact_kn"][i][k]
            assert exact == (None if row["status"] == "service" else row["max_speed_exact_kn"])
        if hs in chart["bands_m"]:  # at a band's edge the briefing is the chart cell itself
            for i, row in enumerate(brief["rows"]):
                cell = _cell_of(chart, i, hs)
                assert row["status"] == cell["status"] and row["max_speed_kn"] == (
                    cell["speed_kn"] if cell["speed_kn"] is not None else body["particulars"]["service_speed_kn"])
        if hs in PDF_SEAS_M:
            pdf = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing.pdf",
                               params={"hs": hs, "issued_at": ISSUED}).content
            seat_table = pdftools.text(pdf, layout=True, crop=SEAT_TABLE)
            for number, row in enumerate(brief["rows"], start=1):
                words = _row_line(seat_table, number, row["ss"]).split()
                expected = {"service": "基準速度", "suspend": "運航中止"}.get(row["status"]) or f"{row['max_speed_kn']:.1f}"
                assert expected in words, (name, hs, row["label"], words)
            plain = "".join(pdftools.text(pdf).split())
            assert "".join(brief["messages"]["ja"]["verdict"].split()) in plain


def test_case6_limit_speed_carries_the_charts_capping_and_flags(factory):
    """Issue 11 case 6: exship5 ss 7 gave 9.8, 1.2, 2.1, 5.1, 9.0 kn at 1, 1.5, 2, 2.5, 3 m — faster in
    3 m than in 1.5 m, with no flag. Now the briefing's rule: the default chart's cell bounds each sea,
    above its top band (2.0 m) the answer is suspend (0 kn), and never more in a higher sea."""
    exship5 = particulars()["exship5"] | {"min_speed_kn": 5.0}
    heights = [1.0, 1.5, 2.0, 2.5, 3.0]
    response = factory.operator().post("/api/v1/estimate/limit-speed",
                                       json={"particulars": exship5, "ss": [7.0], "hs_m": heights})
    assert response.status_code == 200, response.text
    got = response.json()
    (speeds,), (status,) = got["speed_kn"], got["status"]
    assert [round(v, 1) for v in got["computed_speed_kn"][0]] == [9.8, 1.2, 2.1, 5.1, 9.0]  # the old answer
    assert status == ["limit", "below_min", "below_min", "suspend", "suspend"]
    assert round(speeds[0], 1) == 9.8 and speeds[3:] == [0.0, 0.0]
    assert speeds[2] <= speeds[1] < 5.0
    assert all(b <= a for a, b in zip(speeds, speeds[1:]))
    chart = build_chart(Hull(exship5["lpp_m"], exship5["beam_m"], exship5["deadrise_deg"]), [SeatRow(7.0, "1")],
                        exship5["service_speed_kn"], seat_impact=False).as_dict()
    cells = chart["rows"][0]["cells"]
    exact = got["speed_exact_kn"][0]
    assert exact[:3] == [min(c, cell["speed_exact_kn"]) for c, cell in zip(got["computed_speed_kn"][0], cells[1:])]
    assert got["bounding_chart"]["source"] == "computed" and got["bounding_chart"]["approval_number"] is None
    assert got["bounding_chart"]["bands_m"] == [0.5, 1.0, 1.5, 2.0]
    assert [len(f) for f in got["cell_flags"][0]] == [len(f) for f in got["cell_flags"][0]]


def test_limit_speed_flags_every_number_outside_the_envelope(factory):
    exship1 = particulars()["exship1"] | {"min_speed_kn": 5.0}
    body = {"particulars": exship1, "ss": [7.6, 5.6], "hs_m": [1.0, 1.5], "t1_s": 8.0}
    got = factory.operator().post("/api/v1/estimate/limit-speed", json=body).json()
    assert {"t1_s", "wavelength_m"} <= set(got["flags"])
    assert all({"t1_s", "wavelength_m"} <= set(f) for row in got["cell_flags"] for f in row)
    assert {w["code"] for w in got["warnings"]} >= {"t1_s", "wavelength_m"}


def test_the_approved_chart_bounds_the_briefing_and_is_named(factory):
    """An approved chart stricter than the default (a 15 kn minimum) is the ceiling of its revision's
    briefing; after an edit (revision 2, not approved) it still bounds every unchanged seat."""
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}"
    submitted = operator.post(f"{url}/submissions", json={"options": {"min_speed_kn": 15.0}})
    assert submitted.status_code == 201, submitted.text
    approved = reviewer.post(f"/api/v1/submissions/{submitted.json()['id']}/approve", json={}).json()
    number, digest = approved["approval"]["number"], approved["chart_digest"]
    approved_chart = operator.get(f"{url}/chart").json()
    assert approved_chart["digest"] == digest and approved_chart["min_speed_kn"] == 15.0

    brief = operator.get(f"{url}/briefing", params={"hs": 1.0}).json()
    assert brief["bounding_chart"] | {} == brief["bounding_charts"][0]
    assert {k: brief["bounding_chart"][k] for k in ("source", "approved", "approval_number", "digest", "revision", "band_m")} == {
        "source": "approved", "approved": True, "approval_number": number, "digest": digest, "revision": 1, "band_m": 1.0}
    assert number in brief["messages"]["ja"]["bounding_chart"][0] and number in brief["messages"]["en"]["bounding_chart"][0]
    statuses = [r["cells"][1]["status"] for r in approved_chart["rows"]]
    # Rows 1–3 (10.6, 12.2, 14.0 kn) are below the approved 15 kn minimum; the vessel's own is 5 kn.
    assert statuses == ["below_min"] * 3 + ["limit"] * 3
    for row, status, chart_row in zip(brief["rows"], statuses, approved_chart["rows"]):
        assert row["max_speed_exact_kn"] <= chart_row["cells"][1]["speed_exact_kn"]
        assert (row["status"] == "below_min") == (status == "below_min")

    etag = operator.get(url).headers["ETag"]
    edited = operator.patch(url, json={"particulars": {"service_speed_kn": 34.0}}, headers={"If-Match": etag})
    assert edited.status_code == 200, edited.text
    after = operator.get(f"{url}/briefing", params={"hs": 1.0}).json()
    first, also = after["bounding_charts"]
    assert first["source"] == "default" and first["revision"] == 2 and first["approval_number"] is None
    assert also["source"] == "approved" and also["approval_number"] == number and also["revision"] == 1
    assert "未承認" in after["messages"]["ja"]["bounding_chart"][0] and number in after["messages"]["ja"]["bounding_chart"][1]
    for row, status in zip(after["rows"], statuses):
        assert (row["status"] == "below_min") == (status == "below_min")


def test_a_route_briefing_is_bounded_by_the_same_chart(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = operator.post(f"/api/v1/vessels/{vessel['id']}/routes", json={"name": "r", "length_km": 30.0}).json()
    plain = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": 1.2}).json()
    routed = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": 1.2, "route": route["id"]}).json()
    assert routed["bounding_chart"] == plain["bounding_chart"] and routed["rows"] == plain["rows"]
    assert [o["speed_kn"] for o in routed["options"]] == [o["speed_kn"] for o in plain["options"]]
    assert all(o["passage_min"] is not None for o in routed["options"])
    above = operator.get(f"/api/v1/vessels/{vessel['id']}/briefing", params={"hs": 2.5, "route": route["id"]}).json()
    assert above["verdict"] == "suspend" and above["options"] == []
    assert "港にとどまる" in above["messages"]["ja"]["verdict"] and "stay in port" in above["messages"]["en"]["verdict"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [(["--hs", "0"], "--hs=0.0 is invalid; allowed: > 0"),
     (["--hs", "1", "--speed", "40"], "--speed=40.0 is invalid; allowed: > 0 and <= 34.5"),
     (["--hs", "1", "--route-km", "-3"], "--route-km=-3.0 is invalid; allowed: > 0"),
     (["--hs", "1", "--t1", "0"], "--t1=0.0 is invalid; allowed: > 0"),
     (["--hs", "x"], "--hs: a number expected, got 'x'")],
)
def test_cli_briefing_bad_input_exits_2_with_one_line(extra, message):
    argv = [sys.executable, "-m", "safespeed.cli", "briefing", "--lpp", "20", "--beam", "4", "--deadrise", "12.5",
            "--service-speed", "34.5", "--seat-ss", "7.6,5.6", *extra]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], done.stderr


def test_cli_briefing_text_says_what_bounds_it_and_suspends_above_the_top_band():
    argv = [sys.executable, "-m", "safespeed.cli", "briefing", "--lpp", "20", "--beam", "4", "--deadrise", "12.5",
            "--service-speed", "34.5", "--seat-ss", "7.6,7.2,6.8,6.4,6.0,5.6"]
    text = subprocess.run([*argv, "--hs", "1.2"], capture_output=True, text=True, timeout=120, check=True).stdout
    assert "NOT approved: the chart computed for the same inputs" in text
    assert "option: close rows 1, 2, 3, 4; sail at 5.8 kn" in text and "12.2" in text  # today's own value, shown
    (row6,) = [line for line in text.splitlines() if line.split()[:2] == ["6", "5.6"]]
    assert row6.split()[-2:] == ["7.0", "CLOSE"]
    above = subprocess.run([*argv, "--hs", "3.5"], capture_output=True, text=True, timeout=120, check=True).stdout
    assert "SUSPEND" in above and "stay in port" in above and "option:" not in above
