"""The ASGI application. `create_app()` mounts every domain's router under /api/v1 and leaves `/`
and every other non-API path free for the browser app.

To extend: add a module path to ROUTER_MODULES (its `router` is mounted under /api/v1) or to
EXTENSION_MODULES (its `install(app)` runs last, e.g. to serve the browser app with a fallback)."""

from __future__ import annotations

import gc
import importlib
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any, Literal

import anyio.to_thread
from fastapi import FastAPI
from fastapi.responses import JSONResponse
from sqlalchemy import text
from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import Session, sessionmaker

from . import __version__, hardening
from .accounts.deps import DbSession
from .accounts.security import configure_password_hashing
from .api_types import ResponseModel
from .db import make_engine, make_session_factory
from .problems import PROBLEM_MEDIA_TYPE, PROBLEM_RESPONSES, Problem, install_handlers
from .reads import SessionReads, make_reads
from .settings import Settings, get_settings

API_PREFIX = "/api/v1"


class HealthOut(ResponseModel):
    status: Literal["ok"]
    version: str


class ReadyOut(ResponseModel):
    status: Literal["ready"]


# Routes are matched in this order; the vessels router (with the polled chart route first) leads.
ROUTER_MODULES: tuple[str, ...] = (
    "safespeed.vessels.routes",
    "safespeed.accounts.routes",
    "safespeed.approvals.routes",
    "safespeed.reports.routes",
    "safespeed.voyages.routes",
    "safespeed.forecasts.routes",
    "safespeed.recordings.routes",
    "safespeed.validation.routes",
    "safespeed.events.routes",
)
EXTENSION_MODULES: tuple[str, ...] = ("safespeed.api_docs", "safespeed.spa")


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    from .reports.routes import start_render_process

    worker = _start_event_worker(app)
    start_render_process()  # once per process: it serves every app of the process, and ends with it
    if getattr(app.state, "engine", None) is not None:
        _settle_memory()
    yield
    await app.state.reads.close()
    if worker is not None:
        await anyio.to_thread.run_sync(worker.stop)


# Measured on the polled chart route (2 workers, 16 connections): with Python's defaults (gen0 at 700),
# a full collection traversed every object of the loaded app every few seconds, 130-290 ms each with
# the event loop held: p99 80-135 ms against 12 ms. Objects alive after startup (modules, schemas,
# routes, compiled statements) are frozen out of collection, and gen0 runs less often, which also
# costs less CPU per request (0.42 -> 0.38 ms).
GC_THRESHOLDS = (20_000, 10, 10)


def _settle_memory() -> None:
    """After startup, for a serving process (not each test client): collect once, freeze the survivors."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)


def _start_event_worker(app: FastAPI):
    """The webhook delivery worker of this process (safespeed/events/delivery.py); not with the tests'
    session factory (a transaction of their own), nor when disabled in the settings."""
    settings = app.state.settings
    if not settings.events_worker_enabled or getattr(app.state, "engine", None) is None:
        return None
    from .events.delivery import DeliveryWorker

    worker = DeliveryWorker(settings)
    worker.start()
    return worker


def create_app(settings: Settings | None = None, *, session_factory: sessionmaker[Session] | None = None) -> FastAPI:
    """session_factory: for tests that run each request inside a transaction they roll back."""
    settings = settings or get_settings()
    app = FastAPI(
        lifespan=_lifespan,
        title="safespeed",
        version=__version__,
        summary="Lumbar-fracture-prevention bridge charts, their approval by the inspection body, and REST",
        openapi_url=f"{API_PREFIX}/openapi.json",
        docs_url=None,  # served by safespeed.api_docs from the pinned package, not a CDN
        redoc_url=None,
    )
    app.state.settings = settings
    configure_password_hashing(settings.password_hash_time_cost, settings.password_hash_memory_kib)
    if session_factory is None:
        app.state.engine = make_engine(
            settings.database_url, settings.database_pool_size, settings.database_max_overflow
        )
        session_factory = make_session_factory(app.state.engine)
        app.state.reads = make_reads(settings.database_url, settings.database_pool_size)
    else:
        app.state.reads = SessionReads(session_factory)
    app.state.session_factory = session_factory

    install_handlers(app)
    hardening.install(app, settings, API_PREFIX)

    for module in ROUTER_MODULES:
        imported = importlib.import_module(module)
        app.include_router(imported.router, prefix=API_PREFIX, responses=PROBLEM_RESPONSES)

    @app.get("/healthz", tags=["operations"])
    async def healthz() -> HealthOut:
        """The process is up (says nothing about the database)."""
        return HealthOut(status="ok", version=__version__)

    @app.get(
        "/readyz",
        tags=["operations"],
        response_model=ReadyOut,
        responses={503: {**PROBLEM_RESPONSES[503], "description": "the database is unreachable"}},
    )
    def readyz(db: DbSession) -> Any:
        """Ready to serve: the database answers. 503 otherwise, so a proxy takes this process out."""
        try:
            db.execute(text("SELECT 1"))
        except DBAPIError:
            problem = Problem(503, "Service Unavailable", "The database is unreachable.", headers={"Retry-After": "5"})
            return JSONResponse(problem.body(), status_code=503, media_type=PROBLEM_MEDIA_TYPE, headers=problem.headers)
        return ReadyOut(status="ready")

    for module in EXTENSION_MODULES:
        importlib.import_module(module).install(app)
    return app
