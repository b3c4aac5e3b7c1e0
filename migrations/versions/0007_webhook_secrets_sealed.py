"""webhook secrets sealed: the signing secrets encrypted at rest (Fernet, keys from the settings), the rows already there sealed

Revision ID: 0006_webhook_secrets_sealed
Revises: 0005_webhook_leases
"""
from alembic import context, op
import sqlalchemy as sa


revision = '0006_webhook_secrets_sealed'
down_revision = '0005_webhook_leases'
branch_labels = None
depends_on = None

endpoints = sa.table('webhook_endpoints', sa.column('id', sa.Uuid()), sa.column('secret', sa.Text()))


def _settings():
    # `safespeed migrate` hands in its settings (their keys seal); plain `alembic` reads the environment.
    from safespeed.settings import Settings

    return context.config.attributes.get('settings') or Settings()


def _rewrite(change) -> None:
    connection = op.get_bind()
    settings = _settings()
    for endpoint_id, secret in connection.execute(sa.select(endpoints.c.id, endpoints.c.secret)).all():
        connection.execute(endpoints.update().where(endpoints.c.id == endpoint_id).values(secret=change(settings, secret)))


def upgrade() -> None:
    from safespeed.events.sealing import seal

    with op.batch_alter_table('webhook_endpoints', schema=None) as batch_op:
        batch_op.alter_column('secret', existing_type=sa.String(length=100), type_=sa.Text(), existing_nullable=False)
    _rewrite(seal)


def downgrade() -> None:
    from safespeed.events.sealing import unseal

    _rewrite(unseal)
    with op.batch_alter_table('webhook_endpoints', schema=None) as batch_op:
        batch_op.alter_column('secret', existing_type=sa.Text(), type_=sa.String(length=100), existing_nullable=False)
