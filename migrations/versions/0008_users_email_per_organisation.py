"""users' e-mail unique within an organisation, not across them (no cross-organisation address oracle)

Revision ID: 0007_users_email_per_org
Revises: 0006_webhook_secrets_sealed
"""
from alembic import op


revision = '0007_users_email_per_org'
down_revision = '0006_webhook_secrets_sealed'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('users', schema=None) as batch_op:
        batch_op.drop_constraint('uq_users_email', type_='unique')
        batch_op.create_unique_constraint(batch_op.f('uq_users_organisation_id_email'), ['organisation_id', 'email'])
        batch_op.create_index(batch_op.f('ix_users_email'), ['email'], unique=False)


def downgrade() -> None:
    # Fails while an address has accounts in two organisations: merge or remove them first.
    with op.batch_alter_table('users', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_users_email'))
        batch_op.drop_constraint(batch_op.f('uq_users_organisation_id_email'), type_='unique')
        batch_op.create_unique_constraint('uq_users_email', ['email'])
