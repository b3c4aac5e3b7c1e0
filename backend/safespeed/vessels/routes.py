from __future__ import annotations

import dataclasses
import uuid
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Depends, Header, Path, Request, Response, status

from ..accounts.deps import CurrentPrincipal, DbSession, ReadDb, VesselEditor, current_principal, read_by_hand
from ..api_types import Page, PageParams, is_json, json_body, path_parameter, query_model
from ..method.chart import DEFAULT_BANDS_M
from ..problems import Problem, invalid
from ..routing import AuthorisedFirstRoute
from . import access, charts, deps, engine, service
from .deps import VisibleVesselRead
from .limit_speed import estimate_limit_speed as briefing_limit_speed
from .schemas import (
    MAX_BANDS,
    WAVE_HEIGHT_MIN_M,
    AccelerationOut,
    ChartOut,
    ChartQuery,
    EstimateAccelerationRequest,
    EstimateChartOut,
    EstimateChartRequest,
    EstimateLimitSpeedRequest,
    LimitSpeedOut,
    RevisionOut,
    RevisionSummary,
    VesselCreate,
    VesselOut,
    VesselPatch,
)
from .voyage_routes import chart_options_for, route_of

router = APIRouter(tags=["vessels"], route_class=AuthorisedFirstRoute)


# The chart route comes first: routes are matched in order, and this is the one that is polled.
def _bands(text: str | None) -> list[float] | None:
    if text is None:
        return None
    try:
        bands = [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise invalid("bands", "bands must be comma-separated wave heights in metres", "e.g. 0.5,1,1.5,2") from None
    if not bands or any(not (WAVE_HEIGHT_MIN_M <= b <= 20) for b in bands):
        raise invalid("bands", "each band must be a wave height in metres", f">= {WAVE_HEIGHT_MIN_M:g} and <= 20")
    if len(bands) > MAX_BANDS:  # as options.bands_m of a body
        raise invalid("bands", f"{len(bands)} bands given", f"at most {MAX_BANDS} bands")
    return bands


def _named_as_queried(problem: Problem) -> Problem:
    def rename(text: str) -> str:
        for field, parameter in engine.CHART_QUERY_PARAMETERS.items():
            text = text.replace(field, parameter)
        return text

    return dataclasses.replace(
        problem,
        detail=rename(problem.detail) if problem.detail else problem.detail,
        errors=[dataclasses.replace(e, field=rename(e.field), message=rename(e.message)) for e in problem.errors],
    )


def _chart_response(answer: tuple[str, bytes], if_none_match: str | None) -> Response:
    """The digest names the chart's bytes for good, so a client may keep them (private: behind
    authentication) and ask again with If-None-Match (no-cache: tenancy and revocation are checked
    on every request) for a 304."""
    digest, body = answer
    headers = {"ETag": f'"{digest}"', "Cache-Control": charts.CACHE_CONTROL}
    if charts.not_modified(headers["ETag"], if_none_match):
        return Response(status_code=304, headers=headers)
    return Response(body, media_type="application/json", headers=headers)


_chart_vessel_id, _CHART_VESSEL_ID_DOC = path_parameter("vessel_id", uuid.UUID, "the vessel")
_chart_query, _CHART_QUERY_DOC = query_model(ChartQuery)
_CHART_QUERY_DOC["parameters"][:0] = [_CHART_VESSEL_ID_DOC]
_CHART_QUERY_DOC["parameters"].append(
    {
        "name": "If-None-Match",
        "in": "header",
        "required": False,
        "schema": {"type": "string"},
        "description": "the ETag of a copy the client holds: 304 if it is still the chart",
    }
)


async def _chart_inputs(request: Request) -> tuple[uuid.UUID, ChartQuery]:
    return _chart_vessel_id(request), await _chart_query(request) or ChartQuery()


# The chart bodies are cached canonical bytes: ChartOut and EstimateChartOut document them (tests hold real
# bodies to the models strictly); they are never validated or serialised again per request.
@router.get(
    "/vessels/{vessel_id}/chart",
    responses={200: {"model": ChartOut}, 304: {"description": "If-None-Match names this chart"}},
    openapi_extra=_CHART_QUERY_DOC,
)
async def get_chart(request: Request) -> Response:
    """The chart of a revision, the same JSON as `safespeed chart --json` plus digest, inputs,
    options and warnings. Without options, a submitted revision shows its submitted chart. A chart
    for options is computed, not stored. ETag of the chart's bytes; If-None-Match → 304."""
    # The endpoint safety-management systems poll: a warm chart costs one read on the event loop (who
    # is calling, which revision, its open submission's chart) and no engine run. The path, the query and
    # If-None-Match are read by hand (issue 27 asks for this to go).
    vessel_id, query = await read_by_hand(request, _chart_inputs)
    principal, found = await deps.principal_and_lookup(request, vessel_id, query.revision)
    given = {
        "mode": query.mode,
        "criterion": None
        if query.criterion is None and query.threshold_g is None and query.route_length_km is None
        else {
            "kind": query.criterion or "downward",
            "threshold_g": query.threshold_g,
            "route_length_km": query.route_length_km,
        },
        "bands_m": _bands(query.bands),
        "min_speed_kn": query.min_speed,
        "mitigation": query.mitigation,
        "seat_impact": query.seat_impact,
    }
    options: dict[str, Any] | None = {k: v for k, v in given.items() if v is not None} or None
    if_none_match = request.headers.get("If-None-Match")
    answer = charts.cached_answer(found) if options is None and query.route is None else None
    if answer is not None:
        return _chart_response(answer, if_none_match)

    def read(db) -> charts.Plan:
        nonlocal options
        if query.route is not None:
            access.require_operations_reader(principal)  # routes are the operator's own
            vessel = access.vessel_for_principal(db, principal, vessel_id)
            options = chart_options_for(
                route_of(db, vessel, query.route), options, (options or {}).get("bands_m") or list(DEFAULT_BANDS_M)
            )
        return charts.plan_chart(db, found, options)

    async with request.app.state.reads.session() as db:
        plan = await db.run(read)
    try:
        answer = await charts.answer_of(plan)
    except Problem as refused:
        raise _named_as_queried(refused) from None
    return _chart_response(answer, if_none_match)


_estimate_request, _ESTIMATE_BODY_DOC = json_body(EstimateChartRequest)


@router.post(
    "/estimate/chart", tags=["estimate"], responses={200: {"model": EstimateChartOut}}, openapi_extra=_ESTIMATE_BODY_DOC
)
async def estimate_chart(request: Request) -> Response:
    """The engine's chart for particulars + seat rows in the body (nothing stored). Answers are kept
    per process by the body's exact bytes: the same body again is answered without another engine run."""
    # The body is read by hand, after the caller is known (authorisation before validation), not
    # declared: FastAPI would decode and validate it on every request, and a hit needs neither. A miss
    # is validated as a declared body is (api_types.json_body) and computed in the chart engine's process.
    await current_principal(request)
    raw = await request.body()
    key = charts.estimate_key(raw)
    cached = charts.CACHE.get(key) if is_json(request) else None
    if cached is None:
        body = _estimate_request(request, raw)
        cached = await charts.computed(charts.estimate_body, *charts.estimate_inputs(body))
        charts.CACHE.put(key, cached)
    return Response(cached, media_type="application/json")


def _vessel_out(db, principal, vessel) -> tuple[VesselOut, str]:
    view = service.vessel_view(db, vessel, principal)
    return VesselOut.model_validate(view), service.etag(vessel, view["current_revision"]["number"])


def _vessel_response(db, principal, vessel, response: Response) -> VesselOut:
    out, response.headers["ETag"] = _vessel_out(db, principal, vessel)
    return out


def _vessels_page(db, principal, page: PageParams, archived: bool) -> Page[VesselOut]:
    vessels, total = service.list_vessels(db, principal, page.limit, page.offset, archived)
    items = [VesselOut.model_validate(view) for view in service.vessel_views(db, vessels, principal)]
    return Page[VesselOut](items=items, total=total, limit=page.limit, offset=page.offset)


@router.get("/vessels", response_model=Page[VesselOut])
async def list_vessels(
    principal: CurrentPrincipal, db: ReadDb, page: Annotated[PageParams, Depends()], archived: bool = False
) -> Page[VesselOut]:
    return await db.run(_vessels_page, principal, page, archived)


@router.post("/vessels", response_model=VesselOut, status_code=status.HTTP_201_CREATED)
def create_vessel(body: VesselCreate, principal: VesselEditor, db: DbSession, response: Response) -> VesselOut:
    vessel = service.create_vessel(db, principal, body)
    response.headers["Location"] = f"/api/v1/vessels/{vessel.id}"
    return _vessel_response(db, principal, vessel, response)


@router.get("/vessels/{vessel_id}", response_model=VesselOut)
async def get_vessel(
    vessel: VisibleVesselRead, principal: CurrentPrincipal, db: ReadDb, response: Response
) -> VesselOut:
    out, response.headers["ETag"] = await db.run(_vessel_out, principal, vessel)
    return out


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


def _revisions_page(db, vessel, principal, page: PageParams, include: str | None) -> Page[RevisionSummary]:
    revisions, total = service.list_revisions(db, vessel, page.limit, page.offset, principal)
    if include == "inputs":
        items = [RevisionSummary.model_validate(service.revision_snapshot(r)) for r in revisions]
    else:
        items = [
            RevisionSummary(
                number=r.number, name=r.name, locked=r.locked, created_at=r.created_at, created_by=r.created_by
            )
            for r in revisions
        ]
    return Page[RevisionSummary](items=items, total=total, limit=page.limit, offset=page.offset)


@router.get("/vessels/{vessel_id}/revisions", response_model=Page[RevisionSummary])
async def list_revisions(
    vessel: VisibleVesselRead,
    principal: CurrentPrincipal,
    db: ReadDb,
    page: Annotated[PageParams, Depends()],
    include: Literal["inputs"] | None = None,
) -> Page[RevisionSummary]:
    return await db.run(_revisions_page, vessel, principal, page, include)


def _revision_body(db, vessel, number: int, principal) -> str:
    revision = service.revision_of(db, vessel, number, principal)
    return engine.canonical_json(
        RevisionOut.model_validate(service.revision_snapshot(revision)).model_dump(mode="json")
    )


@router.get("/vessels/{vessel_id}/revisions/{number}", response_model=RevisionOut)
async def get_revision(
    vessel: VisibleVesselRead, principal: CurrentPrincipal, number: Annotated[int, Path(ge=1, le=1_000_000)], db: ReadDb
) -> Response:
    return Response(await db.run(_revision_body, vessel, number, principal), media_type="application/json")


@router.post("/estimate/acceleration", tags=["estimate"], response_model=AccelerationOut)
def estimate_acceleration(body: EstimateAccelerationRequest, principal: CurrentPrincipal) -> dict:
    return engine.acceleration(body.model_dump())


@router.post("/estimate/limit-speed", tags=["estimate"], response_model=LimitSpeedOut)
def estimate_limit_speed(body: EstimateLimitSpeedRequest, principal: CurrentPrincipal) -> dict:
    """Per (ss, H1/3) the speed a briefing gives: the lower of the limit for that sea and the cell of the
    default chart of the same inputs (suspend above its top band), with status and flags."""
    return briefing_limit_speed(body.model_dump())
