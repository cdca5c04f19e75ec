"""Stored UKC checks and transits (``POST /v1/ukc-checks``, ``POST /v1/transits``), cached by
the hash of their canonical request."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import ForeignKey, String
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


class UkcCheck(Base):
    """One UKC check (``kind`` ``point``) or transit (``kind`` ``transit``): the request, its
    canonical form and the answer.  ``verdict`` is ``go`` / ``no_go`` for a point check and a
    departure, ``window`` for a tidal window."""

    __tablename__ = "ukc_checks"

    id: Mapped[str] = mapped_column(String(ID_LENGTH), primary_key=True, default=new_id)
    request_hash: Mapped[str] = mapped_column(String(64), unique=True, index=True)
    kind: Mapped[str] = mapped_column(String(KIND_LENGTH))
    request: Mapped[JSONObject] = mapped_column(JSONDocument)
    result: Mapped[JSONObject] = mapped_column(JSONDocument)
    ship_name: Mapped[str | None] = mapped_column(String(NAME_LENGTH), index=True)
    verdict: Mapped[str] = mapped_column(String(KIND_LENGTH))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now, index=True)
    api_key_id: Mapped[str | None] = mapped_column(
        String(ID_LENGTH), ForeignKey("api_keys.id", ondelete="SET NULL"))
    job_id: Mapped[str | None] = mapped_column(
        String(ID_LENGTH), ForeignKey("jobs.id", ondelete="SET NULL"), index=True)
