"""Tenancy: API keys, ships and jobs belong to a tenant; encounters and UKC checks record the
tenants that asked for them; jobs count their cases (the per-tenant quotas).

- ``api_keys.tenant``, ``ships.tenant``, ``jobs.tenant`` (indexed): the owning tenant; existing
  rows get the deployment's default tenant (``UKC_DEFAULT_TENANT``, ``default`` unless set).
- ``jobs.cases``: how many cases the job computes (0 for the jobs queued before).
- ``encounter_owners``, ``ukc_check_owners``: one ``(row, tenant)`` pair per tenant that asked
  for a stored encounter, check or transit (the rows themselves stay one shared cache); every
  existing row is given to the default tenant.

Revision ID: 0006_tenancy
Revises: 0005
Create Date: 2026-12-21
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

from app.core.config import get_settings
from app.models.tenant import TENANT_LENGTH, check_tenant

revision = "0006_tenancy"
down_revision = "0005"
branch_labels = None
depends_on = None

OWNED = ("api_keys", "ships", "jobs")
OWNER_TABLES = (("encounter_owners", "encounter_id", "encounters"),
                ("ukc_check_owners", "ukc_check_id", "ukc_checks"))


def upgrade() -> None:
    default = check_tenant(get_settings().default_tenant, "UKC_DEFAULT_TENANT")
    for table in OWNED:
        with op.batch_alter_table(table) as batch:
            batch.add_column(sa.Column("tenant", sa.String(TENANT_LENGTH), nullable=False,
                                       server_default=sa.text(f"'{default}'")))
        with op.batch_alter_table(table) as batch:
            batch.alter_column("tenant", server_default=None)
            batch.create_index(op.f(f"ix_{table}_tenant"), ["tenant"])
    with op.batch_alter_table("jobs") as batch:
        batch.add_column(sa.Column("cases", sa.Integer(), nullable=False,
                                   server_default=sa.text("0")))
        batch.create_check_constraint("cases", "cases >= 0")
    for table, column, parent in OWNER_TABLES:
        op.create_table(
            table,
            sa.Column(column, sa.String(36), nullable=False),
            sa.Column("tenant", sa.String(TENANT_LENGTH), nullable=False),
            sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
            sa.ForeignKeyConstraint([column], [f"{parent}.id"], ondelete="CASCADE",
                                    name=op.f(f"fk_{table}_{column}_{parent}")),
            sa.PrimaryKeyConstraint(column, "tenant", name=op.f(f"pk_{table}")),
        )
        op.create_index(f"ix_{table}_tenant_created_at", table, ["tenant", "created_at"])
        op.execute(sa.text(f"INSERT INTO {table} ({column}, tenant, created_at) "
                           f"SELECT id, :tenant, created_at FROM {parent}")
                   .bindparams(tenant=default))


def downgrade() -> None:
    for table, _column, _parent in reversed(OWNER_TABLES):
        op.drop_index(f"ix_{table}_tenant_created_at", table_name=table)
        op.drop_table(table)
    with op.batch_alter_table("jobs") as batch:
        batch.drop_constraint("cases", type_="check")
        batch.drop_column("cases")
    for table in reversed(OWNED):
        with op.batch_alter_table(table) as batch:
            batch.drop_index(op.f(f"ix_{table}_tenant"))
            batch.drop_column("tenant")
