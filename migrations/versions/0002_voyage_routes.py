"""voyage routes: a vessel's routes (length, typical mean period per wave band)

Revision ID: 0002
Revises: 0001
"""
from alembic import op
import sqlalchemy as sa


revision = '0002'
down_revision = '0001'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('voyage_routes',
    sa.Column('id', sa.Uuid(), nullable=False),
    sa.Column('vessel_id', sa.Uuid(), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('length_km', sa.Float(), nullable=False),
    sa.Column('band_periods_json', sa.Text(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('created_by', sa.String(length=320), nullable=False),
    sa.ForeignKeyConstraint(['vessel_id'], ['vessels.id'], name=op.f('fk_voyage_routes_vessel_id_vessels')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_voyage_routes'))
    )
    with op.batch_alter_table('voyage_routes', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_voyage_routes_vessel_id'), ['vessel_id'], unique=False)


def downgrade() -> None:
    with op.batch_alter_table('voyage_routes', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_voyage_routes_vessel_id'))
    op.drop_table('voyage_routes')
