"""webhook leases: a delivery attempt in flight is a lease on its row (token and end), not a row lock held across the HTTP call; "send again" during one is remembered

Revision ID: 0005_webhook_leases
Revises: 0004_yellow
"""
from alembic import op
import sqlalchemy as sa


revision = '0005_webhook_leases'
down_revision = '0004_yellow'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('webhook_deliveries', schema=None) as batch_op:
        batch_op.add_column(sa.Column('claim_token', sa.Uuid(), nullable=True))
        batch_op.add_column(sa.Column('claimed_until', sa.DateTime(timezone=True), nullable=True))
        batch_op.add_column(sa.Column('send_again', sa.Boolean(), nullable=False, server_default=sa.false()))


def downgrade() -> None:
    with op.batch_alter_table('webhook_deliveries', schema=None) as batch_op:
        batch_op.drop_column('send_again')
        batch_op.drop_column('claimed_until')
        batch_op.drop_column('claim_token')
