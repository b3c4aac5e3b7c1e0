from __future__ import annotations

import uuid
from typing import Annotated, Literal

import anyio.to_thread
from fastapi import APIRouter, Depends, Header, Path, Query, Response, status

from ..hardening import AuthorisedFirstRoute
from ..method.chart import DEFAULT_BANDS_M
from ..accounts.deps import CurrentPrincipal, DbSession, VesselEditor
from ..api_types import Page, PageParams
from ..problems import invalid
from . import charts, engine, service
from .deps import VisibleVessel
from .schemas import (
    MAX_BANDS,
    EstimateAccelerationRequest,
    EstimateChartRequest,
    EstimateLimitSpeedRequest,
    RevisionOut,
    RevisionSummary,
    VesselCreate,
    VesselOut,
    VesselPatch,
)

router = APIRouter(tags=["vessels"], route_class=AuthorisedFirstRoute)
estimate_router = APIRouter(prefix="/estimate", tags=["estimate"], route_class=AuthorisedFirstRoute)


def _vessel_response(db, principal, vessel, response: Response) -> VesselOut:
    view = service.vessel_view(db, vessel, principal)
    response.headers["ETag"] = service.etag(vessel, view["current_revision"]["number"])
    return VesselOut.model_validate(view)


@router.get("/vessels", response_model=Page[VesselOut])
def list_vessels(
    principal: CurrentPrincipal, db: DbSession, page: Annotated[PageParams, Depends()], archived: bool = False
) -> Page[VesselOut]:
    vessels, total = service.list_vessels(db, principal, page.limit, page.offset, archived)
    items = [VesselOut.model_validate(view) for view in service.vessel_views(db, vessels, principal)]
    return Page[VesselOut](items=items, total=total, limit=page.limit, offset=page.offset)


@router.post("/vessels", response_model=VesselOut, status_code=status.HTTP_201_CREATED)
def create_vessel(body: VesselCreate, principal: VesselEditor, db: DbSession, response: Response) -> VesselOut:
    vessel = service.create_vessel(db, principal, body)
    response.headers["Location"] = f"/api/v1/vessels/{vessel.id}"
    return _vessel_response(db, principal, vessel, response)


@router.get("/vessels/{vessel_id}", response_model=VesselOut)
def get_vessel(vessel: VisibleVessel, principal: CurrentPrincipal, db: DbSession, response: Response) -> VesselOut:
    return _vessel_response(db, principal, vessel, response)


@router.patch("/vessels/{vessel_id}", response_model=VesselOut)
def patch_vessel(
    vessel_id: uuid.UUID,
    body: VesselPatch,
    principal: VesselEditor,
    db: DbSession,
    response: Response,
    if_match: Annotated[str | None, Header()] = None,
) -> VesselOut:
    vessel = service.update_vessel(db, principal, vessel_id, body, if_match)
    return _vessel_response(db, principal, vessel, response)


@router.delete("/vessels/{vessel_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_vessel(vessel_id: uuid.UUID, principal: VesselEditor, db: DbSession) -> Response:
    service.delete_vessel(db, principal, vessel_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


@router.get("/vessels/{vessel_id}/revisions", response_model=Page[RevisionSummary])
def list_revisions(
    vessel: VisibleVessel, principal: CurrentPrincipal, db: DbSession, page: Annotated[PageParams, Depends()],
    include: Literal["inputs"] | None = None,
) -> Page[RevisionSummary]:
    revisions, total = service.list_revisions(db, vessel, page.limit, page.offset, principal)
    if include == "inputs":
        items = [RevisionSummary.model_validate(service.revision_snapshot(r)) for r in revisions]
    else:
        items = [RevisionSummary(number=r.number, name=r.name, locked=r.locked, created_at=r.created_at, created_by=r.created_by) for r in revisions]
    return Page[RevisionSummary](items=items, total=total, limit=page.limit, offset=page.offset)


@router.get("/vessels/{vessel_id}/revisions/{number}", response_model=RevisionOut)
def get_revision(vessel: VisibleVessel, principal: CurrentPrincipal, number: Annotated[int, Path(ge=1, le=1_000_000)],
                 db: DbSession) -> Response:
    revision = service.revision_of(db, vessel, number, principal)
    body = engine.canonical_json(RevisionOut.model_validate(service.revision_snapshot(revision)).model_dump(mode="json"))
    return Response(body, media_type="application/json")


def _bands(text: str | None) -> list[float] | None:
    if text is None:
        return None
    try:
        bands = [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise invalid("bands", "bands must be comma-separated wave heights in metres", "e.g. 0.5,1,1.5,2") from None
    if not bands or any(not (0 < b <= 20) for b in bands):
        raise invalid("bands", "each band must be a wave height in metres", "> 0 and <= 20")
    if len(bands) > MAX_BANDS:  # as options.bands_m of a body
        raise invalid("bands", f"{len(bands)} bands given", f"at most {MAX_BANDS} bands")
    return bands


def _chart_response(answer: tuple[str, bytes], if_none_match: str | None) -> Response:
    """The digest names the chart's bytes for good, so a client may keep them (private: behind
    authentication) and ask again with If-None-Match (no-cache: tenancy and revocation are checked
    on every request) for a 304."""
    digest, body = answer
    headers = {"ETag": f'"{digest}"', "Cache-Control": charts.CACHE_CONTROL}
    if charts.not_modified(headers["ETag"], if_none_match):
        return Response(status_code=304, headers=headers)
    return Response(body, media_type="application/json", headers=headers)


@router.get("/vessels/{vessel_id}/chart", responses={200: {"content": {"application/json": {}}}})
async def get_chart(
    vessel_id: uuid.UUID,
    principal: CurrentPrincipal,
    db: DbSession,
    if_none_match: Annotated[str | None, Header()] = None,
    revision: Annotated[int | None, Query(ge=1, le=1_000_000)] = None,
    mode: Literal["exact", "jci2014"] | None = None,
    criterion: Literal["downward", "upward", "hsc"] | None = None,
    threshold_g: Annotated[float | None, Query(gt=0, le=20, allow_inf_nan=False)] = None,
    route_length_km: Annotated[float | None, Query(gt=0, le=2000, allow_inf_nan=False)] = None,
    bands: Annotated[str | None, Query(max_length=200, description="comma-separated band upper edges [m]")] = None,
    min_speed: Annotated[float | None, Query(ge=0, le=100, allow_inf_nan=False)] = None,
    mitigation: bool | None = None,
    seat_impact: bool | None = None,
    route: Annotated[uuid.UUID | None, Query(description="a route of this vessel: voyage exposure over its encounters")] = None,
) -> Response:
    """The chart of a revision, the same JSON as `safespeed chart --json` plus digest, inputs,
    options and warnings. Without options, a submitted revision shows its submitted chart. A chart
    for options is computed, not stored. async: a warm chart costs one database round in a worker
    thread and no engine run; a cold one runs the engine in the bounded compute pool."""
    given = {
        "mode": mode,
        "criterion": None if criterion is None and threshold_g is None and route_length_km is None
        else {"kind": criterion or "downward", "threshold_g": threshold_g, "route_length_km": route_length_km},
        "bands_m": _bands(bands),
        "min_speed_kn": min_speed,
        "mitigation": mitigation,
        "seat_impact": seat_impact,
    }
    options = {k: v for k, v in given.items() if v is not None} or None

    def read() -> charts.Plan:
        nonlocal options
        if route is not None:
            from ..voyages.service import chart_options_for, route_of

            vessel = service.vessel_for_principal(db, principal, vessel_id)
            options = chart_options_for(route_of(db, vessel, route), options, (options or {}).get("bands_m") or list(DEFAULT_BANDS_M))
        plan = charts.plan_chart(db, charts.lookup(db, principal, vessel_id, revision), options)
        db.rollback()  # the read is over: no transaction is held while the engine runs
        return plan

    plan = await anyio.to_thread.run_sync(read)
    answer = plan.answer
    if answer is None:
        assert plan.inputs is not None and plan.options is not None
        chart = await charts.computed(charts.make_chart, plan.inputs, plan.options)
        answer = await anyio.to_thread.run_sync(charts.finish_chart, db, plan, chart)
    return _chart_response(answer, if_none_match)


@estimate_router.post("/chart", responses={200: {"content": {"application/json": {}}}})
async def estimate_chart(body: EstimateChartRequest, principal: CurrentPrincipal) -> Response:
    """The engine's chart for particulars + seat rows in the body (nothing stored); cached per process.
    async: a cache hit is answered on the event loop; an engine run goes to the compute pool."""
    inputs = charts.estimate_inputs(body)
    cached = charts.CACHE.get(charts.estimate_key(*inputs))
    if cached is None:
        cached = await charts.computed(charts.estimate_body, *inputs)
    return Response(cached, media_type="application/json")


@estimate_router.post("/acceleration")
def estimate_acceleration(body: EstimateAccelerationRequest, principal: CurrentPrincipal) -> dict:
    return engine.acceleration(body.model_dump())


@estimate_router.post("/limit-speed")
def estimate_limit_speed(body: EstimateLimitSpeedRequest, principal: CurrentPrincipal) -> dict:
    """Per (ss, H1/3) the speed a briefing gives: the lower of the limit for that sea and the cell of the
    default chart of the same inputs (suspend above its top band), with status and flags."""
    from ..voyages.service import estimate_limit_speed as briefing_limit_speed

    return briefing_limit_speed(body.model_dump())


router.include_router(estimate_router)
