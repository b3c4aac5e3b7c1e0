"""organisation yellow rule: what a yellow chart cell means (close the row, default; or min_speed)

Revision ID: 0004_yellow
Revises: 0004_rate_buckets
"""
from alembic import op
import sqlalchemy as sa


revision = '0004_yellow'
down_revision = '0004_rate_buckets'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('organisations', schema=None) as batch_op:
        batch_op.add_column(sa.Column('yellow_rule', sa.String(length=16), nullable=False, server_default='close'))


def downgrade() -> None:
    with op.batch_alter_table('organisations', schema=None) as batch_op:
        batch_op.drop_column('yellow_rule')
