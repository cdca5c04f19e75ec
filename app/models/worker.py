"""Job workers' own heartbeats, and the one-row table ``/readyz`` writes to.

``workers``: one row per running worker process (its id, host, pid, when it started and when it
last beat).  A worker refreshes ``last_seen_at`` every ``UKC_JOB_HEARTBEAT_S`` whether it runs a
job or waits for one, and deletes its row when it stops; ``ukc serve`` deletes the row of a child
it found dead.  ``/readyz`` counts the workers seen within ``UKC_JOB_STALE_S``.

``readiness_probe``: a single row (``id = 1``) whose ``checked_at`` ``/readyz`` updates and
commits, so that readiness proves that the database takes writes (a full disk, a read-only
replica or a lost lock fail it), not only that it answers ``SELECT 1``.
"""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import Integer, String
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import NAME_LENGTH, Base, UTCDateTime, utc_now

READINESS_PROBE_ID = 1


class Worker(Base):
    """One live (or lately live) job worker process."""

    __tablename__ = "workers"

    id: Mapped[str] = mapped_column(String(NAME_LENGTH), primary_key=True)
    host: Mapped[str] = mapped_column(String(NAME_LENGTH))
    pid: Mapped[int] = mapped_column(Integer)
    started_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now)
    last_seen_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now, index=True)


class ReadinessProbe(Base):
    """The single row ``/readyz`` writes (``id`` is always ``READINESS_PROBE_ID``)."""

    __tablename__ = "readiness_probe"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=False)
    checked_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
