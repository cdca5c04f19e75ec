"""Background jobs (panel runs, batches): their state, progress and outcome."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import CheckConstraint, Float, ForeignKey, String, Text, false, text
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import (
    ID_LENGTH,
    KIND_LENGTH,
    NAME_LENGTH,
    Base,
    JSONDocument,
    JSONObject,
    UTCDateTime,
    new_id,
    utc_now,
)
from app.models.tenant import TENANT_LENGTH

JOB_STATUSES = ("queued", "running", "done", "failed", "cancelled")
"""Every state a job can be in (``done``, ``failed`` and ``cancelled`` are final)."""


class Job(Base):
    """One job: what to run (``kind``, ``payload``), how far it got, and how it ended."""

    __tablename__ = "jobs"
    __table_args__ = (
        CheckConstraint("status IN ('queued', 'running', 'done', 'failed', 'cancelled')",
                        name="status"),
        CheckConstraint("progress >= 0 AND progress <= 1", name="progress"),
        CheckConstraint("attempts >= 0", name="attempts"),
        CheckConstraint("max_attempts >= 1", name="max_attempts"),
        CheckConstraint("cases >= 0", name="cases"),
    )

    id: Mapped[str] = mapped_column(String(ID_LENGTH), primary_key=True, default=new_id)
    kind: Mapped[str] = mapped_column(String(KIND_LENGTH))
    status: Mapped[str] = mapped_column(String(16), index=True, default="queued",
                                        server_default=text("'queued'"))
    attempts: Mapped[int] = mapped_column(default=0, server_default=text("0"))
    max_attempts: Mapped[int] = mapped_column(default=3, server_default=text("3"))
    payload: Mapped[JSONObject] = mapped_column(JSONDocument)
    tenant: Mapped[str] = mapped_column(String(TENANT_LENGTH), index=True)
    """The tenant (organisation) it belongs to (``app.models.tenant``)."""
    cases: Mapped[int] = mapped_column(default=0, server_default=text("0"))
    """How many cases the job computes (a batch's valid cases, a panel run's positions or
    wave problems): what the per-tenant case quota counts while it is queued or running."""
    progress: Mapped[float] = mapped_column(Float, default=0.0, server_default=text("0"))
    message: Mapped[str | None] = mapped_column(Text)
    error: Mapped[str | None] = mapped_column(Text)
    result_ref: Mapped[str | None] = mapped_column(String(500))
    result: Mapped[JSONObject | None] = mapped_column(JSONDocument, deferred=True)
    request_hash: Mapped[str | None] = mapped_column(String(64), index=True)
    heartbeat_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    enqueued_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    """When the job's id was last put on the queue; ``None`` when that put failed (the queue
    was unreachable), so that the next sweep puts it at once."""
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now, index=True)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    cancel_requested: Mapped[bool] = mapped_column(default=False, server_default=false())
    api_key_id: Mapped[str | None] = mapped_column(
        String(ID_LENGTH), ForeignKey("api_keys.id", ondelete="SET NULL"))
    worker_id: Mapped[str | None] = mapped_column(String(NAME_LENGTH))
