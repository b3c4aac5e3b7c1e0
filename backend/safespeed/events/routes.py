from __future__ import annotations

import uuid
from typing import Annotated, Literal

from fastapi import APIRouter, Depends, Query, Response, status

from ..accounts.deps import AppSettings, CurrentPrincipal, DbSession, ReadDb
from ..accounts.principal import Principal
from ..api_types import Page, PageParams
from ..routing import AuthorisedFirstRoute
from . import service
from .schemas import DeliveryOut, EventPage, WebhookCreate, WebhookCreated, WebhookOut

router = APIRouter(tags=["events"], route_class=AuthorisedFirstRoute)


async def webhook_admin(principal: CurrentPrincipal) -> Principal:
    """A dependency, so that a non-administrator gets 403 before the body is validated."""
    service.require_webhook_admin(principal)
    return principal


WebhookAdmin = Annotated[Principal, Depends(webhook_admin)]


def _events_page(db, principal, after: uuid.UUID | None, limit: int) -> EventPage:
    items, cursor = service.feed(db, principal, after, limit)
    return EventPage.model_validate({"items": items, "next_cursor": cursor})


@router.get("/events", response_model=EventPage)
async def events_feed(
    principal: CurrentPrincipal,
    db: ReadDb,
    after: uuid.UUID | None = None,
    limit: Annotated[int, Query(ge=1, le=500)] = 100,
) -> EventPage:
    """The events this organisation may see, oldest first, after the cursor (for systems that cannot
    receive webhooks). Poll with the previous page's next_cursor; the same payloads as the webhooks."""
    return await db.run(_events_page, principal, after, limit)


def _out(endpoint) -> WebhookOut:
    return WebhookOut.model_validate(service.webhook_view(endpoint))


def _webhooks_page(db, principal, page: PageParams) -> Page[WebhookOut]:
    items, total = service.list_webhooks(db, principal, page.limit, page.offset)
    return Page[WebhookOut](items=[_out(e) for e in items], total=total, limit=page.limit, offset=page.offset)


@router.get("/webhooks", response_model=Page[WebhookOut])
async def list_webhooks(
    principal: WebhookAdmin, db: ReadDb, page: Annotated[PageParams, Depends()]
) -> Page[WebhookOut]:
    return await db.run(_webhooks_page, principal, page)


@router.post("/webhooks", response_model=WebhookCreated, status_code=status.HTTP_201_CREATED)
def create_webhook(
    principal: WebhookAdmin, body: WebhookCreate, db: DbSession, settings: AppSettings
) -> WebhookCreated:
    endpoint, secret = service.create_webhook(db, principal, body.url, body.event_types, settings)
    return WebhookCreated(**service.webhook_view(endpoint), secret=secret)


def _webhook_out(db, principal, webhook_id: uuid.UUID) -> WebhookOut:
    return _out(service.webhook_for_principal(db, principal, webhook_id))


@router.get("/webhooks/{webhook_id}", response_model=WebhookOut)
async def get_webhook(webhook_id: uuid.UUID, principal: WebhookAdmin, db: ReadDb) -> WebhookOut:
    return await db.run(_webhook_out, principal, webhook_id)


@router.delete("/webhooks/{webhook_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_webhook(webhook_id: uuid.UUID, principal: WebhookAdmin, db: DbSession) -> Response:
    service.delete_webhook(db, principal, webhook_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


@router.post("/webhooks/{webhook_id}/enable", response_model=WebhookOut)
def enable_webhook(webhook_id: uuid.UUID, principal: WebhookAdmin, db: DbSession) -> WebhookOut:
    return _out(service.enable_webhook(db, principal, webhook_id))


def _deliveries_page(db, principal, webhook_id: uuid.UUID, page: PageParams, status: str | None) -> Page[DeliveryOut]:
    items, total = service.list_deliveries(db, principal, webhook_id, page.limit, page.offset, status)
    return Page[DeliveryOut](
        items=[DeliveryOut.model_validate(d) for d in items], total=total, limit=page.limit, offset=page.offset
    )


@router.get("/webhooks/{webhook_id}/deliveries", response_model=Page[DeliveryOut])
async def list_deliveries(
    webhook_id: uuid.UUID,
    principal: WebhookAdmin,
    db: ReadDb,
    page: Annotated[PageParams, Depends()],
    status: Literal["pending", "delivered", "failed", "cancelled"] | None = None,
) -> Page[DeliveryOut]:
    return await db.run(_deliveries_page, principal, webhook_id, page, status)


@router.post("/webhooks/{webhook_id}/deliveries/{delivery_id}/retry", response_model=DeliveryOut)
def retry_delivery(
    webhook_id: uuid.UUID, delivery_id: uuid.UUID, principal: WebhookAdmin, db: DbSession
) -> DeliveryOut:
    """Send again: the delivery is queued for now (same webhook-id)."""
    return DeliveryOut.model_validate(service.retry_delivery(db, principal, webhook_id, delivery_id))
