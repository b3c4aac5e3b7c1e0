"""request counts: per-client request counts per time window (public endpoints' rate limits)

Revision ID: 0003_security
Revises: 0003_ux
"""
from alembic import op
import sqlalchemy as sa


revision = '0003_security'
down_revision = '0003_ux'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('request_counts',
    sa.Column('key', sa.String(length=80), nullable=False),
    sa.Column('window', sa.BigInteger(), nullable=False),
    sa.Column('count', sa.Integer(), nullable=False),
    sa.PrimaryKeyConstraint('key', 'window', name=op.f('pk_request_counts'))
    )


def downgrade() -> None:
    op.drop_table('request_counts')
