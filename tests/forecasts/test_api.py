"""The forecast upload and the departure planner over HTTP, on SQLite and PostgreSQL: every departure's
rows are the vessel briefing's rows for that departure's sea (so the approved chart bounds them too);
stale and malformed forecasts are refused and nothing is stored; tenancy and roles as for routes."""

from __future__ import annotations

import datetime as dt
import http.server
import json
import threading
from urllib.parse import parse_qs, urlparse

import pytest

from .gribgen import grib2_forecast
from .makers import WAYPOINTS, csv_forecast, now_hour, open_meteo_response

ROUTE = {"name": "Satsuma offshore", "length_km": 29.0,
         "waypoints": [{"lat": lat, "lon": lon} for lat, lon in WAYPOINTS]}


def _route(client, vessel_id, **overrides):
    response = client.post(f"/api/v1/vessels/{vessel_id}/routes", json={**ROUTE, **overrides})
    assert response.status_code == 201, response.text
    return response.json()


def _upload(client, vessel_id, route_id, data, name="forecast.csv", **form):
    return client.post(f"/api/v1/vessels/{vessel_id}/routes/{route_id}/forecast",
                       files={"file": (name, data, "application/octet-stream")}, data=form)


def _rising_csv(start, hours=60, issued=None):
    # A sea rising from 0.4 m to ~2.8 m over 60 h, period growing with it: sail → close rows → suspend.
    return csv_forecast(start, hours, lambda k: 0.4 + 0.04 * k, lambda k: 4.0 + 0.03 * k, lambda k: 135.0,
                        issued_at=issued or start)


def _same_as_briefing(client, vessel_id, route_id, departure):
    sea = departure["sea"]
    params = {"hs": sea["hs_m"], "route": route_id}
    if not sea["tied"]:
        params["t1"] = sea["t1_s"]
    brief = client.get(f"/api/v1/vessels/{vessel_id}/briefing", params=params)
    assert brief.status_code == 200, brief.text
    brief = brief.json()
    assert departure["rows"] == brief["rows"]
    assert departure["options"] == brief["options"]
    assert departure["verdict"] == brief["verdict"] and departure["bounding_chart"] == brief["bounding_chart"]
    return brief


def test_waypoints_validated_and_round_tripped(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    url = f"/api/v1/vessels/{vessel['id']}/routes"
    route = _route(operator, vessel["id"], timetable=["16:30", "07:00"], timezone="Asia/Tokyo")
    assert route["waypoints"] == ROUTE["waypoints"] and route["timetable"] == ["07:00", "16:30"]
    for body, field, allowed in (
        ({"waypoints": [{"lat": 91, "lon": 130}, {"lat": 30, "lon": 130}]}, "waypoints.0.lat", "<= 90.0"),
        ({"waypoints": [{"lat": 30, "lon": 130}, {"lat": 30, "lon": -181}]}, "waypoints.1.lon", ">= -180.0"),
        ({"waypoints": [{"lat": 30, "lon": 130}]}, "waypoints", "none, or 2 to 200 points"),
        ({"waypoints": [{"lat": 30, "lon": 130 + i / 1000} for i in range(201)]}, "waypoints", "at most 200"),
        ({"timetable": ["25:00"]}, "timetable.0", None),
        ({"timezone": "Mars/Olympus"}, "timezone", "an IANA time zone, e.g. Asia/Tokyo"),
    ):
        response = operator.post(url, json={**ROUTE, **body})
        assert response.status_code == 422, body
        assert response.headers["content-type"].startswith("application/problem+json")
        error = response.json()["errors"][0]
        assert error["field"] == field, response.json()
        if allowed:
            assert error["allowed"] == allowed
    assert operator.get(url).json()["total"] == 1


def test_csv_forecast_gives_hourly_departures_equal_to_the_briefing(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    start = now_hour() - dt.timedelta(hours=1)
    uploaded = _upload(operator, vessel["id"], route["id"], _rising_csv(start))
    assert uploaded.status_code == 201, uploaded.text
    forecast = uploaded.json()
    assert forecast["format"] == "csv" and forecast["source"] == "upload:forecast.csv" and not forecast["stale"]
    age = (dt.datetime.now(dt.timezone.utc) - start).total_seconds() / 3600
    assert forecast["age_h"] == pytest.approx(age, abs=0.05) and forecast["max_age_h"] == 12.0
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast").json()["id"] == forecast["id"]

    response = operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures",
                            params={"from": start.isoformat(), "hours": 48})
    assert response.status_code == 200, response.text
    plan = response.json()
    assert plan["forecast"]["id"] == forecast["id"] and plan["from"] == start.isoformat()
    departures = plan["departures"]
    assert len(departures) == 48 and not plan["uncovered_departures"]
    assert [d["departure_at"] for d in departures] == [(start + dt.timedelta(hours=k)).isoformat() for k in range(48)]
    verdicts = {d["verdict"] for d in departures}
    assert {"sail", "suspend"} <= verdicts, verdicts
    for departure in departures[::6] + [d for d in departures if d["verdict"] == "close_rows"][:2]:
        _same_as_briefing(operator, vessel["id"], route["id"], departure)
    # The worst sea of a rising forecast is met at the end of the passage window.
    first = departures[0]
    window = first["passage_window_min"]
    assert first["sea"]["forecast_hs_m"] == pytest.approx(0.4 + 0.04 * window / 60, abs=1e-6)
    assert first["sea"]["heading"] == "head"  # waves from 135° on a ~140° course
    # A rising sea: a later departure is never briefed more leniently. (Its worst sea may be lower than an
    # earlier one's: a departure that must slow down is sought over its longer passage.)
    severity = {"sail": 0, "close_rows": 1, "suspend": 2}
    for a, b in zip(departures, departures[1:]):
        assert severity[b["verdict"]] >= severity[a["verdict"]]
    slowed = next(d for d in departures if d["verdict"] == "close_rows" and d["options"][0]["speed_kn"] < 10)
    assert slowed["passage_window_min"] == pytest.approx(slowed["options"][0]["passage_min"])


def test_timetable_departures_in_the_route_time_zone(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"], timetable=["07:00", "16:30"], timezone="Asia/Tokyo")
    start = now_hour() - dt.timedelta(hours=1)
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(start)).status_code == 201
    plan = operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures",
                        params={"from": start.isoformat(), "hours": 48}).json()
    jst = dt.timezone(dt.timedelta(hours=9))
    times = [dt.datetime.fromisoformat(d["departure_at"]).astimezone(jst) for d in plan["departures"]]
    assert len(times) == 4 and {t.strftime("%H:%M") for t in times} == {"07:00", "16:30"}
    assert plan["timetable"] is True


def test_departures_after_the_forecast_ends_are_listed_not_guessed(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    start = now_hour()
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(start, hours=12)).status_code == 201
    plan = operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures",
                        params={"from": start.isoformat(), "hours": 24}).json()
    covered, uncovered = plan["departures"], plan["uncovered_departures"]
    assert len(covered) + len(uncovered) == 24 and 10 <= len(covered) <= 12
    until = dt.datetime.fromisoformat(plan["forecast"]["valid_until"])
    for d in covered:  # every passage window (slowed down too) inside the forecast
        assert dt.datetime.fromisoformat(d["departure_at"]) + dt.timedelta(minutes=d["passage_window_min"]) <= until
    assert uncovered[-1] == (start + dt.timedelta(hours=23)).isoformat() and max(d["departure_at"] for d in covered) < uncovered[0]


def test_the_approved_chart_bounds_the_departures(factory):
    operator, reviewer = factory.operator(), factory.reviewer()
    vessel, approval = factory.approved_vessel(operator, reviewer)
    route = _route(operator, vessel["id"])
    start = now_hour()
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(start)).status_code == 201
    plan = operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures",
                        params={"from": start.isoformat(), "hours": 48}).json()
    for departure in plan["departures"]:
        assert departure["bounding_chart"]["approval_number"] == approval["approval"]["number"]
        if departure["sea"]["hs_m"] > departure["bounding_chart"]["bands_m"][-1]:
            assert departure["verdict"] == "suspend" and not departure["options"]
            assert all(r["status"] == "suspend" for r in departure["rows"])
    _same_as_briefing(operator, vessel["id"], route["id"], plan["departures"][20])


def test_stale_forecast_refused_at_upload_and_at_planning(factory, app):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    old = now_hour() - dt.timedelta(hours=13)
    refused = _upload(operator, vessel["id"], route["id"], _rising_csv(old))
    assert refused.status_code == 422
    error = refused.json()["errors"][0]
    assert error["field"] == "issued_at" and error["allowed"] == "issued within the last 12 h"
    assert "stale" in refused.json()["detail"]
    assert operator.get(f"{base}/forecast").status_code == 404  # nothing stored

    fresh = now_hour() - dt.timedelta(hours=2)
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(fresh)).status_code == 201
    app.state.settings = app.state.settings.model_copy(update={"forecast_max_age_h": 1.0})
    stale = operator.get(f"{base}/departures")
    assert stale.status_code == 409 and stale.headers["content-type"].startswith("application/problem+json")
    assert stale.json()["errors"][0]["field"] == "forecast.issued_at" and "stale" in stale.json()["detail"]
    assert operator.get(f"{base}/forecast").json()["stale"] is True


@pytest.mark.parametrize("data, name, field, message", [
    (b"time,H1/3,T1\n2026-12-16T00:00Z,x,5\n2026-12-16T01:00Z,1,5\n", "f.csv", "file", "not a number"),
    (b"{\"hourly\": 3}", "f.json", "file", "no hourly block"),
    (b"GRIB\x00\x00\x00\x02" + b"\x00" * 8, "f.grib2", "file", "cut short"),
    (b"", "f.csv", "file", "empty"),
])
def test_malformed_forecast_refused_and_nothing_stored(factory, data, name, field, message):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    response = _upload(operator, vessel["id"], route["id"], data, name, issued_at=now_hour().isoformat())
    assert response.status_code == 422, response.text
    error = response.json()["errors"][0]
    assert error["field"] == field and message in error["message"]
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast").status_code == 404
    assert operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures").status_code == 409


def test_issued_at_form_field_checked(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    data = csv_forecast(now_hour(), 6, lambda k: 1.0)  # no issued_at line
    assert _upload(operator, vessel["id"], route["id"], data).json()["errors"][0]["field"] == "issued_at"
    for bad in ("yesterday", "2026-12-16T06:00"):
        response = _upload(operator, vessel["id"], route["id"], data, issued_at=bad)
        assert response.status_code == 422 and response.json()["errors"][0]["field"] == "issued_at"
    assert _upload(operator, vessel["id"], route["id"], data, issued_at=now_hour().isoformat()).status_code == 201


def test_grib2_upload_sampled_along_the_waypoints(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    reference = now_hour() - dt.timedelta(hours=3)
    # H1/3 1 m in the north-west rising to the south-east, +0.02 m an hour; mean period 5 s.
    data = grib2_forecast(reference, list(range(0, 52, 3)), {
        3: lambda la, lo, s: 1.0 + 2.0 * (31.0 - la) + 0.02 * s,
        25: lambda la, lo, s: 5.0 + 0 * la,
        10: lambda la, lo, s: 315.0 + 0 * la,
    })
    uploaded = _upload(operator, vessel["id"], route["id"], data, "CWM_GPV.grib2")
    assert uploaded.status_code == 201, uploaded.text
    assert uploaded.json()["format"] == "gpv_grib2" and uploaded.json()["issued_at"] == reference.isoformat()
    plan = operator.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures",
                        params={"from": now_hour().isoformat(), "hours": 12}).json()
    first = plan["departures"][0]
    # The worst sea is at the route's south-east end (30.8 N): 1.4 m + the hours since the reference.
    arrival = dt.datetime.fromisoformat(first["sea"]["at"])
    hours = (arrival - reference).total_seconds() / 3600
    assert first["sea"]["forecast_hs_m"] == pytest.approx(1.4 + 0.02 * hours, abs=5e-3)
    assert first["sea"]["lat"] == pytest.approx(30.8) and first["sea"]["t1_s"] == pytest.approx(5.0, abs=1e-3)
    assert first["sea"]["heading"] == "following"  # waves from the north-west on a south-east course
    _same_as_briefing(operator, vessel["id"], route["id"], first)


def test_grib2_needs_waypoints(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"], waypoints=[])
    data = grib2_forecast(now_hour(), [0, 3], {3: lambda la, lo, s: 1 + 0 * la, 25: lambda la, lo, s: 5 + 0 * la})
    response = _upload(operator, vessel["id"], route["id"], data, "f.grib2")
    assert response.status_code == 422 and response.json()["errors"][0]["field"] == "waypoints"


def test_tenancy_and_roles(factory):
    org = factory.organisation()
    owner = factory.operator(organisation=org)
    vessel = factory.vessel(owner)
    route = _route(owner, vessel["id"])
    data = _rising_csv(now_hour())
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    stranger = factory.operator()
    assert _upload(stranger, vessel["id"], route["id"], data).status_code == 404
    assert stranger.get(f"{base}/departures").status_code == 404
    viewer = factory.operator("viewer", organisation=org)
    # Authorisation before validation: a viewer's malformed upload is a 403, not a 422.
    assert _upload(viewer, vessel["id"], route["id"], b"garbage").status_code == 403
    assert _upload(owner, vessel["id"], route["id"], data).status_code == 201
    assert viewer.get(f"{base}/departures").status_code == 200
    other_route = _route(owner, factory.vessel(owner)["id"])
    assert owner.get(f"/api/v1/vessels/{vessel['id']}/routes/{other_route['id']}/departures").status_code == 404


class _OpenMeteo(http.server.BaseHTTPRequestHandler):
    start: dt.datetime
    asked: list[tuple[float, float]] = []

    def do_GET(self):  # noqa: N802 - the stdlib's name
        query = parse_qs(urlparse(self.path).query)
        lat, lon = float(query["latitude"][0]), float(query["longitude"][0])
        type(self).asked.append((lat, lon))
        assert urlparse(self.path).path == "/v1/marine" and "wave_height" in query["hourly"][0]
        body = json.dumps(open_meteo_response(lat, lon, self.start, 72, lambda k: 0.5 + (31.0 - lat) * 2,
                                              lambda k: 5.0, lambda k: 90.0)).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args):
        pass


@pytest.fixture
def open_meteo_server():
    _OpenMeteo.start = now_hour() - dt.timedelta(hours=1)
    _OpenMeteo.asked = []
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _OpenMeteo)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def test_open_meteo_fetched_from_the_configured_provider(factory, app, open_meteo_server):
    org = factory.organisation()
    admin = factory.operator("org_admin", organisation=org)
    vessel = factory.vessel(admin)
    route = _route(admin, vessel["id"])
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    # Nothing configured: no fetch, no network.
    assert admin.get("/api/v1/forecast-provider").json() == {"kind": "upload", "available": ["upload"]}
    assert admin.put("/api/v1/forecast-provider", json={"kind": "open_meteo"}).status_code == 422
    assert admin.post(f"{base}/forecast/fetch").status_code == 409
    assert _OpenMeteo.asked == []

    app.state.settings = app.state.settings.model_copy(update={"forecast_open_meteo_url": open_meteo_server})
    editor = factory.operator("editor", organisation=org)
    assert editor.put("/api/v1/forecast-provider", json={"kind": "open_meteo"}).status_code == 403
    chosen = admin.put("/api/v1/forecast-provider", json={"kind": "open_meteo"})
    assert chosen.status_code == 200 and chosen.json()["kind"] == "open_meteo"
    fetched = editor.post(f"{base}/forecast/fetch")
    assert fetched.status_code == 201, fetched.text
    assert fetched.json()["format"] == "open_meteo" and fetched.json()["points"] == 3
    assert fetched.json()["source"] == f"open_meteo:{open_meteo_server}"
    assert _OpenMeteo.asked == [pytest.approx(p, abs=1e-5) for p in WAYPOINTS]
    plan = editor.get(f"{base}/departures", params={"hours": 6}).json()
    assert len(plan["departures"]) == 6
    assert plan["departures"][0]["sea"]["forecast_hs_m"] == pytest.approx(0.9)  # 30.8 N: 0.5 + 0.2·2
    _same_as_briefing(editor, vessel["id"], route["id"], plan["departures"][0])


def test_open_meteo_provider_down_is_a_503(factory, app):
    admin = factory.operator("org_admin")
    vessel = factory.vessel(admin)
    route = _route(admin, vessel["id"])
    app.state.settings = app.state.settings.model_copy(update={"forecast_open_meteo_url": "http://127.0.0.1:9"})
    assert admin.put("/api/v1/forecast-provider", json={"kind": "open_meteo"}).status_code == 200
    response = admin.post(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast/fetch")
    assert response.status_code == 503 and "unavailable" in response.json()["detail"]


def test_grib2_drop_directory(factory, app, tmp_path):
    admin = factory.operator("org_admin")
    vessel = factory.vessel(admin)
    route = _route(admin, vessel["id"])
    app.state.settings = app.state.settings.model_copy(update={"forecast_grib2_dir": tmp_path})
    assert admin.put("/api/v1/forecast-provider", json={"kind": "gpv_grib2_directory"}).status_code == 200
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    assert admin.post(f"{base}/forecast/fetch").status_code == 503  # nothing dropped yet
    folder = tmp_path / vessel["organisation_id"]
    folder.mkdir()
    (folder / "old.grib2").write_bytes(grib2_forecast(now_hour() - dt.timedelta(hours=6), [0, 3, 6, 9],
                                                      {3: lambda la, lo, s: 1 + 0 * la, 25: lambda la, lo, s: 5 + 0 * la}))
    newest = folder / "new.grib2"
    newest.write_bytes(grib2_forecast(now_hour() - dt.timedelta(hours=1), [0, 3, 6, 9],
                                      {3: lambda la, lo, s: 2 + 0 * la, 25: lambda la, lo, s: 6 + 0 * la}))
    import os

    os.utime(folder / "old.grib2", (1, 1))
    fetched = admin.post(f"{base}/forecast/fetch")
    assert fetched.status_code == 201, fetched.text
    assert fetched.json()["source"] == "gpv_grib2_directory:new.grib2"
