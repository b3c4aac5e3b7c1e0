"""HTTP caching of charts and sheets: an ETag naming the bytes, `Cache-Control: private, no-cache`
(a client keeps its copy and asks again every time, so tenancy and revocation still apply), a 304 for
If-None-Match on the chart JSON, chart.pdf and chart.html, rendered sheets kept by their ETag, and
renders in their own worker, never in the threads the JSON API uses."""

from __future__ import annotations

import os
import threading
import time

import pytest

from safespeed.reports import sheets
from safespeed.vessels import charts

API = "/api/v1"


@pytest.mark.parametrize("suffix, media_type", [("chart", "application/json"), ("chart.pdf", "application/pdf"),
                                                ("chart.html", "text/html; charset=utf-8")])
def test_etag_private_no_cache_and_304(factory, suffix, media_type):
    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    client = factory.token_client(org)
    url = f"{API}/vessels/{vessel['id']}/{suffix}"
    first = client.get(url)
    assert first.status_code == 200 and first.headers["content-type"] == media_type
    etag = first.headers["etag"]
    assert etag.startswith('"') and first.headers["cache-control"] == "private, no-cache"
    again = client.get(url, headers={"If-None-Match": f'"other", W/{etag}'})
    assert again.status_code == 304 and again.content == b""
    assert again.headers["etag"] == etag and again.headers["cache-control"] == "private, no-cache"
    assert client.get(url, headers={"If-None-Match": '"other"'}).content == first.content
    # Revalidation still asks who is calling: another tenant gets no 304 for a guessed ETag.
    other = factory.token_client(factory.organisation())
    assert other.get(url, headers={"If-None-Match": etag}).status_code == 404


def test_pdf_and_html_of_one_chart_have_different_etags_and_approval_changes_them(factory):
    operator = factory.operator("editor")
    reviewer = factory.reviewer()
    vessel = factory.vessel(operator)
    url = f"{API}/vessels/{vessel['id']}"
    draft_pdf, draft_html = operator.get(f"{url}/chart.pdf"), operator.get(f"{url}/chart.html")
    assert draft_pdf.headers["etag"] != draft_html.headers["etag"]
    assert operator.get(f"{url}/chart.pdf", params={"lang": "en"}).headers["etag"] != draft_pdf.headers["etag"]
    submission = operator.post(f"{url}/submissions", json={}).json()
    assert reviewer.post(f"{API}/submissions/{submission['id']}/approve", json={}).status_code == 200
    approved = operator.get(f"{url}/chart.pdf", headers={"If-None-Match": draft_pdf.headers["etag"]})
    assert approved.status_code == 200 and approved.headers["etag"] != draft_pdf.headers["etag"]
    assert approved.content != draft_pdf.content


def test_a_sheet_is_rendered_once_per_etag_in_the_render_process(factory, monkeypatch):
    """One render per ETag, in the render process (another process, at a lower CPU priority: a render
    must not hold this process's event loop)."""
    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    client = factory.token_client(org)
    url = f"{API}/vessels/{vessel['id']}/chart.pdf"
    submitted: list[str] = []
    real = sheets._submit

    def counted(render, sheet, lang):
        submitted.append(lang)
        return real(render, sheet, lang)

    monkeypatch.setattr(sheets, "_submit", counted)
    charts.CACHE.clear()
    first = client.get(url)
    assert first.status_code == 200 and first.content.startswith(b"%PDF")
    hits = charts.CACHE.hits
    for _ in range(3):
        assert client.get(url).content == first.content
    assert charts.CACHE.hits >= hits + 3
    assert client.get(url, params={"lang": "en"}).status_code == 200
    assert submitted == ["ja", "en"], "rendered once per ETag"
    renderers = sheets.RENDER_PROCESS.pids()
    assert renderers and os.getpid() not in renderers
    own = os.getpriority(os.PRIO_PROCESS, 0)
    assert all(os.getpriority(os.PRIO_PROCESS, pid) >= own + sheets.RENDER_NICENESS or
               os.getpriority(os.PRIO_PROCESS, pid) == 19 for pid in renderers)


class _Counted:
    """The app's request-path reads (statements and read sessions) and its writes' session factory,
    counting what a request uses."""

    def __init__(self, app) -> None:
        self.reads, self.factory, self.statements, self.sessions = app.state.reads, app.state.session_factory, 0, 0
        self.write_sessions = 0

    async def first(self, query, **params):
        self.statements += 1
        return await self.reads.first(query, **params)

    async def execute(self, query, **params):
        self.statements += 1
        return await self.reads.execute(query, **params)

    def session(self):
        self.sessions += 1
        return self.reads.session()

    def write_session(self):
        self.sessions += 1
        self.write_sessions += 1
        return self.factory()


def test_a_warm_sheet_learns_its_etag_from_one_read_and_builds_nothing(factory, monkeypatch):
    """A kept sheet and its 304 cost one read (who, which revision, its chart and approval state) and
    no session; the ETag and bytes are those of the built sheet, and approval and revocation change them."""
    operator, reviewer = factory.operator("editor"), factory.reviewer()
    vessel = factory.vessel(operator)
    url = f"{API}/vessels/{vessel['id']}/chart.pdf"
    built = operator.get(url)
    counted = _Counted(factory.app)
    monkeypatch.setattr(factory.app.state, "reads", counted)
    monkeypatch.setattr(factory.app.state, "session_factory", counted.write_session)

    def warm(**headers):
        counted.statements = counted.sessions = 0
        response = operator.get(url, headers=headers)
        assert (counted.statements, counted.sessions) == (1, 0), (counted.statements, counted.sessions)
        return response

    kept = warm()
    assert kept.status_code == 200 and kept.content == built.content
    assert {k: v for k, v in kept.headers.items() if k != "date"} == {k: v for k, v in built.headers.items() if k != "date"}
    assert warm(**{"If-None-Match": built.headers["etag"]}).status_code == 304

    submission = operator.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).json()
    assert reviewer.post(f"{API}/submissions/{submission['id']}/approve", json={}).status_code == 200
    approved = operator.get(url, headers={"If-None-Match": built.headers["etag"]})
    number = reviewer.get(f"{API}/submissions/{submission['id']}").json()["approval"]["number"]
    assert approved.status_code == 200 and f".{number}.valid." in approved.headers["etag"]
    assert warm().content == approved.content
    assert warm(**{"If-None-Match": approved.headers["etag"]}).status_code == 304

    assert reviewer.post(f"{API}/approvals/{number}/revoke", json={"reason": "wrong seat plan"}).status_code == 200
    revoked = operator.get(url, headers={"If-None-Match": approved.headers["etag"]})
    assert revoked.status_code == 200 and f".{number}.revoked." in revoked.headers["etag"]
    assert revoked.content != approved.content


@pytest.mark.parametrize("suffix", ["briefing", "briefing.pdf"])
def test_the_briefing_has_an_etag_and_a_304(factory, suffix):
    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    client = factory.token_client(org)
    url = f"{API}/vessels/{vessel['id']}/{suffix}"
    params = {"hs": 1.0, "issued_at": "2026-12-16T06:00:00Z"} if suffix.endswith(".pdf") else {"hs": 1.0}
    first = client.get(url, params=params)
    assert first.status_code == 200, first.text
    etag = first.headers["etag"]
    assert first.headers["cache-control"] == "private, no-cache"
    assert client.get(url, params=params, headers={"If-None-Match": etag}).status_code == 304
    other_sea = client.get(url, params={**params, "hs": 1.5}, headers={"If-None-Match": etag})
    assert other_sea.status_code == 200 and other_sea.headers["etag"] != etag
    assert client.get(url, params=params).content == first.content


def test_cold_chart_and_sheet_read_on_read_sessions_and_compute_in_the_engine_process(factory, monkeypatch):
    """A chart and a sheet this process has not got: each read on one session of the read layer (none of
    the writes' sessions), the engine run once in the chart engine's process (not in this one: its engine
    is broken here), nothing stored; then warm, no session."""
    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    client = factory.token_client(org)
    counted = _Counted(factory.app)
    monkeypatch.setattr(factory.app.state, "reads", counted)
    monkeypatch.setattr(factory.app.state, "session_factory", counted.write_session)
    computed: list[str] = []
    real = charts.COMPUTE.submit

    def spied(function, *args):
        computed.append(function.__name__)
        return real(function, *args)

    def not_here(*args, **kwargs):
        raise AssertionError("the engine ran in the app process")

    monkeypatch.setattr(charts.COMPUTE, "submit", spied)
    monkeypatch.setattr(charts.engine, "compute_chart", not_here)
    charts.CACHE.clear()
    assert client.get(f"{API}/vessels/{vessel['id']}/chart").status_code == 200
    assert (counted.sessions, counted.write_sessions, computed) == (1, 0, ["chart_answer"])
    assert client.get(f"{API}/vessels/{vessel['id']}/chart.pdf").status_code == 200
    # The sheet's read found the chart the chart route computed: no second engine run.
    assert (counted.sessions, counted.write_sessions, computed) == (2, 0, ["chart_answer"])
    for path in ("chart", "chart.pdf"):
        assert client.get(f"{API}/vessels/{vessel['id']}/{path}").status_code == 200
    assert (counted.sessions, counted.write_sessions, computed) == (2, 0, ["chart_answer"])


def _renderer_state() -> tuple:
    import gc

    from safespeed.reports import render

    return (gc.get_threshold(), gc.get_freeze_count(), render._environment.cache_info().currsize,
            render._advances.cache_info().currsize, len(render._environment().cache or {}))


def test_the_render_process_is_warm_and_settles_its_collector_as_a_serving_process():
    """Before the first download the renderer has rendered once (fonts, templates and stylesheets loaded:
    the first render in a new process was 0.3-0.6 s slower), and its collector is a serving process's:
    Python's defaults cost it 33-46 ms per chart render (a full collection every other render)."""
    from safespeed.processes import GC_THRESHOLDS

    sheets.RENDER_PROCESS.start()
    thresholds, frozen, environments, advances, templates = (
        sheets.RENDER_PROCESS.submit(_renderer_state).result(timeout=120))
    assert thresholds == GC_THRESHOLDS and frozen > 50_000
    assert environments == advances == 1 and templates >= 1


def _engine_process_state() -> tuple:
    import gc
    import sys

    return gc.get_threshold(), gc.get_freeze_count(), "safespeed.method.chart" in sys.modules


def test_the_chart_engine_runs_in_its_own_process_warm_settled_and_below_the_app():
    """Cold charts and estimates run in the chart engine's process: another process (in a thread of
    this one, the engine's Python-level loops took the interpreter from the event loop), at a lower CPU
    priority than this one and a higher one than the renderer, with the engine loaded and the collector
    settled before the first chart."""
    from safespeed.processes import GC_THRESHOLDS

    charts.COMPUTE.start()
    thresholds, frozen, loaded = charts.COMPUTE.submit(_engine_process_state).result(timeout=120)
    assert thresholds == GC_THRESHOLDS and frozen > 10_000 and loaded
    [pid] = charts.COMPUTE.pids()
    assert pid != os.getpid()
    own = os.getpriority(os.PRIO_PROCESS, 0)
    assert os.getpriority(os.PRIO_PROCESS, pid) == min(19, own + charts.COMPUTE_NICENESS)
    assert charts.COMPUTE_NICENESS < sheets.RENDER_NICENESS


@pytest.fixture
def deployed(empty_database_url, child_processes_ready):
    """The application as deployed (its own engines: requests at once, each on its own connection)."""
    from safespeed.db import migrate
    from tests.conftest import deployed_app, service_settings

    migrate(service_settings(empty_database_url))
    yield from deployed_app(empty_database_url, events_worker_enabled=False)


def test_a_burst_of_one_cold_chart_runs_the_engine_once(deployed, monkeypatch):
    """Eight clients asking at once for a chart this process has not got: one engine run, one answer."""
    factory = deployed
    org = factory.organisation()
    vessel = factory.vessel(factory.operator("editor", org))
    url = f"{API}/vessels/{vessel['id']}/chart"
    clients = [factory.token_client(org) for _ in range(8)]
    submitted: list[str] = []
    real = charts.COMPUTE.submit
    release = threading.Event()

    def held(function, *args):  # the engine's answer held until every client has asked
        submitted.append(function.__name__)
        return _after(release, real(function, *args))

    monkeypatch.setattr(charts.COMPUTE, "submit", held)
    charts.CACHE.clear()
    answers: list = [None] * len(clients)

    def ask(i: int) -> None:
        answers[i] = clients[i].get(url)

    threads = [threading.Thread(target=ask, args=(i,)) for i in range(len(clients))]
    for thread in threads:
        thread.start()
    deadline = time.monotonic() + 30
    while len(charts._COMPUTING._futures) == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.5)  # the other clients' requests reach the route meanwhile
    release.set()
    for thread in threads:
        thread.join(60)
    assert submitted == ["chart_answer"]
    assert {a.status_code for a in answers} == {200} and len({a.content for a in answers}) == 1


def _after(event, future):
    """A future that completes as `future` does, but not before `event` is set."""
    from concurrent.futures import Future

    held: Future = Future()

    def land(done):
        event.wait(30)
        if done.exception() is not None:
            held.set_exception(done.exception())
        else:
            held.set_result(done.result())

    future.add_done_callback(lambda done: threading.Thread(target=land, args=(done,), daemon=True).start())
    return held
