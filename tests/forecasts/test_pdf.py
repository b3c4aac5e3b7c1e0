"""The departures sheet: one A4 page, read back with pdftotext, the chart's colours sampled on the
raster, the same bytes for the same forecast and start."""

from __future__ import annotations

import datetime as dt

import pytest

from safespeed.reports.render import STATUS_COLOURS

from ..reports import pdftools
from .makers import csv_forecast, now_hour
from .test_api import _route, _upload


def test_departures_pdf_read_back(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"], timetable=["07:00", "12:00", "16:30"])
    issued = now_hour() - dt.timedelta(hours=2)
    data = csv_forecast(issued, 60, lambda k: 0.3 + 0.04 * k, lambda k: 4.0 + 0.03 * k, lambda k: 135.0, issued_at=issued)
    assert _upload(operator, vessel["id"], route["id"], data).status_code == 201
    start = now_hour()
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures.pdf"
    response = operator.get(url, params={"from": start.isoformat(), "hours": 48})
    assert response.status_code == 200 and response.headers["content-type"] == "application/pdf"
    pdf = response.content
    assert pdftools.info(pdf)["Pages"] == "1"
    text = pdftools.text(pdf)
    plain = "".join(text.split())
    jst = dt.timezone(dt.timedelta(hours=9))
    assert "出航判断表" in text and "Exship One" in text and "upload:forecast.csv" in text
    assert issued.astimezone(jst).strftime("%Y-%m-%d%H:%M") in plain  # the forecast's issue time
    assert "2.0時間（計画開始時点）" in plain  # its age
    plan = operator.get(url.replace(".pdf", ""), params={"from": start.isoformat(), "hours": 48}).json()
    for d in plan["departures"]:
        assert dt.datetime.fromisoformat(d["departure_at"]).astimezone(jst).strftime("%m-%d%H:%M") in plain
    assert "運航中止" in text or "座席制限" in text
    assert not any(word in text for word in ("SUSPEND", "Departure planner"))  # no English in the Japanese sheet
    # Reproducible: the same forecast and start give the same bytes; English reads in English.
    assert operator.get(url, params={"from": start.isoformat(), "hours": 48}).content == pdf
    english = pdftools.text(operator.get(url, params={"from": start.isoformat(), "hours": 48, "lang": "en"}).content)
    assert "Departure planner" in english and "出航" not in english
    # The chart's colours are on the page.
    raster = pdftools.raster(pdf)
    colours = {raster.rgb(x, y) for x in range(0, raster.width, 3) for y in range(0, raster.height, 3)}
    for name in ("green", "orange", "yellow"):
        hex_colour = STATUS_COLOURS[name].lstrip("#")
        assert tuple(int(hex_colour[i:i + 2], 16) for i in (0, 2, 4)) in colours


def test_departures_pdf_says_how_t1_came_from_the_forecast_period(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"], timetable=["07:00", "16:30"])
    issued = now_hour() - dt.timedelta(hours=1)
    # A forecast giving the peak period: T1 is 0.77–0.83 Tp, and the sheet says which.
    lines = [f"# issued_at: {issued.isoformat()}", "time,H1/3,tp_s"]
    lines += [f"{(issued + dt.timedelta(hours=k)).isoformat()},{0.6 + 0.02 * k:.2f},6.5" for k in range(60)]
    assert _upload(operator, vessel["id"], route["id"], ("\n".join(lines) + "\n").encode()).status_code == 201
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures"
    params = {"from": now_hour().isoformat(), "hours": 48}
    plan = operator.get(url, params=params).json()
    texts = {d["sea"]["t1_from"]["text"]["en"] for d in plan["departures"]}
    assert texts <= {"T1 from Tp × 0.77 (peak period)", "T1 from Tp × 0.83 (peak period)"} and texts
    for d in plan["departures"]:
        assert d["sea"]["t1_s"] == pytest.approx(d["sea"]["t1_from"]["factor"] * 6.5, abs=1e-9)
    pdf = operator.get(url + ".pdf", params=params).content
    assert pdftools.info(pdf)["Pages"] == "1"
    plain = "".join(pdftools.text(pdf).split())
    assert "平均周期の求め方" in plain and "（ピーク周期）—CSVTp" in plain
    assert any("".join(t.split()) in plain for t in ("T1=Tp×0.77（ピーク周期）", "T1=Tp×0.83（ピーク周期）"))
    english = "".join(pdftools.text(operator.get(url + ".pdf", params={**params, "lang": "en"}).content).split())
    assert "T1from" in english and any(t in english for t in ("T1fromTp×0.77(peakperiod)", "T1fromTp×0.83(peakperiod)"))
