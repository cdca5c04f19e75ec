"""Stored ship descriptions (``POST /v1/ships``)."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import ForeignKey, String
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import (
    ID_LENGTH,
    NAME_LENGTH,
    Base,
    JSONDocument,
    JSONObject,
    UTCDateTime,
    new_id,
    utc_now,
)
from app.models.tenant import TENANT_LENGTH


class Ship(Base):
    """A named ship description: the ``ShipSpec`` (hull and defaults) as the API validated it."""

    __tablename__ = "ships"

    id: Mapped[str] = mapped_column(String(ID_LENGTH), primary_key=True, default=new_id)
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), index=True)
    spec: Mapped[JSONObject] = mapped_column(JSONDocument)
    tenant: Mapped[str] = mapped_column(String(TENANT_LENGTH), index=True)
    """The tenant (organisation) it belongs to (``app.models.tenant``)."""
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now, index=True)
    api_key_id: Mapped[str | None] = mapped_column(
        String(ID_LENGTH), ForeignKey("api_keys.id", ondelete="SET NULL"))
