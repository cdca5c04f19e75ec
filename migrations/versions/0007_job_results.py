"""Large job results out of the job row: the ``job_results`` table (chunks of result parts).

A finished batch's case rows (NDJSON), a panel run's result document (JSON) and a wave run's
netCDF dataset are stored in ``job_results`` in chunks, written in the transaction that marks
the job done; ``jobs.result`` keeps a small summary and the index of the parts
(``stored_parts``).

Existing results are not moved: a ``jobs.result`` without ``stored_parts`` is read as before
(the service reads both places), so this migration is DDL only, quick on a large table, and a
worker of the previous release still finishing jobs during a rolling upgrade stays readable.
The downgrade folds the parts back into ``jobs.result`` (cases into ``cases``, the document
into the result, the netCDF file as ``netcdf_base64``) before dropping the table, so nothing is
lost either way.

Revision ID: 0007
Revises: 0005 (re-chained after 0006 at merge time)
Create Date: 2026-12-21
"""

from __future__ import annotations

import base64
import json

import sqlalchemy as sa
from alembic import op
from sqlalchemy.dialects import postgresql

revision = "0007"
down_revision = "0005"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "job_results",
        sa.Column("job_id", sa.String(36), nullable=False),
        sa.Column("part", sa.String(64), nullable=False),
        sa.Column("seq", sa.Integer(), autoincrement=False, nullable=False),
        sa.Column("media_type", sa.String(100), nullable=False),
        sa.Column("items", sa.Integer(), nullable=True),
        sa.Column("size_bytes", sa.Integer(), nullable=False),
        sa.Column("data", sa.LargeBinary(), nullable=False),
        sa.CheckConstraint("seq >= 0", name=op.f("ck_job_results_seq")),
        sa.CheckConstraint("size_bytes >= 0", name=op.f("ck_job_results_size_bytes")),
        sa.CheckConstraint("items IS NULL OR items >= 0", name=op.f("ck_job_results_items")),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], ondelete="CASCADE",
                                name=op.f("fk_job_results_job_id_jobs")),
        sa.PrimaryKeyConstraint("job_id", "part", "seq", name=op.f("pk_job_results")),
    )


def _folded(result: dict, parts: dict[str, bytes]) -> dict:
    """The single-cell result document of the releases before this one."""
    out = {k: v for k, v in result.items() if k != "stored_parts"}
    if "document" in parts:
        out = {k: v for k, v in json.loads(parts["document"]).items() if k != "dataset_ref"}
    if "cases" in parts:
        out["cases"] = [json.loads(line) for line in parts["cases"].splitlines() if line]
    if "dataset.nc" in parts:
        out["netcdf_base64"] = base64.b64encode(parts["dataset.nc"]).decode("ascii")
    return out


def downgrade() -> None:
    document = sa.JSON().with_variant(postgresql.JSONB(), "postgresql")
    jobs = sa.table("jobs", sa.column("id", sa.String(36)), sa.column("result", document))
    chunks = sa.table("job_results", sa.column("job_id", sa.String(36)),
                      sa.column("part", sa.String(64)), sa.column("seq", sa.Integer()),
                      sa.column("data", sa.LargeBinary()))
    connection = op.get_bind()
    job_ids = connection.execute(sa.select(chunks.c.job_id).distinct()).scalars().all()
    for job_id in job_ids:
        parts: dict[str, bytes] = {}
        for part, data in connection.execute(
                sa.select(chunks.c.part, chunks.c.data).where(chunks.c.job_id == job_id)
                .order_by(chunks.c.part, chunks.c.seq)):
            parts[part] = parts.get(part, b"") + bytes(data)
        result = connection.execute(sa.select(jobs.c.result).where(jobs.c.id == job_id)
                                    ).scalar_one_or_none()
        if isinstance(result, str):
            result = json.loads(result)
        connection.execute(sa.update(jobs).where(jobs.c.id == job_id)
                           .values(result=_folded(result or {}, parts)))
    op.drop_table("job_results")
