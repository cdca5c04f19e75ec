"""Stored UKC checks and transits.

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-21
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op
from sqlalchemy.dialects import postgresql

revision = "0004"
down_revision = "0003"
branch_labels = None
depends_on = None

ID = sa.String(36)
KIND = sa.String(32)


def upgrade() -> None:
    document = sa.JSON().with_variant(postgresql.JSONB(), "postgresql")
    op.create_table(
        "ukc_checks",
        sa.Column("id", ID, nullable=False),
        sa.Column("request_hash", sa.String(64), nullable=False),
        sa.Column("kind", KIND, nullable=False),
        sa.Column("request", document, nullable=False),
        sa.Column("result", document, nullable=False),
        sa.Column("ship_name", sa.String(200), nullable=True),
        sa.Column("verdict", KIND, nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("api_key_id", ID, nullable=True),
        sa.Column("job_id", ID, nullable=True),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_ukc_checks")),
        sa.ForeignKeyConstraint(["api_key_id"], ["api_keys.id"], ondelete="SET NULL",
                                name=op.f("fk_ukc_checks_api_key_id_api_keys")),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], ondelete="SET NULL",
                                name=op.f("fk_ukc_checks_job_id_jobs")),
    )
    op.create_index(op.f("ix_ukc_checks_request_hash"), "ukc_checks", ["request_hash"],
                    unique=True)
    op.create_index(op.f("ix_ukc_checks_ship_name"), "ukc_checks", ["ship_name"])
    op.create_index(op.f("ix_ukc_checks_created_at"), "ukc_checks", ["created_at"])
    op.create_index(op.f("ix_ukc_checks_job_id"), "ukc_checks", ["job_id"])


def downgrade() -> None:
    for index in ("ix_ukc_checks_job_id", "ix_ukc_checks_created_at", "ix_ukc_checks_ship_name",
                  "ix_ukc_checks_request_hash"):
        op.drop_index(op.f(index), table_name="ukc_checks")
    op.drop_table("ukc_checks")
