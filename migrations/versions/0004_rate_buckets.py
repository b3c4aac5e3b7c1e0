"""rate buckets: the public endpoints' rate limits as per-client buckets, replacing fixed-window counts

Revision ID: 0004_rate_buckets
Revises: 0003_recordings
"""
from alembic import op
import sqlalchemy as sa


revision = '0004_rate_buckets'
down_revision = '0003_recordings'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('rate_buckets',
    sa.Column('key', sa.String(length=80), nullable=False),
    sa.Column('full_at_s', sa.Float(), nullable=False),
    sa.PrimaryKeyConstraint('key', name=op.f('pk_rate_buckets'))
    )
    op.drop_table('request_counts')


def downgrade() -> None:
    op.create_table('request_counts',
    sa.Column('key', sa.String(length=80), nullable=False),
    sa.Column('window', sa.BigInteger(), nullable=False),
    sa.Column('count', sa.Integer(), nullable=False),
    sa.PrimaryKeyConstraint('key', 'window', name=op.f('pk_request_counts'))
    )
    op.drop_table('rate_buckets')
