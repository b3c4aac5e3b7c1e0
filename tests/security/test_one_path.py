"""The one request path of what safety-management systems poll (a bearer token's chart and estimate)
answers exactly as a browser session gets it: the same bytes and headers, 304s, tenancy, revocation
at once, and a lost database connection replaced by itself.

Four set-ups: the application's sessions on SQLite and on PostgreSQL (the tests' rolled-back
transaction), and PostgreSQL and SQLite as deployed (their own engine and request-path reads —
asyncpg, the sqlite3 thread pool — on a private database, committed for real)."""

from __future__ import annotations

import datetime as dt
import json
import uuid
from collections.abc import Iterator

import pytest
from sqlalchemy import create_engine, text, update
from sqlalchemy.engine import make_url

from safespeed.vessels import charts
from tests.conftest import Factory, deployed_app, exship1_vessel_body, private_postgres_database, service_settings

API = "/api/v1"
ESTIMATE = {k: v for k, v in exship1_vessel_body().items() if k in ("particulars", "seat_rows")}


@pytest.fixture(scope="module")
def deployed_postgres_url() -> Iterator[str]:
    from safespeed.db import migrate

    with private_postgres_database() as url:
        migrate(service_settings(url))
        yield url


@pytest.fixture(scope="module")
def deployed_sqlite_url(tmp_path_factory) -> str:
    from safespeed.db import migrate

    url = f"sqlite:///{tmp_path_factory.mktemp('deployed') / 'safespeed.db'}"
    migrate(service_settings(url))
    return url


@pytest.fixture
def deployed_factory(deployed_postgres_url) -> Iterator[Factory]:
    yield from deployed_app(deployed_postgres_url)


@pytest.fixture
def deployed_sqlite_factory(deployed_sqlite_url) -> Iterator[Factory]:
    yield from deployed_app(deployed_sqlite_url)


@pytest.fixture(params=["sqlite", "postgres", "deployed", "deployed-sqlite"])
def database(request):
    """conftest's backends, and two more: PostgreSQL and SQLite as deployed."""
    backend = {"deployed": "postgres", "deployed-sqlite": "sqlite"}.get(request.param, request.param)
    return request.getfixturevalue(f"{backend}_database")


@pytest.fixture
def lane(request, database) -> Factory:
    name = request.node.callspec.params["database"]
    if name == "deployed":
        return request.getfixturevalue("deployed_factory")
    if name == "deployed-sqlite":
        return request.getfixturevalue("deployed_sqlite_factory")
    return request.getfixturevalue("factory")


def _hits() -> int:
    return charts.CACHE.hits


def _head(response) -> dict[str, str]:
    return {k: v for k, v in response.headers.items() if k != "date"}


def test_a_token_chart_is_the_same_bytes_and_head_as_a_browser_gets(lane):
    org = lane.organisation()
    browser = lane.operator("editor", org)
    vessel = lane.vessel(browser)
    sms = lane.token_client(org)
    url = f"{API}/vessels/{vessel['id']}/chart"
    cold = sms.get(url)  # computed and stored
    before = _hits()
    warm, full = sms.get(url), browser.get(url)
    assert _hits() >= before + 2, "both warm reads came from the cache"
    assert warm.status_code == full.status_code == cold.status_code == 200
    assert warm.content == full.content == cold.content
    assert _head(warm) == _head(full) == _head(cold)
    assert warm.headers["etag"] == f'"{warm.json()["digest"]}"'
    assert warm.headers["content-type"] == "application/json"

    etag = warm.headers["etag"]
    token_304 = sms.get(url, headers={"If-None-Match": f'W/"other", {etag}'})
    browser_304 = browser.get(url, headers={"If-None-Match": f'W/"other", {etag}'})
    assert token_304.status_code == browser_304.status_code == 304 and token_304.content == b""
    assert _head(token_304) == _head(browser_304) and token_304.headers["etag"] == etag
    assert sms.get(url, headers={"If-None-Match": '"something else"'}).content == full.content


def test_a_cached_estimate_is_the_same_bytes_as_a_fresh_one(lane):
    org = lane.organisation()
    browser, sms = lane.operator("editor", org), lane.token_client(org)
    first = sms.post(f"{API}/estimate/chart", json=ESTIMATE)
    before = _hits()
    again, full = sms.post(f"{API}/estimate/chart", json=ESTIMATE), browser.post(f"{API}/estimate/chart", json=ESTIMATE)
    assert _hits() == before + 2
    assert again.status_code == full.status_code == first.status_code == 200
    assert again.content == full.content == first.content
    assert _head(again) == _head(full)

    changed = {**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "deadrise_deg": 13.0 + uuid.uuid4().int % 1000 / 1e4}}
    response = sms.post(f"{API}/estimate/chart", json=changed)
    assert response.status_code == 200 and response.content != again.content
    assert response.json()["hull"]["deadrise_deg"] == changed["particulars"]["deadrise_deg"]


@pytest.mark.parametrize("body, status", [
    ({**ESTIMATE, "seat_rows": []}, 422),
    ({**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "lpp_m": "twenty"}}, 422),
    ({**ESTIMATE, "seat_rows": [ESTIMATE["seat_rows"][0]] * 2}, 422),
    ({**ESTIMATE, "surplus": 1}, 422),
])
def test_bodies_the_route_refuses_get_a_problem_even_with_the_estimate_cached(lane, body, status):
    sms = lane.token_client(lane.organisation())
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200
    response = sms.post(f"{API}/estimate/chart", json=body)
    assert response.status_code == status and response.headers["content-type"] == "application/problem+json"
    assert response.json()["errors"], response.text
    broken = sms.post(f"{API}/estimate/chart", content=b'{"particulars": ', headers={"Content-Type": "application/json"})
    assert broken.status_code == 422 and broken.headers["content-type"] == "application/problem+json"


def test_a_cached_estimate_is_neither_decoded_nor_validated_but_its_caller_is_known(lane, monkeypatch):
    from safespeed.vessels import routes

    validated: list[bytes] = []
    validate = routes._estimate_request

    def counted(request, raw):
        validated.append(raw)
        return validate(request, raw)

    monkeypatch.setattr(routes, "_estimate_request", counted)
    sms = lane.token_client(lane.organisation())
    body = json.dumps({**ESTIMATE, "particulars": {**ESTIMATE["particulars"], "lpp_m": 19.0 + uuid.uuid4().int % 1000 / 1e4}})
    json_headers = {"Content-Type": "application/json"}
    first = sms.post(f"{API}/estimate/chart", content=body, headers=json_headers)
    again = sms.post(f"{API}/estimate/chart", content=body, headers=json_headers)
    assert first.status_code == again.status_code == 200 and again.content == first.content
    assert len(validated) == 1, "the second came from the cache, by the body's bytes"

    # The same bytes: without credentials 401, as text/plain 422 (not JSON by its Content-Type).
    assert lane.anonymous().post(f"{API}/estimate/chart", content=body, headers=json_headers).status_code == 401
    as_text = sms.post(f"{API}/estimate/chart", content=body, headers={"Content-Type": "text/plain"})
    assert as_text.status_code == 422 and as_text.headers["content-type"] == "application/problem+json"
    assert len(validated) == 2
    # Another spelling of the same input is another entry, with the same chart.
    spaced = sms.post(f"{API}/estimate/chart", content=body.replace(", ", ",  "), headers=json_headers)
    assert spaced.status_code == 200 and spaced.content == first.content and len(validated) == 3


def test_other_tenants_revoked_tokens_and_inspectors_before_submission_see_nothing_cached(lane):
    admin = lane.operator("org_admin")
    vessel = lane.vessel(admin)
    url = f"{API}/vessels/{vessel['id']}/chart"
    created = admin.post(f"{API}/tokens", json={"name": "sms"}).json()
    sms = lane.anonymous()
    sms.headers["Authorization"] = f"Bearer {created['token']}"
    assert sms.get(url).status_code == 200 and sms.get(url).status_code == 200  # warm
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200

    other_tenant = lane.token_client(lane.organisation())
    assert other_tenant.get(url).status_code == 404
    assert other_tenant.get(url).json()["title"] == "Not Found"
    assert other_tenant.get(url, params={"revision": 1}).status_code == 404
    inspector_org = lane.organisation("inspector")
    inspector = lane.token_client(inspector_org)
    assert inspector.get(url).status_code == 404
    forged = lane.anonymous()
    forged.headers["Authorization"] = f"Bearer {created['token']}x"
    assert forged.get(url).status_code == 401 and forged.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 401
    # Two Authorization headers: the first decides (here another tenant's token).
    twice = lane.anonymous().get(url, headers=[("Authorization", other_tenant.headers["Authorization"]),
                                               ("Authorization", f"Bearer {created['token']}")])
    assert twice.status_code == 404

    assert admin.delete(f"{API}/tokens/{created['id']}").status_code == 204
    assert sms.get(url).status_code == 401  # at once: every request asks the database
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 401
    assert sms.get(url).headers["www-authenticate"].startswith("Bearer")

    submitted = admin.post(f"{API}/vessels/{vessel['id']}/submissions", json={})
    assert submitted.status_code == 201
    seen = inspector.get(url)
    assert seen.status_code == 200 and seen.json()["digest"] == submitted.json()["chart_digest"]
    assert inspector.get(url).content == seen.content


def test_an_edit_is_never_served_stale(lane):
    org = lane.organisation()
    editor, sms = lane.operator("editor", org), lane.token_client(org)
    vessel = lane.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert sms.get(url).status_code == 200
    first = sms.get(url)
    etag = editor.get(f"{API}/vessels/{vessel['id']}").headers["ETag"]
    assert editor.patch(f"{API}/vessels/{vessel['id']}", json={"particulars": {"service_speed_kn": 28.0}},
                        headers={"If-Match": etag}).status_code == 200
    after = sms.get(url)
    assert after.json()["service_speed_kn"] == 28.0 and after.json()["digest"] != first.json()["digest"]
    assert sms.get(url, headers={"If-None-Match": first.headers["etag"]}).status_code == 200
    assert sms.get(url).content == after.content


def test_a_token_whose_last_use_is_due_has_it_recorded_and_reads_write_nothing_else(lane):
    from safespeed.accounts.models import ApiToken
    from safespeed.accounts.security import secret_hash

    org = lane.organisation()
    editor, sms = lane.operator("editor", org), lane.token_client(org)
    vessel = lane.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert sms.get(url).status_code == 200
    long_ago = dt.datetime(2020, 1, 1, tzinfo=dt.timezone.utc)
    secret = sms.headers["Authorization"].split()[1]
    lane.db.execute(update(ApiToken).where(ApiToken.token_hash == secret_hash(secret)).values(last_used_at=long_ago))
    lane.db.commit()
    assert sms.get(url).status_code == 200
    lane.db.expire_all()
    used = lane.db.scalar(text("SELECT last_used_at FROM api_tokens WHERE token_hash = :h"), {"h": secret_hash(secret)})
    assert used is not None and str(used)[:4] != "2020"
    assert sms.get(url).status_code == 200
    again = lane.db.scalar(text("SELECT last_used_at FROM api_tokens WHERE token_hash = :h"), {"h": secret_hash(secret)})
    assert again == used, "written at most once a minute"


def test_lost_connections_are_replaced_and_the_chart_still_answers(deployed_factory, deployed_postgres_url):
    org = deployed_factory.organisation()
    editor, sms = deployed_factory.operator("editor", org), deployed_factory.token_client(org)
    vessel = deployed_factory.vessel(editor)
    url = f"{API}/vessels/{vessel['id']}/chart"
    expected = sms.get(url).content
    assert sms.get(url).content == expected and sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200

    killer = create_engine(make_url(deployed_postgres_url).set(database="test"), isolation_level="AUTOCOMMIT")
    with killer.connect() as connection:
        killed = connection.execute(text(
            "SELECT count(pg_terminate_backend(pid)) FROM pg_stat_activity WHERE datname = :name AND pid <> pg_backend_pid()"
        ), {"name": make_url(deployed_postgres_url).database}).scalar()
    killer.dispose()
    assert killed >= 1
    deployed_factory.db.rollback()

    for _ in range(deployed_factory.app.state.settings.database_pool_size + 2):
        response = sms.get(url)
        assert response.status_code == 200 and response.content == expected
    assert sms.post(f"{API}/estimate/chart", json=ESTIMATE).status_code == 200


class _CountingReads:
    """The app's request-path reads, counting the statements run."""

    def __init__(self, reads) -> None:
        self.reads, self.statements = reads, []

    async def first(self, query, **params):
        self.statements.append(query)
        return await self.reads.first(query, **params)

    async def execute(self, query, **params):
        self.statements.append(query)
        return await self.reads.execute(query, **params)

    def session(self):
        return self.reads.session()

    async def close(self) -> None:
        await self.reads.close()


def test_a_warm_chart_is_one_read_for_a_token_a_session_and_the_inspection_body(lane, monkeypatch):
    """Who is calling and which revision and chart they read come back in one statement."""
    org = lane.organisation()
    browser, sms = lane.operator("editor", org), lane.token_client(org)
    vessel = lane.vessel(browser)
    url = f"{API}/vessels/{vessel['id']}/chart"
    assert sms.get(url).status_code == 200 and browser.get(url).status_code == 200  # cold, and the last use noted
    counting = _CountingReads(lane.app.state.reads)
    monkeypatch.setattr(lane.app.state, "reads", counting)
    for client in (sms, browser):
        counting.statements.clear()
        assert client.get(url).status_code == 200
        assert client.get(url, params={"revision": 1}).status_code == 200
        assert len(counting.statements) == 2, counting.statements

    inspector = lane.token_client(lane.organisation("inspector"))
    assert inspector.get(url).status_code == 404
    assert browser.post(f"{API}/vessels/{vessel['id']}/submissions", json={}).status_code == 201
    assert inspector.get(url).status_code == 200
    counting.statements.clear()
    assert inspector.get(url).status_code == 200
    assert len(counting.statements) == 1, counting.statements


def test_a_malformed_vessel_id_or_query_is_401_without_credentials_and_422_with(lane):
    sms = lane.token_client(lane.organisation())
    for path, field in (("/vessels/not-a-uuid/chart", "vessel_id"), (f"/vessels/{uuid.uuid4()}/chart?revision=x", "revision")):
        assert lane.anonymous().get(API + path).status_code == 401
        refused = sms.get(API + path)
        assert refused.status_code == 422 and refused.headers["content-type"] == "application/problem+json"
        assert [error["field"] for error in refused.json()["errors"]] == [field], refused.text
