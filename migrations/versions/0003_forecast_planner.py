"""departure planner: route waypoints and timetable, forecasts per route, provider per organisation

Revision ID: 0003_forecast
Revises: 0003_events
"""
from alembic import op
import sqlalchemy as sa


revision = '0003_forecast'
down_revision = '0003_events'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('voyage_routes', schema=None) as batch_op:
        batch_op.add_column(sa.Column('waypoints_json', sa.Text(), nullable=False, server_default='[]'))
        batch_op.add_column(sa.Column('timetable_json', sa.Text(), nullable=False, server_default='[]'))
        batch_op.add_column(sa.Column('timezone', sa.String(length=64), nullable=False, server_default='Asia/Tokyo'))
    with op.batch_alter_table('voyage_routes', schema=None) as batch_op:
        # The server defaults only fill the rows already there; the model sets the values from now on.
        batch_op.alter_column('waypoints_json', server_default=None)
        batch_op.alter_column('timetable_json', server_default=None)
        batch_op.alter_column('timezone', server_default=None)
    op.create_table('forecast_providers',
    sa.Column('organisation_id', sa.Uuid(), nullable=False),
    sa.Column('kind', sa.String(length=40), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_by', sa.String(length=320), nullable=False),
    sa.ForeignKeyConstraint(['organisation_id'], ['organisations.id'], name=op.f('fk_forecast_providers_organisation_id_organisations')),
    sa.PrimaryKeyConstraint('organisation_id', name=op.f('pk_forecast_providers'))
    )
    op.create_table('route_forecasts',
    sa.Column('id', sa.Uuid(), nullable=False),
    sa.Column('route_id', sa.Uuid(), nullable=False),
    sa.Column('format', sa.String(length=20), nullable=False),
    sa.Column('source', sa.String(length=500), nullable=False),
    sa.Column('issued_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('valid_from', sa.DateTime(timezone=True), nullable=False),
    sa.Column('valid_until', sa.DateTime(timezone=True), nullable=False),
    sa.Column('sampled_json', sa.Text(), nullable=False),
    sa.Column('digest', sa.String(length=64), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('created_by', sa.String(length=320), nullable=False),
    sa.ForeignKeyConstraint(['route_id'], ['voyage_routes.id'], name=op.f('fk_route_forecasts_route_id_voyage_routes'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_route_forecasts'))
    )
    op.create_index('ix_route_forecasts_route_issued', 'route_forecasts', ['route_id', 'issued_at'], unique=False)


def downgrade() -> None:
    op.drop_index('ix_route_forecasts_route_issued', table_name='route_forecasts')
    op.drop_table('route_forecasts')
    op.drop_table('forecast_providers')
    with op.batch_alter_table('voyage_routes', schema=None) as batch_op:
        batch_op.drop_column('timezone')
        batch_op.drop_column('timetable_json')
        batch_op.drop_column('waypoints_json')
