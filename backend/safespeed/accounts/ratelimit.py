"""Per-client rate limits for public endpoints, counted in the database (one upsert per request, atomic on
PostgreSQL and SQLite alike), so that they hold across any number of stateless app processes."""

from __future__ import annotations

import time

from sqlalchemy import delete
from sqlalchemy.dialects.postgresql import insert as pg_insert
from sqlalchemy.dialects.sqlite import insert as sqlite_insert
from sqlalchemy.orm import Session

from ..problems import Problem
from .models import RequestCount
from .service import client_key


def hit(db: Session, scope: str, client: str, limit: int, window_s: int) -> None:
    """Count this request of `client` for `scope`; 429 with Retry-After once it is over `limit` in the
    current window of `window_s` seconds. Commits its own count (before the request's work)."""
    now = time.time()
    window = int(now // window_s)
    insert = pg_insert if db.get_bind().dialect.name == "postgresql" else sqlite_insert
    new_count = insert(RequestCount).values(key=f"{scope}:{client_key(client)}"[:80], window=window, count=1)
    statement = new_count.on_conflict_do_update(
        index_elements=[RequestCount.key, RequestCount.window], set_={"count": RequestCount.count + 1}
    ).returning(RequestCount.count)
    count = db.execute(statement).scalar_one()
    if count == 1:  # a new window for this client: the table keeps only the current and the last
        db.execute(delete(RequestCount).where(RequestCount.window < window - 1))
    db.commit()
    if count > limit:
        retry = max(1, int((window + 1) * window_s - now) + 1)
        raise Problem(
            429,
            "Too Many Requests",
            "Too many requests from this client; wait before trying again.",
            headers={"Retry-After": str(retry)},
        )
