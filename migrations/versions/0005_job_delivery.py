"""Reliable delivery: jobs remember when they were last enqueued; workers beat in a table of
their own; ``/readyz`` has a one-row table to prove that writes work.

- ``jobs.enqueued_at``: when the job's id was last put on the queue (``NULL``: the put failed);
  workers re-enqueue ``queued`` jobs whose last enqueue is old when the queue holds fewer
  messages than there are queued jobs (a Redis restarted empty), and those never enqueued.
- ``workers``: one row per live worker process, refreshed every heartbeat.
- ``readiness_probe``: one row (``id = 1``), updated by every ``/readyz``.

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-21
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0005"
down_revision = "0004"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("jobs") as batch:
        batch.add_column(sa.Column("enqueued_at", sa.DateTime(timezone=True), nullable=True))
    op.execute("UPDATE jobs SET enqueued_at = created_at WHERE status = 'queued'")
    op.create_table(
        "workers",
        sa.Column("id", sa.String(200), nullable=False),
        sa.Column("host", sa.String(200), nullable=False),
        sa.Column("pid", sa.Integer(), nullable=False),
        sa.Column("started_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("last_seen_at", sa.DateTime(timezone=True), nullable=False),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_workers")),
    )
    op.create_index(op.f("ix_workers_last_seen_at"), "workers", ["last_seen_at"])
    probe = op.create_table(
        "readiness_probe",
        sa.Column("id", sa.Integer(), autoincrement=False, nullable=False),
        sa.Column("checked_at", sa.DateTime(timezone=True), nullable=True),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_readiness_probe")),
    )
    op.bulk_insert(probe, [{"id": 1, "checked_at": None}])


def downgrade() -> None:
    op.drop_table("readiness_probe")
    op.drop_index(op.f("ix_workers_last_seen_at"), table_name="workers")
    op.drop_table("workers")
    with op.batch_alter_table("jobs") as batch:
        batch.drop_column("enqueued_at")
