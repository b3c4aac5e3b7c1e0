"""Two editors PATCH the same revision at the same moment: exactly one wins, the other gets 412."""

from __future__ import annotations

import threading

from fastapi.testclient import TestClient

from safespeed.accounts.service import create_organisation, create_token
from safespeed.app import create_app
from safespeed.db import migrate
from tests.conftest import exship1_vessel_body, service_settings

ATTEMPTS = 5


def test_exactly_one_of_two_concurrent_patches_wins(empty_database_url):
    settings = service_settings(empty_database_url)
    migrate(settings)
    app = create_app(settings)
    with app.state.session_factory() as db:
        org = create_organisation(db, "Concurrent Ferry", "operator")
        _, secret = create_token(db, None, org, "editor", "editor")
        db.commit()
    headers = {"Authorization": f"Bearer {secret}"}
    with TestClient(app) as setup:
        vessel = setup.post("/api/v1/vessels", json=exship1_vessel_body(), headers=headers).json()
        url = f"/api/v1/vessels/{vessel['id']}"
        for attempt in range(ATTEMPTS):
            etag = setup.get(url, headers=headers).headers["ETag"]
            barrier = threading.Barrier(2)
            statuses: list[int] = []

            def edit(name: str) -> None:
                with TestClient(app) as client:
                    barrier.wait()
                    response = client.patch(url, json={"name": name}, headers={**headers, "If-Match": etag})
                    statuses.append(response.status_code)

            threads = [threading.Thread(target=edit, args=(f"editor {i} try {attempt}",)) for i in range(2)]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join()
            assert sorted(statuses) == [200, 412], statuses
        revisions = setup.get(f"{url}/revisions", headers=headers).json()
        assert revisions["total"] == 1 + ATTEMPTS
        assert [r["number"] for r in revisions["items"]] == list(range(1, ATTEMPTS + 2))
    app.state.engine.dispose()
