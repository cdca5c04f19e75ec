"""API keys stored in the database: only the SHA-256 of a key is kept, never the key."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import CheckConstraint, String
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import ID_LENGTH, NAME_LENGTH, Base, UTCDateTime, new_id, utc_now
from app.models.tenant import TENANT_LENGTH

API_KEY_SCOPES = ("read", "compute", "admin")
"""Scopes in increasing order of rights (``compute`` includes ``read``, ``admin`` both)."""

KEY_PREFIX_LENGTH = 8
"""How many leading characters of a key are kept for display."""


class ApiKey(Base):
    """One API key: its name, display prefix, SHA-256 hex digest and scope."""

    __tablename__ = "api_keys"
    __table_args__ = (
        CheckConstraint("scope IN ('read', 'compute', 'admin')", name="scope"),
    )

    id: Mapped[str] = mapped_column(String(ID_LENGTH), primary_key=True, default=new_id)
    name: Mapped[str] = mapped_column(String(NAME_LENGTH))
    prefix: Mapped[str] = mapped_column(String(KEY_PREFIX_LENGTH))
    key_hash: Mapped[str] = mapped_column(String(64), unique=True, index=True)
    scope: Mapped[str] = mapped_column(String(16))
    tenant: Mapped[str] = mapped_column(String(TENANT_LENGTH), index=True)
    """The tenant (organisation) it belongs to (``app.models.tenant``)."""
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now)
    revoked_at: Mapped[datetime | None] = mapped_column(UTCDateTime)
    last_used_at: Mapped[datetime | None] = mapped_column(UTCDateTime)

    def __repr__(self) -> str:
        return f"ApiKey(id={self.id!r}, name={self.name!r}, prefix={self.prefix!r}, " \
               f"scope={self.scope!r})"
