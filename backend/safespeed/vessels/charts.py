"""The chart service's read path: a vessel's chart (`GET /vessels/{id}/chart`, the sheets) and a stateless
estimate (`POST /estimate/chart`), one per-process cache (CACHE) behind both, and the chart engine's
process (COMPUTE) that computes cold charts.

One statement reads, under the tenancy rule, the revision asked for and its open submission's chart;
everything after keys off the revision id it returned. Reads store nothing. The cache holds only facts
that never change (a stored chart by id, a revision's default chart, a revision's chart for other
options, an estimate by request digest, a rendered sheet by ETag), so nothing in it is invalidated;
least recently used, bounded by CACHE_BYTES. Why the engine runs in a process: docs/bench.md."""

from __future__ import annotations

import asyncio
import functools
import hashlib
import threading
import uuid
from collections.abc import Callable, Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from cachetools import LRUCache
from sqlalchemy import Integer, Select, Uuid, and_, join, or_, select
from sqlalchemy.orm import Session, aliased

from ..accounts.models import Organisation
from ..accounts.principal import Principal
from ..engine_identity import ENGINE_VERSION as engine_version
from ..problems import Problem, not_found
from ..processes import ChildProcess, InFlight, settle_memory
from ..reads import Query, param
from . import engine
from .access import default_revision_number, readable_revisions, visible_vessels
from .models import Approval, ChartRecord, SeatRowRecord, Submission, Vessel, VesselRevision
from .revisions import particulars_of
from .stored_charts import chart_record

CACHE_BYTES = 64 * 2**20
COMPUTE_NICENESS = 5
"""Below the app (the JSON API first), above the renderer (a sheet's chart before the sheets' renders)."""
CACHE_CONTROL = "private, no-cache"
"""For a client's own copy of a chart or sheet: kept (behind authentication), revalidated every time."""
T = TypeVar("T")


def _size(value: object) -> int:
    if isinstance(value, bytes):
        return len(value) + 64
    if isinstance(value, tuple):
        return len(value[1]) + 128
    return 64


class _Cache:
    """A thread-safe LRU of at most max_bytes (the sheet and chart routes run in several threads)."""

    def __init__(self, max_bytes: int) -> None:
        self._items: LRUCache[Hashable, Any] = LRUCache(maxsize=max_bytes, getsizeof=_size)
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: Hashable) -> Any:
        with self._lock:
            value = self._items.get(key)
            if value is None:
                self.misses += 1
            else:
                self.hits += 1
            return value

    def put(self, key: Hashable, value: Any) -> None:
        with self._lock:
            self._items[key] = value

    def clear(self) -> None:
        with self._lock:
            self._items.clear()


CACHE = _Cache(CACHE_BYTES)


def _ready() -> None:
    """In the chart engine's process, before the first chart: the engine loaded and run once (numpy's
    and scipy's first calls), then the collector settled as in a serving process."""
    from ..method import Hull, SeatRow, build_chart

    build_chart(Hull(20.0, 4.0, 12.5), [SeatRow(7.0, "1")], 30.0)
    settle_memory()


COMPUTE = ChildProcess(COMPUTE_NICENESS, ready=_ready)
_COMPUTING = InFlight()


async def computed(function: Callable[..., T], *args: Any) -> T:
    """function(*args) in the chart engine's process, awaited from the event loop: a function of this
    package (it is named, not sent) of plain, picklable arguments and result."""
    return await asyncio.wrap_future(COMPUTE.submit(function, *args))


# --- the lookup ---------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Found:
    """What one statement read: the revision (by id, as read) and its open submission, if any."""

    vessel_id: uuid.UUID
    revision_id: uuid.UUID
    revision_number: int
    submission_id: uuid.UUID | None
    submitted_chart_id: uuid.UUID | None


def _open_submission(column):
    """A column of the revision's open submission (the latest submitted or approved), or of its approval."""
    submissions = select(column).select_from(Submission)
    if column.class_ is Approval:
        submissions = submissions.outerjoin(Approval, Approval.submission_id == Submission.id)
    return (
        submissions.where(Submission.revision_id == VesselRevision.id, Submission.status.in_(("submitted", "approved")))
        .order_by(Submission.submitted_at.desc())
        .limit(1)
        .scalar_subquery()
    )


def _reader(kind: str, organisation_id: Any = None) -> Principal:
    """A principal standing for any caller of one kind, its organisation a bind parameter (or a column of
    the statement): so that the tenancy rules (visible_vessels, readable_revisions) build each lookup
    statement once, not per request."""
    return Principal(
        organisation_id=param("organisation_id", Uuid()) if organisation_id is None else organisation_id,
        organisation_name="",
        organisation_kind=kind,
        role="viewer",
    )


def _kind(inspector: bool) -> str:
    return "inspector" if inspector else "operator"


_KINDS = (_kind(True), _kind(False))


def _readable_revision(reader: Principal, by_number: bool) -> Any:
    """Which revision of the vessel a reader of this kind reads: the tenancy rules and the number asked
    for (the current one without)."""
    number = param("number", Integer()) if by_number else default_revision_number(reader)
    return and_(visible_vessels(reader), readable_revisions(reader), VesselRevision.number == number)


LOOKUP_COLUMNS = (
    VesselRevision.id,
    VesselRevision.number,
    _open_submission(Submission.id),
    _open_submission(Submission.chart_id),
)


@functools.cache
def visible_query(inspector: bool) -> Query:
    return Query(
        select(Vessel.id).where(Vessel.id == param("vessel_id", Uuid()), visible_vessels(_reader(_kind(inspector))))
    )


def lookup_params(principal: Principal, vessel_id: uuid.UUID, revision_number: int | None) -> dict[str, Any]:
    params: dict[str, Any] = {"organisation_id": principal.organisation_id, "vessel_id": vessel_id}
    if revision_number is not None:
        params["number"] = revision_number
    return params


def found_of(vessel_id: uuid.UUID, row) -> Found:
    return Found(vessel_id, row[0], row[1], row[2], row[3])


def unreadable(visible_vessel: object) -> Problem:
    """404 for a revision not read: of the revision when the vessel is visible, else of the vessel."""
    return not_found("revision" if visible_vessel else "vessel")


def _sheet_state_columns() -> tuple[Any, ...]:
    """What a sheet's bytes depend on besides its chart: the approval of the open submission (number
    and status; none for a draft), the time zone and the yellow rule of the vessel's operator."""
    owner = aliased(Organisation)
    return (
        _open_submission(Approval.number),
        _open_submission(Approval.status),
        select(owner.time_zone).where(owner.id == Vessel.organisation_id).scalar_subquery(),
        select(owner.yellow_rule).where(owner.id == Vessel.organisation_id).scalar_subquery(),
    )


@functools.cache
def with_lookup(principal: Query, by_number: bool, sheet: bool) -> Query:
    """A principal statement (accounts.service) with the lookup joined on: one round trip for who is
    calling and which revision and chart they read (and, for a sheet, its approval state). The tenancy
    rules are built once for each kind of reader, their organisation the caller's column; the caller's
    kind picks one."""
    inspector, operator = (_readable_revision(_reader(kind, Organisation.id), by_number) for kind in _KINDS)
    is_inspector = Organisation.kind == _kind(True)  # as Principal.is_inspector: every other kind reads as an operator
    revisions = join(VesselRevision, Vessel, Vessel.id == VesselRevision.vessel_id)
    on = and_(
        Vessel.id == param("vessel_id", Uuid()), or_(and_(is_inspector, inspector), and_(~is_inspector, operator))
    )
    assert isinstance(principal.statement, Select)
    columns = LOOKUP_COLUMNS + (_sheet_state_columns() if sheet else ())
    return Query(principal.statement.add_columns(*columns).outerjoin(revisions, on))


@dataclass(frozen=True, slots=True)
class SheetState:
    """A sheet's approval state (None for a draft: no approval, or not yet), its time zone and what its
    yellow cells mean (the operator's yellow rule)."""

    approval_number: str | None
    approval_status: str | None
    time_zone: str
    yellow_rule: str


# --- charts -------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Inputs:
    """A revision's inputs to the engine, read in the request's transaction, used outside it."""

    vessel_id: uuid.UUID
    revision_id: uuid.UUID
    number: int
    name: str
    registration_number: str | None
    particulars: dict[str, Any]
    rows: list[dict[str, Any]]
    created_at: Any


def revision_inputs(db: Session, found: Found) -> Inputs:
    """The revision and its seat rows in one statement (one snapshot): a revision deleted meanwhile
    has no rows here, never a revision without its rows."""
    pairs = db.execute(
        select(VesselRevision, SeatRowRecord)
        .join(SeatRowRecord, SeatRowRecord.revision_id == VesselRevision.id)
        .where(VesselRevision.id == found.revision_id)
        .order_by(SeatRowRecord.position_index)
    ).all()
    if not pairs:  # deleted since the lookup
        raise not_found("vessel")
    revision = pairs[0][0]
    return Inputs(
        found.vessel_id,
        revision.id,
        revision.number,
        revision.name,
        revision.registration_number,
        particulars_of(revision),
        [
            {
                "label": r.label,
                "seats": r.seats,
                "position": {"ref": r.position_ref, "value": r.position_value},
                "ss": r.ss,
            }
            for _, r in pairs
        ],
        revision.created_at,
    )


def options_key(options: Mapping[str, Any]) -> str:
    return engine.sha256_hex(engine.canonical_json(options))


def make_chart(inputs: Inputs, options: dict[str, Any]) -> ChartRecord:
    """The engine's chart for a revision as a (not yet stored) record; pure CPU, for the pool."""
    result = engine.compute_chart(inputs.particulars, inputs.rows, options)
    return chart_record(
        inputs.vessel_id,
        inputs.revision_id,
        inputs.number,
        inputs.name,
        inputs.registration_number,
        inputs.particulars,
        inputs.rows,
        options,
        options_key(options),
        result,
    )


def chart_answer(
    inputs: Inputs, options: dict[str, Any], warning_fields: Mapping[str, str] = engine.FLAG_FIELDS
) -> tuple[str, bytes]:
    """(digest, body) of the engine's chart for a revision: the bytes body_of() gives for the same
    chart stored (for the chart engine's process)."""
    return body_of(make_chart(inputs, options), warning_fields)


def stored_chart(db: Session, revision_id: uuid.UUID, key: str) -> ChartRecord | None:
    return db.scalar(
        select(ChartRecord).where(
            ChartRecord.revision_id == revision_id,
            ChartRecord.options_key == key,
            ChartRecord.engine_version == engine_version,
        )
    )


def chart_document(chart: ChartRecord, warning_fields: Mapping[str, str] = engine.FLAG_FIELDS) -> dict[str, Any]:
    """The chart as the API returns it: the engine's dict (as `safespeed chart --json`) plus its
    digest, inputs, options and warnings."""
    import json

    result = json.loads(chart.result_json)
    return {
        **result,
        "digest": chart.digest,
        "inputs": json.loads(chart.inputs_json),
        "options": json.loads(chart.options_json),
        "warnings": engine.warnings_for(result["flags"], warning_fields),
    }


def body_of(chart: ChartRecord, warning_fields: Mapping[str, str] = engine.FLAG_FIELDS) -> tuple[str, bytes]:
    return chart.digest, engine.canonical_json(chart_document(chart, warning_fields)).encode()


def cached_stored(chart_id: uuid.UUID | None) -> tuple[str, bytes] | None:
    return None if chart_id is None else CACHE.get(("chart", chart_id))


def remember_stored(chart: ChartRecord) -> tuple[str, bytes]:
    answer = body_of(chart)
    CACHE.put(("chart", chart.id), answer)
    return answer


@dataclass(frozen=True, slots=True)
class Plan:
    """What the read found: the answer, or what is needed to compute it outside the transaction (and
    the cache key its answer is kept under)."""

    answer: tuple[str, bytes] | None
    inputs: Inputs | None = None
    options: dict[str, Any] | None = None
    key: tuple | None = None


def cached_answer(found: Found) -> tuple[str, bytes] | None:
    """The default answer for the revision `found` read, if this process holds it: a revision with
    an open submission shows the very chart submitted; otherwise its default-options chart."""
    if found.submitted_chart_id is not None:
        return cached_stored(found.submitted_chart_id)
    return CACHE.get(("default", found.revision_id))


def plan_chart(db: Session, found: Found, options_in: dict[str, Any] | None) -> Plan:
    """The read half of a chart request (no engine run, no write), for the revision `found` read: the
    answer of cached_answer() when it is cached, the stored chart when there is one, else what to compute."""
    if options_in is None:
        answer = cached_answer(found)
        if answer is not None:
            return Plan(answer)
        if found.submitted_chart_id is not None:
            return Plan(remember_stored(db.get_one(ChartRecord, found.submitted_chart_id)))
    inputs = revision_inputs(db, found)
    options = engine.resolved_options(options_in or {}, inputs.particulars)
    key = options_key(options)
    if options_in is not None:
        answer = CACHE.get(("options", found.revision_id, key))
        if answer is not None:
            return Plan(answer)
        return Plan(None, inputs, options, ("options", found.revision_id, key))
    existing = stored_chart(db, found.revision_id, key)
    if existing is not None:
        answer = body_of(existing)
        CACHE.put(("default", found.revision_id), answer)
        return Plan(answer)
    return Plan(None, inputs, options, ("default", found.revision_id))


async def answer_of(plan: Plan) -> tuple[str, bytes]:
    """The plan's answer: as read, or computed in the chart engine's process (once, however many ask
    meanwhile) and kept in this process (never stored: a read writes nothing)."""
    if plan.answer is not None:
        return plan.answer
    key, inputs, options = plan.key, plan.inputs, plan.options
    assert key is not None and inputs is not None and options is not None
    # A chart of a GET's query names its warnings by the query's parameters.
    fields = engine.QUERIED_CHART_FLAG_FIELDS if key[0] == "options" else engine.FLAG_FIELDS
    start = functools.partial(COMPUTE.submit, chart_answer, inputs, options, fields)
    return await asyncio.wrap_future(_COMPUTING.future(key, start, functools.partial(CACHE.put, key)))


# --- the sheet's view ---------------------------------------------------------------------------


@dataclass(frozen=True)
class SheetRead:
    """What a chart page or PDF needs, as read: the revision's inputs, its chart (or the plan to compute
    it), its approval (number, date, status, approving organisation), the operator's time zone and
    yellow rule."""

    inputs: Inputs
    plan: Plan
    approval: dict[str, Any] | None
    time_zone: str
    yellow_rule: str


def sheet_read(db: Session, found: Found, time_zone: str, yellow_rule: str) -> SheetRead:
    """The read half of the sheet of the revision `found` read, in the operator's `time_zone` and
    `yellow_rule` (from principal_and_sheet_state's one statement, which also named the ETag): its submitted chart
    if it has an open submission (with the approval, if any), otherwise its default-options chart."""
    inputs = revision_inputs(db, found)
    approval = None
    if found.submission_id is not None:
        row = db.execute(
            select(Approval.number, Approval.approved_at, Approval.status, Organisation.name)
            .join(Organisation, Organisation.id == Approval.approving_organisation_id)
            .where(Approval.submission_id == found.submission_id)
        ).first()
        if row is not None:
            approval = {"number": row[0], "date": row[1], "status": row[2], "organisation": row[3]}
    return SheetRead(inputs, plan_chart(db, found, None), approval, time_zone, yellow_rule)


# --- estimates ----------------------------------------------------------------------------------


def estimate_inputs(request) -> tuple[dict[str, Any], list[dict], dict[str, Any]]:
    """(particulars, seat rows with ss, resolved options) of a validated EstimateChartRequest."""
    particulars = request.particulars.model_dump()
    rows = engine.seat_rows_with_ss([r.model_dump() for r in request.seat_rows], particulars["lpp_m"])
    return particulars, rows, engine.resolved_options(request.options.model_dump(), particulars)


def estimate_key(body: bytes) -> tuple:
    """The cache key of an estimate: the request body's bytes and the engine version. A hit costs
    neither decoding nor validation; a body that does not validate is never kept. Two spellings of one
    input are two entries, each computed once."""
    return ("estimate", hashlib.sha256(engine_version.encode() + b"\n" + body).hexdigest())


def estimate_body(
    particulars: Mapping[str, Any], rows: Sequence[Mapping[str, Any]], options: Mapping[str, Any]
) -> bytes:
    """The estimate's response body (for the chart engine's process): the engine's chart dict plus
    seat_rows, options and warnings."""
    result = engine.compute_chart(particulars, rows, options)
    document = {
        **result,
        "seat_rows": list(rows),
        "options": dict(options),
        "warnings": engine.warnings_for(result["flags"]),
    }
    return engine.canonical_json(document).encode()


def not_modified(etag: str, if_none_match: str | None) -> bool:
    """If-None-Match names this representation (weak or strong; "*" matches any)."""
    if if_none_match is None:
        return False
    tags = [tag.strip().removeprefix("W/") for tag in if_none_match.split(",")]
    return etag in tags or "*" in tags
