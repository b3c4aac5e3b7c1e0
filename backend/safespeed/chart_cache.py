"""Per-process cache of stateless chart estimates (`POST /api/v1/estimate/chart`), as response bytes.

The key is a digest of everything the chart depends on (engine version, particulars, seat rows with
their ss, resolved options), so an edit of any input is a different key and nothing stale can be
served; there is nothing to invalidate. Workers keep their own copies (stateless across processes).
It sits behind authentication and validation: only a request that got that far reaches it."""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .engine_identity import ENGINE_VERSION
from .vessels import engine

MAX_ENTRIES = 512  # a chart body is ~10–40 kB: at most ~20 MB per worker


class LRU:
    def __init__(self, max_entries: int) -> None:
        self.max_entries = max_entries
        self._items: OrderedDict[str, bytes] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: str) -> bytes | None:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
                self.hits += 1
            return value

    def get_or_make(self, key: str, make: Callable[[], bytes]) -> bytes:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
                self.hits += 1
                return value
            self.misses += 1
        value = make()  # outside the lock: two threads may both compute a new key, harmlessly
        with self._lock:
            self._items[key] = value
            while len(self._items) > self.max_entries:
                self._items.popitem(last=False)
        return value


ESTIMATES = LRU(MAX_ENTRIES)


def estimate_key(particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]) -> str:
    return engine.sha256_hex(engine.canonical_json(
        {"engine": ENGINE_VERSION, "particulars": particulars, "seat_rows": rows, "options": options}
    ))


def estimate_inputs(request) -> tuple[dict[str, Any], list[dict], dict[str, Any]]:
    """(particulars, seat rows with ss, resolved options) of a validated EstimateChartRequest."""
    particulars = request.particulars.model_dump()
    rows = engine.seat_rows_with_ss([r.model_dump() for r in request.seat_rows], particulars["lpp_m"])
    return particulars, rows, engine.resolved_options(request.options.model_dump(), particulars)


def cached_estimate_body(particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]) -> bytes | None:
    """The estimate's body if this process has it (no engine run, so cheap enough for the event loop)."""
    return ESTIMATES.get(estimate_key(particulars, rows, options))


def estimate_body(particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]) -> bytes:
    """The estimate's response body: the engine's chart dict plus seat_rows, options and warnings."""

    def make() -> bytes:
        result = engine.compute_chart(particulars, rows, options)
        document = {**result, "seat_rows": list(rows), "options": dict(options), "warnings": engine.warnings_for(result["flags"])}
        return engine.canonical_json(document).encode()

    return ESTIMATES.get_or_make(estimate_key(particulars, rows, options), make)


# --- GET /api/v1/vessels/{id}/chart without options --------------------------------------------
# Chart records and revisions never change, so two maps stay true for the life of the process:
# chart id → (digest, body), and revision id → its chart under the default options. What can change
# (the current revision, an open submission, who may see the vessel) is read on every request, in one
# query, which also applies the tenancy rule; only then do the maps answer.

CHARTS: OrderedDict[object, tuple[str, bytes]] = OrderedDict()
DEFAULT_CHART_OF_REVISION: OrderedDict[object, object] = OrderedDict()
_maps_lock = threading.Lock()


@dataclass(frozen=True)
class Lookup:
    revision_id: object
    submitted_chart_id: object | None


# Plain SQL, built once: this runs on every chart request, and SQLAlchemy's statement building and
# ORM loading cost more than the query itself. The tenancy rule is vessels.service.visible_vessels'.
_LOOKUP_SQL = """
SELECT r.id AS id, (SELECT s.chart_id FROM submissions s
                    WHERE s.revision_id = r.id AND s.status IN ('submitted', 'approved')
                    ORDER BY s.submitted_at DESC LIMIT 1) AS chart_id
FROM vessel_revisions r JOIN vessels v ON v.id = r.vessel_id
WHERE v.id = :vessel_id AND r.number = COALESCE(:number, v.current_revision_number) AND {visible}
"""
_OPERATOR_SEES = "v.organisation_id = :organisation_id"
_INSPECTOR_SEES = "EXISTS (SELECT 1 FROM submissions s2 WHERE s2.vessel_id = v.id)"


def _lookup_statement(visible: str):
    from sqlalchemy import Integer, Uuid, bindparam, text

    return text(_LOOKUP_SQL.format(visible=visible)).bindparams(
        bindparam("vessel_id", type_=Uuid()), bindparam("number", type_=Integer()),
        *([bindparam("organisation_id", type_=Uuid())] if ":organisation_id" in visible else []),
    ).columns(id=Uuid(), chart_id=Uuid())


_STATEMENTS: dict[bool, object] = {}


def lookup_statement(inspector: bool):
    """The lookup for an inspector's principal, or for an operator's (limited to its organisation)."""
    statement = _STATEMENTS.get(inspector)
    if statement is None:
        statement = _STATEMENTS[inspector] = _lookup_statement(_INSPECTOR_SEES if inspector else _OPERATOR_SEES)
    return statement


def lookup_params(principal, vessel_id, revision_number: int | None) -> dict[str, Any]:
    params = {"vessel_id": vessel_id, "number": revision_number}
    if not principal.is_inspector:
        params["organisation_id"] = principal.organisation_id
    return params


def lookup(db, principal, vessel_id, revision_number: int | None) -> Lookup | None:
    """The revision and its open (submitted or approved) submission's chart, if the principal may see
    the vessel; None otherwise (the caller's full path then answers, with its 404)."""
    row = db.execute(lookup_statement(principal.is_inspector), lookup_params(principal, vessel_id, revision_number)).first()
    return None if row is None else Lookup(row[0], row[1])


def not_modified(etag: str, if_none_match: str | None) -> bool:
    """If-None-Match names this chart (its digest names its bytes for good, so a 304 is safe)."""
    return if_none_match is not None and etag in [tag.strip().removeprefix("W/") for tag in if_none_match.split(",")]


def cached(found: Lookup) -> tuple[str, bytes] | None:
    with _maps_lock:
        chart_id = found.submitted_chart_id or DEFAULT_CHART_OF_REVISION.get(found.revision_id)
        return CHARTS.get(chart_id) if chart_id is not None else None


def remember(found: Lookup | None, view) -> None:
    """After the full path answered: keep its chart, and note it as the revision's default chart
    when it is the chart of the default options (not a submission's chart of other options)."""
    digest, body = view.chart.digest, view.body
    default_options = engine.canonical_json(engine.resolved_options({}, _particulars(view.revision)))
    with _maps_lock:
        CHARTS[view.chart.id] = (digest, body)
        while len(CHARTS) > MAX_ENTRIES:
            CHARTS.popitem(last=False)
        if found is not None and view.chart.options_json == default_options:
            DEFAULT_CHART_OF_REVISION[found.revision_id] = view.chart.id
            while len(DEFAULT_CHART_OF_REVISION) > 8 * MAX_ENTRIES:
                DEFAULT_CHART_OF_REVISION.popitem(last=False)


def _particulars(revision) -> dict[str, Any]:
    from .vessels.service import particulars_of

    return particulars_of(revision)
