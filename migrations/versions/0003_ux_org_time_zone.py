"""organisation time zone: times on screens and sheets in the organisation's zone (default Asia/Tokyo)

Revision ID: 0003_ux
Revises: 0002
"""
from alembic import op
import sqlalchemy as sa


revision = '0003_ux'
down_revision = '0002'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('organisations', schema=None) as batch_op:
        batch_op.add_column(sa.Column('time_zone', sa.String(length=64), nullable=False, server_default='Asia/Tokyo'))


def downgrade() -> None:
    with op.batch_alter_table('organisations', schema=None) as batch_op:
        batch_op.drop_column('time_zone')
