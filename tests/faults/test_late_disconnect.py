"""A database connection killed between a route's last query and the session's closing rollback (a
PostgreSQL restart, a proxy timing out, an administrator's pg_terminate_backend): the client still gets
its complete answer, nothing escapes into the server, and the next requests find a healthy pool."""

from __future__ import annotations

from fastapi.testclient import TestClient
from sqlalchemy import create_engine, text

from safespeed.accounts.service import create_organisation, create_token
from safespeed.app import create_app
from safespeed.db import migrate
from tests.conftest import exship1_vessel_body, private_postgres_database, service_settings

API = "/api/v1"


def test_a_connection_killed_before_the_closing_rollback_breaks_no_response():
    """The read routes' sessions (the async read layer, safespeed/reads.py) end with a rollback."""
    with private_postgres_database() as url:
        settings = service_settings(url)
        migrate(settings)
        app = create_app(settings)
        admin = create_engine(url, isolation_level="AUTOCOMMIT")
        killed: list[int] = []
        reads = app.state.reads
        real_session = reads.session

        def killing_session():
            read_session = real_session()
            orm = read_session._session
            real_close = read_session.close

            async def close() -> None:
                if orm.in_transaction() and getattr(app.state, "kill_before_close", False):
                    connection = await orm.connection()
                    pid = (await connection.exec_driver_sql("SELECT pg_backend_pid()")).scalar()
                    with admin.connect() as terminate:
                        terminate.execute(text("SELECT pg_terminate_backend(:pid)"), {"pid": pid})
                    killed.append(pid)
                await real_close()

            read_session.close = close
            return read_session

        reads.session = killing_session
        try:
            with app.state.session_factory() as db:
                org = create_organisation(db, "Late Ferry", "operator")
                _, secret = create_token(db, None, org, "late", "editor")
                db.commit()
            headers = {"Authorization": f"Bearer {secret}"}
            with TestClient(app) as client:  # raises any exception that escapes the app
                vessel = client.post(f"{API}/vessels", json=exship1_vessel_body(), headers=headers).json()
                app.state.kill_before_close = True
                for path in (f"/vessels/{vessel['id']}", f"/vessels/{vessel['id']}/revisions", "/vessels", "/me"):
                    response = client.get(f"{API}{path}", headers=headers)
                    assert response.status_code == 200, (path, response.text[:300])
                    response.json()  # complete and well-formed
                app.state.kill_before_close = False
                assert len(killed) >= 4
                for _ in range(3):  # the pool hands out no dead connection
                    again = client.get(f"{API}/vessels/{vessel['id']}", headers=headers)
                    assert again.status_code == 200 and again.json()["id"] == vessel["id"]
        finally:
            app.state.engine.dispose()
            admin.dispose()
