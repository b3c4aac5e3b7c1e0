"""A revision's stored charts: the record of a computed chart (its digest over inputs, options and outputs),
storing it once per (revision, options, engine version), and reissuing charts after an engine update."""

from __future__ import annotations

import uuid
from collections.abc import Callable
from typing import Any

from sqlalchemy import and_, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from .. import method
from ..engine_identity import ENGINE_VERSION as engine_version
from ..events import service as events
from ..problems import not_found
from . import engine
from .models import ChartRecord, Vessel, VesselRevision
from .revisions import particulars_of, seat_rows_of


def _chart_query(revision: VesselRevision, options_key: str):
    return select(ChartRecord).where(
        ChartRecord.revision_id == revision.id,
        ChartRecord.options_key == options_key,
        ChartRecord.engine_version == engine_version,
    )


def chart_record(
    vessel_id: uuid.UUID,
    revision_id: uuid.UUID,
    number: int,
    name: str,
    registration_number: str | None,
    particulars: dict[str, Any],
    rows: list[dict[str, Any]],
    options: dict[str, Any],
    options_key: str,
    result: dict[str, Any],
) -> ChartRecord:
    """A computed chart as a record (not added to any session), its digest over inputs, options and outputs."""
    inputs = {
        "vessel": {"id": str(vessel_id), "name": name, "registration_number": registration_number, "revision": number},
        "particulars": particulars,
        "seat_rows": rows,
    }
    digest = engine.sha256_hex(engine.canonical_json({"inputs": inputs, "options": options, "outputs": result}))
    return ChartRecord(
        revision_id=revision_id,
        options_key=options_key,
        engine_version=result["engine_version"],
        options_json=engine.canonical_json(options),
        inputs_json=engine.canonical_json(inputs),
        result_json=engine.canonical_json(result),
        digest=digest,
    )


def _store_chart(
    db: Session,
    vessel: Vessel,
    revision: VesselRevision,
    rows: list[dict[str, Any]],
    options: dict[str, Any],
    options_key: str,
    result: dict[str, Any],
) -> ChartRecord:
    chart = chart_record(
        vessel.id,
        revision.id,
        revision.number,
        revision.name,
        revision.registration_number,
        particulars_of(revision),
        rows,
        options,
        options_key,
        result,
    )
    try:
        with db.begin_nested():
            db.add(chart)
            db.flush()
    except IntegrityError:  # computed concurrently by another request: theirs is the same chart
        existing = db.scalar(_chart_query(revision, options_key))
        if existing is None:  # not a twin: the revision went away under us
            raise not_found("vessel") from None
        return existing
    return chart


def chart_for_revision(
    db: Session, vessel: Vessel, revision: VesselRevision, options_in: dict[str, Any] | None, *, store: bool = True
) -> ChartRecord:
    """The stored chart for these options and this engine version; if there is none, computed and
    stored (a write: a submission), or with store=False computed and not added to the session (a read)."""
    particulars = particulars_of(revision)
    options = engine.resolved_options(options_in or {}, particulars)
    options_key = engine.sha256_hex(engine.canonical_json(options))
    existing = db.scalar(_chart_query(revision, options_key))
    if existing is not None:
        return existing
    rows = seat_rows_of(revision)
    result = engine.compute_chart(particulars, rows, options)
    if not store:
        return chart_record(
            vessel.id,
            revision.id,
            revision.number,
            revision.name,
            revision.registration_number,
            particulars,
            rows,
            options,
            options_key,
            result,
        )
    return _store_chart(db, vessel, revision, rows, options, options_key, result)


REISSUE_BATCH_VESSELS = 2000


def reissue_charts(db: Session, progress: Callable[[int, int], None] | None = None) -> int:
    """Computes the default chart of every vessel's current revision that has none for this engine
    version (after an engine update: ENGINE_VERSION changes with the method's source), in vectorised
    batches of the engine; returns how many were made. progress(done, total) is told after each chart.

    Stored charts are never changed. A submitted or approved revision (locked) gets no new chart: what
    was submitted, or approved, is the chart of record until a new revision is submitted."""
    pending = []
    for vessel, revision in db.execute(
        select(Vessel, VesselRevision)
        .join(
            VesselRevision,
            and_(VesselRevision.vessel_id == Vessel.id, VesselRevision.number == Vessel.current_revision_number),
        )
        .where(VesselRevision.locked.is_(False))
        .order_by(Vessel.id)
    ).all():
        particulars = particulars_of(revision)
        options = engine.resolved_options({}, particulars)
        options_key = engine.sha256_hex(engine.canonical_json(options))
        if (
            db.scalar(
                select(ChartRecord.id).where(
                    ChartRecord.revision_id == revision.id,
                    ChartRecord.options_key == options_key,
                    ChartRecord.engine_version == engine_version,
                )
            )
            is None
        ):
            pending.append((vessel, revision, particulars, options, options_key))
    made = 0
    if progress is not None:
        progress(0, len(pending))
    for lo in range(0, len(pending), REISSUE_BATCH_VESSELS):
        batch = pending[lo : lo + REISSUE_BATCH_VESSELS]
        rows_of = [seat_rows_of(revision) for _, revision, _, _, _ in batch]
        requests = [
            method.ChartRequest(
                engine.hull(particulars),
                [method.SeatRow(r["ss"], r["label"]) for r in rows],
                particulars["service_speed_kn"],
                options["min_speed_kn"],
                options["bands_m"],
            )
            for (_, _, particulars, options, _), rows in zip(batch, rows_of)
        ]
        # The default options are the same for every vessel, so one batch serves them all.
        charts = method.build_charts(requests)
        stored = []
        for (vessel, revision, _, options, options_key), rows, chart in zip(batch, rows_of, charts):
            stored.append(
                (vessel, revision, _store_chart(db, vessel, revision, rows, options, options_key, chart.as_dict()))
            )
            made += 1
            if progress is not None:
                progress(made, len(pending))
        # The events last, just before the commit (emitting takes the event counter's lock; see events.emit).
        for vessel, revision, record_ in stored:
            events.emit(
                db,
                "chart.reissued",
                organisation_id=vessel.organisation_id,
                subject=vessel.id,
                data={
                    "vessel_id": vessel.id,
                    "revision": revision.number,
                    "chart_digest": record_.digest,
                    "engine_version": record_.engine_version,
                },
            )
        db.commit()
    return made
