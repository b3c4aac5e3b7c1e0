"""The forecast upload and the departure planner over HTTP, on SQLite and PostgreSQL: every departure's
rows are the vessel briefing's rows for that departure's sea (so the approved chart bounds them too);
stale and malformed forecasts are refused and nothing is stored; tenancy and roles as for routes."""

from __future__ import annotations

import datetime as dt
import http.server
import json
import threading
from zoneinfo import ZoneInfo
from urllib.parse import parse_qs, urlparse

import pytest

from tests.reports import pdftools

from .gribgen import grib2_forecast
from .makers import WAYPOINTS, csv_forecast, help_csv, now_hour, open_meteo_response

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
    """Each row is the vessel's briefing row for the sea that binds it (never above the headline sea's),
    and the headline sea's briefing is the departure's when every row binds there."""
    def brief(sea):
        params = {"hs": sea["hs_m"], "route": route_id}
        if sea["t1_from"]["quantity"] != "tied":
            params["t1"] = sea["t1_s"]
        answer = client.get(f"/api/v1/vessels/{vessel_id}/briefing", params=params)
        assert answer.status_code == 200, answer.text
        return answer.json()

    headline = brief(departure["sea"])
    for i, row in enumerate(departure["rows"]):
        bound = brief(row["binding"])["rows"][i]
        assert (row["status"], row["max_speed_kn"]) == (bound["status"], bound["max_speed_kn"])
        assert row["chart_cell"] == bound["chart_cell"]
        top = headline["rows"][i]["max_speed_exact_kn"]
        assert row["max_speed_exact_kn"] is None or (top is not None and row["max_speed_exact_kn"] <= top)
    sea = departure["sea"]
    if all((r["binding"]["at"], r["binding"]["t1_s"]) == (sea["at"], sea["t1_s"]) for r in departure["rows"]):
        assert [{k: v for k, v in r.items() if k != "binding"} for r in departure["rows"]] == headline["rows"]
        assert [{k: v for k, v in o.items() if k != "binding"} for o in departure["options"]] == headline["options"]
        assert departure["verdict"] == headline["verdict"]
    assert departure["bounding_chart"] == headline["bounding_chart"]
    return headline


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
    # Every row binds at a sea met within the passage window (_same_as_briefing: its briefing gives the row).
    first = departures[0]
    assert first["sea"]["heading"] == "head"  # waves from 135° on a ~140° course
    limited = next(d for d in departures if d["verdict"] == "close_rows")
    start_at = dt.datetime.fromisoformat(limited["departure_at"])
    for row in limited["rows"]:
        at = dt.datetime.fromisoformat(row["binding"]["at"])
        assert start_at <= at <= start_at + dt.timedelta(minutes=limited["passage_window_min"])
        assert row["binding"]["t1_from"]["text"]["en"] == "T1 = the forecast's mean period (m0/m1)"
    # A rising sea: a later departure is never briefed more leniently. (Its worst sea may be lower than an
    # earlier one's: a departure that must slow down is sought over its longer passage.)
    severity = {"sail": 0, "close_rows": 1, "suspend": 2}
    for a, b in zip(departures, departures[1:]):
        assert severity[b["verdict"]] >= severity[a["verdict"]]
    slowed = next(d for d in departures if d["verdict"] == "close_rows" and d["options"][0]["speed_kn"] < 10)
    # The window is the longest passage any option gives, the other yellow rule's shown option included.
    assert slowed["passage_window_min"] == pytest.approx(max(o["passage_min"] for o in slowed["options"]))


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
    for bad in ("yesterday", "2026-12-16T06:00+09:00"):
        response = _upload(operator, vessel["id"], route["id"], data, issued_at=bad)
        assert response.status_code == 422 and response.json()["errors"][0]["field"] == "issued_at"
    assert _upload(operator, vessel["id"], route["id"], data, issued_at=now_hour().isoformat()).status_code == 201


def _utc(text):
    moment = dt.datetime.fromisoformat(text)
    return moment.replace(tzinfo=moment.tzinfo or dt.timezone.utc)


@pytest.mark.parametrize("zone", ["Asia/Tokyo", "Pacific/Auckland"])
def test_forecast_csv_as_the_help_says_read_on_the_route_clock(factory, zone):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"], timezone=zone)
    start = now_hour() - dt.timedelta(hours=1)
    data = help_csv(start, 48, zone)
    missing = _upload(operator, vessel["id"], route["id"], data).json()["errors"][0]
    assert (missing["field"], missing["code"]) == ("issued_at", "forecast_issued_at_missing")
    # The screen's issue time: "now" on the route's clock, without an offset.
    issued = start.astimezone(ZoneInfo(zone)).strftime("%Y-%m-%d %H:%M")
    uploaded = _upload(operator, vessel["id"], route["id"], data, issued_at=issued)
    assert uploaded.status_code == 201, uploaded.text
    forecast = uploaded.json()
    assert forecast["local_time_zone"] == zone and forecast["periods"] == [{"key": "csv_t1", "field": "CSV T1"}]
    assert _utc(forecast["issued_at"]) == start and _utc(forecast["valid_from"]) == start
    assert _utc(forecast["valid_until"]) == start + dt.timedelta(hours=48)
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    assert operator.get(f"{base}/forecast").json()["local_time_zone"] == zone
    plan = operator.get(f"{base}/departures", params={"from": start.isoformat(), "hours": 12}).json()
    assert len(plan["departures"]) == 12 and plan["forecast"]["local_time_zone"] == zone
    # Times written with their offset need no zone, and the confirmation says none.
    aware = _upload(operator, vessel["id"], route["id"], _rising_csv(start)).json()
    assert aware["local_time_zone"] is None


def test_forecast_csv_time_refusal_names_line_column_and_formats(factory):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    data = help_csv(now_hour(), 6, "Asia/Tokyo").replace(b"\r\n", b"\r\n22.12.2026 9:00,1,5,45\r\n", 1)
    response = _upload(operator, vessel["id"], route["id"], data, issued_at=now_hour().isoformat())
    assert response.status_code == 422 and response.headers["content-type"].startswith("application/problem+json")
    error = response.json()["errors"][0]
    assert (error["field"], error["code"]) == ("file", "forecast_not_a_time")
    assert error["params"]["line"] == 2 and error["params"]["column"] == "時刻"
    assert error["params"]["value"] == "22.12.2026 9:00" and "yyyy/mm/dd hh:mm" in error["allowed"]
    assert len(error["params"]["formats"]) == 2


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
    assert uploaded.json()["periods"] == [{"key": "grib2_mp1", "field": "GRIB2 10/0/25 mp1"}]
    assert uploaded.json()["flags"] == []  # the grid covers the route from end to end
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


# --- refusal codes: what the app says in the user's language ---------------------------------------------


def test_every_forecast_refusal_code_has_a_message_in_the_app():
    """The app says each forecast_…/provider_… code in Japanese and English (frontend/src/i18n_forecasts.ts;
    its completeness test checks both languages and their placeholders), and has no text for a code the
    server no longer sends; the OpenAPI document types `errors[].code` with every one of them."""
    import re
    from pathlib import Path

    from safespeed.app import create_app
    from safespeed.forecasts.series import FORECAST_ERROR_CODES
    from safespeed.settings import Settings

    text = (Path(__file__).resolve().parents[2] / "frontend" / "src" / "i18n_forecasts.ts").read_text()
    keys = set(re.findall(r"^  (code_\w+): \{", text, re.MULTILINE))
    assert {f"code_{code}" for code in FORECAST_ERROR_CODES} == keys
    assert all(code.startswith(("forecast_", "provider_")) for code in FORECAST_ERROR_CODES)  # never a recording's file_…
    document = create_app(Settings(environment="development", database_url="sqlite://")).openapi()
    assert set(FORECAST_ERROR_CODES) <= set(document["components"]["schemas"]["FieldErrorOut"]["properties"]["code"]["enum"])


def test_a_forecast_error_needs_a_known_code():
    from safespeed.forecasts.providers import ProviderUnavailable
    from safespeed.forecasts.series import ForecastError

    with pytest.raises(ValueError, match="unknown forecast error code"):
        ForecastError("file", "bad", code="file_not_a_number")  # a recording's code, not a forecast's
    with pytest.raises(ValueError, match="unknown forecast error code"):
        ProviderUnavailable("down", code="provider_down")
    assert ForecastError("file", "m", code="forecast_file_empty", params={"a": 1}).params == {"a": 1}


def _far_grib2():
    # A grid whose southern edge (30.85 N) leaves the route's south-east end outside (sampled point 14 of 16 first).
    return grib2_forecast(now_hour() - dt.timedelta(hours=1), [0, 3, 6], {
        3: lambda la, lo, s: 1.0 + 0 * la, 25: lambda la, lo, s: 5.0 + 0 * la}, lat_range=(30.85, 32.0))


def _far_open_meteo():
    return json.dumps(open_meteo_response(33.5, 130.1, now_hour(), 12, lambda k: 1.0, lambda k: 5.0)).encode()


def _wild_open_meteo():
    return json.dumps([open_meteo_response(lat, lon, now_hour(), 12, lambda k: 45.0 if k == 4 else 1.0,
                                           lambda k: 5.0) for lat, lon in WAYPOINTS]).encode()


REFUSED = [
    # (file, name, issued_at given, field, code, params expected (a subset))
    (b"time,H1/3,T1\n2026-12-16T00:00Z,1,5\n2026-12-16T01:00Z,high,5\n", "f.csv", True, "file",
     "forecast_not_a_number", {"line": 3, "column": "H1/3", "value": "high"}),
    (b"time,H1/3,T1\n2026-12-16T01:00Z,1,5\n2026-12-16T01:00Z,1,5\n", "f.csv", True, "file",
     "forecast_time_not_increasing", {"format": "csv", "time": "2026-12-16T01:00:00+00:00",
                                      "previous": "2026-12-16T01:00:00+00:00"}),
    (b"time,H1/3,T1\nmorning,1,5\n", "f.csv", True, "file",
     "forecast_not_a_time", {"line": 2, "column": "time", "value": "morning"}),
    (b"time,T1\n2026-12-16T00:00Z,5\n", "f.csv", True, "file",
     "forecast_csv_missing_column", {"column": "hs_m"}),
    (b"time,H1/3,T1\n2026-12-16T00:00Z,1,5\n", "f.csv", False, "issued_at",
     "forecast_issued_at_missing", {"format": "csv"}),
    (_far_open_meteo, "f.json", True, "file",
     "forecast_json_off_route", {"response": 1, "lat": 33.5, "lon": 130.1, "max_km": 30.0}),
    (_wild_open_meteo, "f.json", True, "file",
     "forecast_wave_height_out_of_range", {"response": 1, "value": 45.0, "min_m": 0.0, "max_m": 30.0}),
    (b"{\"hourly\": 3}", "f.json", True, "file", "forecast_json_no_hourly", {"response": 1}),
    (b"GRIB\x00\x00\x00\x02" + b"\x00" * 8, "f.grib2", False, "file", "forecast_grib_damaged", {"byte": 0}),
    (_far_grib2, "f.grib2", False, "waypoints",
     "forecast_point_outside_grid", {"point": 14, "lat": 30.8375, "lon": 130.1625, "lat_min": 30.85}),
    (b"", "f.csv", True, "file", "forecast_file_empty", {}),
]


@pytest.mark.parametrize("data, name, issued, field, code, params", REFUSED, ids=[r[4] for r in REFUSED])
def test_a_refused_forecast_says_what_and_where_in_its_code_and_params(factory, data, name, issued, field, code,
                                                                        params):
    """422 problem+json at the field with the refusal's code and params (the line, column, value, response or
    route point); the English message stays; the route's stored forecast (and the audit) unchanged."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    stored = _upload(operator, vessel["id"], route["id"], _rising_csv(now_hour() - dt.timedelta(hours=1)))
    assert stored.status_code == 201, stored.text
    audit = operator.get("/api/v1/audit", params={"action": "forecast.store"}).json()["items"]
    form = {"issued_at": now_hour().isoformat()} if issued else {}
    response = _upload(operator, vessel["id"], route["id"], data() if callable(data) else data, name, **form)
    assert response.status_code == 422, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    error = response.json()["errors"][0]
    assert (error["field"], error["code"]) == (field, code), error
    assert params.items() <= error["params"].items(), error
    assert error["message"] and error["message"] == response.json()["detail"]  # the English words as before
    after = operator.get(f"{base}/forecast").json()
    assert (after["id"], after["digest"], after["issued_at"]) == tuple(stored.json()[k] for k in ("id", "digest", "issued_at"))
    assert operator.get("/api/v1/audit", params={"action": "forecast.store"}).json()["items"] == audit


def test_issue_time_and_planning_refusals_carry_codes(factory, app):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    base = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}"
    none = operator.get(f"{base}/departures")
    assert none.status_code == 409 and none.json()["errors"][0] | {"message": None} == {
        "field": "forecast", "code": "forecast_none", "params": {}, "message": None, "allowed": None}
    data = csv_forecast(now_hour(), 6, lambda k: 1.0)
    for bad, code, params in (("yesterday", "forecast_not_a_time", {"value": "yesterday"}),
                              ("1999-12-16T06:00Z", "forecast_time_out_of_range",
                               {"value": "1999-12-16T06:00Z", "min_year": 2000, "max_year": 2100})):
        error = _upload(operator, vessel["id"], route["id"], data, issued_at=bad).json()["errors"][0]
        assert (error["field"], error["code"], error["params"]) == ("issued_at", code, params)
    old = now_hour() - dt.timedelta(hours=13)
    stale = _upload(operator, vessel["id"], route["id"], _rising_csv(old)).json()["errors"][0]
    assert (stale["field"], stale["code"]) == ("issued_at", "forecast_stale")
    assert stale["params"] == {"issued_at": old.isoformat(), "age_h": stale["params"]["age_h"], "max_age_h": 12.0}
    assert 13.0 <= stale["params"]["age_h"] <= 14.0  # 13 h before this whole hour
    future = _upload(operator, vessel["id"], route["id"], _rising_csv(now_hour() + dt.timedelta(hours=3)))
    assert future.json()["errors"][0]["code"] == "forecast_issued_in_future"

    assert _upload(operator, vessel["id"], route["id"], _rising_csv(now_hour() - dt.timedelta(hours=2))).status_code == 201
    app.state.settings = app.state.settings.model_copy(update={"forecast_max_age_h": 1.0})
    error = operator.get(f"{base}/departures").json()["errors"][0]
    assert (error["field"], error["code"]) == ("forecast.issued_at", "forecast_stale")
    assert error["params"]["max_age_h"] == 1.0 and error["params"]["age_h"] >= 2.0


def test_provider_refusals_carry_codes(factory, app, tmp_path):
    admin = factory.operator("org_admin")
    vessel = factory.vessel(admin)
    route = _route(admin, vessel["id"])
    fetch = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast/fetch"
    upload_only = admin.post(fetch)
    assert upload_only.status_code == 409
    assert upload_only.json()["errors"][0] | {"message": None} == {
        "field": "kind", "code": "provider_upload_only", "params": {}, "message": None, "allowed": None}
    refused = admin.put("/api/v1/forecast-provider", json={"kind": "open_meteo"}).json()["errors"][0]
    assert (refused["field"], refused["code"], refused["params"]) == ("kind", "provider_not_configured",
                                                                      {"kind": "open_meteo"})

    app.state.settings = app.state.settings.model_copy(update={"forecast_open_meteo_url": "http://127.0.0.1:9"})
    assert admin.put("/api/v1/forecast-provider", json={"kind": "open_meteo"}).status_code == 200
    down = admin.post(fetch)
    assert down.status_code == 503 and down.headers["retry-after"] == "60"
    assert down.json()["type"] == "about:blank"  # the provider failed, not the input
    error = down.json()["errors"][0]
    assert (error["field"], error["code"]) == ("provider", "provider_unreachable")
    assert error["params"] == {"lat": 31.0, "lon": 130.0}  # the first waypoint asked
    assert "did not answer" in error["message"] and "unavailable" in down.json()["detail"]

    app.state.settings = app.state.settings.model_copy(update={"forecast_grib2_dir": tmp_path})
    assert admin.put("/api/v1/forecast-provider", json={"kind": "gpv_grib2_directory"}).status_code == 200
    empty = admin.post(fetch)
    assert empty.status_code == 503 and empty.json()["errors"][0]["code"] == "provider_no_file"
    assert admin.get(f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/forecast").status_code == 404


@pytest.mark.parametrize("path", ["departures", "departures.pdf"])
def test_a_crossing_speed_too_slow_to_mean_anything_is_a_422_not_a_500(factory, path):
    """`speed` down to 1e-320 kn made the passage overflow (500); below 1 kn there is no crossing to plan."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    start = now_hour()
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(start, hours=12)).status_code == 201
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/{path}"
    for speed in ("1e-10", "1e-320", "0.5"):
        refused = operator.get(url, params={"from": start.isoformat(), "hours": 6, "speed": speed})
        assert refused.status_code == 422, (speed, refused.text)
        assert refused.json()["errors"][0]["field"] == "speed"
    slow = operator.get(url, params={"from": start.isoformat(), "hours": 6, "speed": "1"})
    assert slow.status_code == 200, slow.text


def test_departures_follow_the_organisations_yellow_rule(factory):
    """Issue 24 item 9: the planner briefs every departure under the operator's one yellow rule."""
    operator = factory.operator()
    vessel = factory.vessel(operator)
    route = _route(operator, vessel["id"])
    start = now_hour() - dt.timedelta(hours=1)
    assert _upload(operator, vessel["id"], route["id"], _rising_csv(start)).status_code == 201
    url = f"/api/v1/vessels/{vessel['id']}/routes/{route['id']}/departures"

    def plan() -> list[dict]:
        response = operator.get(url, params={"from": start.isoformat(), "hours": 36})
        assert response.status_code == 200, response.text
        return [d for d in response.json()["departures"] if any(r["status"] == "below_min" for r in d["rows"])]

    def sheet_text() -> str:
        response = operator.get(f"{url}.pdf", params={"from": start.isoformat(), "hours": 36})
        assert response.status_code == 200, response.text
        return "".join(pdftools.text(response.content).split())

    closed = plan()
    assert closed and all(d["yellow_rule"] == "close" for d in closed)
    assert "最低速力未満：使用禁止" in sheet_text()
    for d in closed:
        assert all(r["close_at_crossing"] for r in d["rows"] if r["status"] == "below_min")
        assert d["options"][-1]["opens_yellow_rows"]  # the other rule, shown
    assert operator.patch("/api/v1/organisation", json={"yellow_rule": "min_speed"}).status_code == 200
    sailed = plan()
    assert sailed and all(d["yellow_rule"] == "min_speed" for d in sailed)
    text = sheet_text()
    assert "最低速力未満：最低速力以下で航行" in text and "使用禁止" not in text
    for d in sailed:
        assert all(r["max_speed_kn"] == 5.0 for r in d["rows"] if r["status"] == "below_min")
        _same_as_briefing(operator, vessel["id"], route["id"], d)
