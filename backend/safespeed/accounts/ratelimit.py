"""Per-client rate limits for public endpoints, kept in the database (one upsert per request, atomic on
PostgreSQL and SQLite alike), so that they hold across any number of stateless app processes.

Each client has a bucket of `limit` requests that refills evenly over `window_s` (the generic cell rate
algorithm): a burst gets the same answer wherever it falls in time, where fixed windows let a burst that
straddles a window's end through twice."""

from __future__ import annotations

import math
import time

from sqlalchemy import case, delete, select
from sqlalchemy.dialects.postgresql import insert as pg_insert
from sqlalchemy.dialects.sqlite import insert as sqlite_insert
from sqlalchemy.orm import Session

from ..problems import Problem
from .models import RateBucket
from .service import client_key


def hit(db: Session, scope: str, client: str, limit: int, window_s: int) -> None:
    """Take one request from `client`'s bucket for `scope`; 429 with Retry-After (when the next request
    would be taken) once it is empty. Commits its own write (before the request's work). A refused request
    takes nothing, so a client that keeps knocking is let in again as the bucket refills."""
    now_s = time.time()
    interval_s = window_s / limit
    burst_s = window_s - interval_s
    key = f"{scope}:{client_key(client)}"[:80]
    start_s = case((RateBucket.full_at_s > now_s, RateBucket.full_at_s), else_=now_s)
    insert = pg_insert if db.get_bind().dialect.name == "postgresql" else sqlite_insert
    take = (
        insert(RateBucket)
        .values(key=key, full_at_s=now_s + interval_s)
        .on_conflict_do_update(
            index_elements=[RateBucket.key],
            set_={"full_at_s": start_s + interval_s},
            where=start_s - now_s <= burst_s,
        )
        .returning(RateBucket.full_at_s)
    )
    taken = db.execute(take).scalar_one_or_none()
    if taken is not None and taken <= now_s + interval_s:  # a full bucket: forget the clients that are full too
        db.execute(delete(RateBucket).where(RateBucket.full_at_s < now_s))
    db.commit()
    if taken is None:
        full_at_s = db.scalar(select(RateBucket.full_at_s).where(RateBucket.key == key)) or now_s
        db.commit()
        raise Problem(
            429,
            "Too Many Requests",
            "Too many requests from this client; wait before trying again.",
            headers={"Retry-After": str(max(1, math.ceil(full_at_s - burst_s - now_s)))},
        )
