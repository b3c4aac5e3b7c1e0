"""recordings: measured evidence per vessel (raw file gzip-compressed, per-leg results as rows,
attachments to submissions)

Revision ID: 0003_recordings
Revises: 0003_forecast
"""
from alembic import op
import sqlalchemy as sa


revision = '0003_recordings'
down_revision = '0003_forecast'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('recordings',
    sa.Column('id', sa.Uuid(), nullable=False),
    sa.Column('vessel_id', sa.Uuid(), nullable=False),
    sa.Column('revision_number', sa.Integer(), nullable=False),
    sa.Column('filename', sa.String(length=255), nullable=False),
    sa.Column('size_bytes', sa.Integer(), nullable=False),
    sa.Column('sha256', sa.String(length=64), nullable=False),
    sa.Column('format', sa.String(length=30), nullable=False),
    sa.Column('sample_rate_hz', sa.Float(), nullable=False),
    sa.Column('duration_s', sa.Float(), nullable=False),
    sa.Column('seat_row', sa.String(length=200), nullable=True),
    sa.Column('ss', sa.Float(), nullable=False),
    sa.Column('speed_kn', sa.Float(), nullable=True),
    sa.Column('hs_m', sa.Float(), nullable=True),
    sa.Column('t1_s', sa.Float(), nullable=True),
    sa.Column('heading_deg', sa.Float(), nullable=True),
    sa.Column('encounters', sa.Integer(), nullable=False),
    sa.Column('beyond_1g_count', sa.Integer(), nullable=False),
    sa.Column('analysis_version', sa.Integer(), nullable=False),
    sa.Column('results_json', sa.Text(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('created_by', sa.String(length=320), nullable=False),
    sa.ForeignKeyConstraint(['vessel_id'], ['vessels.id'], name=op.f('fk_recordings_vessel_id_vessels')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_recordings'))
    )
    with op.batch_alter_table('recordings', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_recordings_vessel_id'), ['vessel_id'], unique=False)

    op.create_table('recording_files',
    sa.Column('recording_id', sa.Uuid(), nullable=False),
    sa.Column('compression', sa.String(length=10), nullable=False),
    sa.Column('data', sa.LargeBinary(), nullable=False),
    sa.ForeignKeyConstraint(['recording_id'], ['recordings.id'], name=op.f('fk_recording_files_recording_id_recordings'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('recording_id', name=op.f('pk_recording_files'))
    )
    op.create_table('recording_legs',
    sa.Column('id', sa.Uuid(), nullable=False),
    sa.Column('recording_id', sa.Uuid(), nullable=False),
    sa.Column('leg_index', sa.Integer(), nullable=False),
    sa.Column('start_s', sa.Float(), nullable=False),
    sa.Column('end_s', sa.Float(), nullable=False),
    sa.Column('speed_kn', sa.Float(), nullable=True),
    sa.Column('encounters', sa.Integer(), nullable=False),
    sa.Column('encounter_period_s', sa.Float(), nullable=True),
    sa.Column('down_mean_g', sa.Float(), nullable=True),
    sa.Column('down_significant_g', sa.Float(), nullable=True),
    sa.Column('down_tenth_g', sa.Float(), nullable=True),
    sa.Column('down_max_g', sa.Float(), nullable=True),
    sa.Column('down_max_1000_g', sa.Float(), nullable=True),
    sa.Column('down_max_1000_low_g', sa.Float(), nullable=True),
    sa.Column('down_max_1000_high_g', sa.Float(), nullable=True),
    sa.Column('up_significant_g', sa.Float(), nullable=True),
    sa.Column('up_max_g', sa.Float(), nullable=True),
    sa.Column('beyond_1g_count', sa.Integer(), nullable=False),
    sa.Column('beyond_1g_per_minute', sa.Float(), nullable=False),
    sa.Column('lift_offs', sa.Integer(), nullable=False),
    sa.Column('max_impact_velocity_mps', sa.Float(), nullable=True),
    sa.Column('predicted_down_significant_g', sa.Float(), nullable=True),
    sa.Column('predicted_down_max_1000_g', sa.Float(), nullable=True),
    sa.Column('ratio_max_1000', sa.Float(), nullable=True),
    sa.Column('ratio_max_1000_low', sa.Float(), nullable=True),
    sa.Column('ratio_max_1000_high', sa.Float(), nullable=True),
    sa.Column('prediction_flags', sa.Text(), nullable=False),
    sa.ForeignKeyConstraint(['recording_id'], ['recordings.id'], name=op.f('fk_recording_legs_recording_id_recordings'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_recording_legs'))
    )
    with op.batch_alter_table('recording_legs', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_recording_legs_recording_id'), ['recording_id'], unique=False)

    op.create_table('submission_recordings',
    sa.Column('submission_id', sa.Uuid(), nullable=False),
    sa.Column('recording_id', sa.Uuid(), nullable=False),
    sa.Column('attached_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('attached_by', sa.String(length=320), nullable=False),
    sa.ForeignKeyConstraint(['recording_id'], ['recordings.id'], name=op.f('fk_submission_recordings_recording_id_recordings')),
    sa.ForeignKeyConstraint(['submission_id'], ['submissions.id'], name=op.f('fk_submission_recordings_submission_id_submissions')),
    sa.PrimaryKeyConstraint('submission_id', 'recording_id', name=op.f('pk_submission_recordings'))
    )
    with op.batch_alter_table('submission_recordings', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_submission_recordings_recording_id'), ['recording_id'], unique=False)



def downgrade() -> None:
    with op.batch_alter_table('submission_recordings', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_submission_recordings_recording_id'))

    op.drop_table('submission_recordings')
    with op.batch_alter_table('recording_legs', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_recording_legs_recording_id'))

    op.drop_table('recording_legs')
    op.drop_table('recording_files')
    with op.batch_alter_table('recordings', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_recordings_vessel_id'))

    op.drop_table('recordings')
