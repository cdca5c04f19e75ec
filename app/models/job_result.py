"""The large parts of finished jobs' results, kept out of the job row.

A finished batch's case rows, a panel run's result document and a wave run's netCDF dataset
are stored here, in chunks of at most ``app.services.job_results.CHUNK_BYTES``, while the job
row (``jobs.result``) keeps only a small summary and the index of the parts (their names,
media types, sizes and item counts).  Every chunk is written in the same transaction as the
job's final status, so that "the job table is the truth" holds for the result as well: a job
is ``done`` with all of its parts, or not done.

Rows are keyed by ``(job_id, part, seq)``: the bytes of one part are its chunks' ``data`` in
``seq`` order.  A part made of records (the cases of a batch, NDJSON: one JSON document per
line) is cut at record boundaries and ``items`` counts the records of each chunk, so that a
page of records is read from the chunks that hold it only; a part of plain bytes (a netCDF
file) has ``items`` NULL.  The rows go with their job (``ON DELETE CASCADE``).
"""

from __future__ import annotations

from sqlalchemy import CheckConstraint, ForeignKey, Integer, LargeBinary, String
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import ID_LENGTH, Base

PART_LENGTH = 64
MEDIA_TYPE_LENGTH = 100


class JobResult(Base):
    """One chunk of one part of a finished job's result."""

    __tablename__ = "job_results"
    __table_args__ = (
        CheckConstraint("seq >= 0", name="seq"),
        CheckConstraint("size_bytes >= 0", name="size_bytes"),
        CheckConstraint("items IS NULL OR items >= 0", name="items"),
    )

    job_id: Mapped[str] = mapped_column(
        String(ID_LENGTH), ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    part: Mapped[str] = mapped_column(String(PART_LENGTH), primary_key=True)
    seq: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=False)
    media_type: Mapped[str] = mapped_column(String(MEDIA_TYPE_LENGTH))
    items: Mapped[int | None] = mapped_column(Integer)
    """Records in this chunk (NDJSON parts); ``None`` for a part of plain bytes."""
    size_bytes: Mapped[int] = mapped_column(Integer)
    data: Mapped[bytes] = mapped_column(LargeBinary, deferred=True)
