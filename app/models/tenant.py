"""Tenancy: which organisation (tenant) owns what.

Every API key belongs to a tenant (``api_keys.tenant``), and so does everything stored on its
behalf: ships (``ships.tenant``) and jobs -- batches and panel runs among them --
(``jobs.tenant``).  A tenant lists, reads and cancels only its own; an ``admin`` key sees every
tenant's.  A service without keys has one implicit tenant (``UKC_DEFAULT_TENANT``).

Computed encounters, UKC checks and transits stay one shared solve cache (the physics is not
private: one row per canonical request).  Which tenants asked for a row is recorded beside it,
one ``(row, tenant)`` pair per tenant, in ``encounter_owners`` and ``ukc_check_owners``: the
first asker's pair is made with the row, a later tenant served from the cache gets its own pair
(and sees the row in its list from then on, ordered by when *it* asked).
"""

from __future__ import annotations

import re
from datetime import datetime

from sqlalchemy import ForeignKey, Index, String
from sqlalchemy.orm import Mapped, mapped_column

from app.models.base import ID_LENGTH, Base, UTCDateTime, utc_now

DEFAULT_TENANT = "default"
"""The default of ``UKC_DEFAULT_TENANT``: the tenant of keys given none, and of everything
stored by a service without keys."""

TENANT_LENGTH = 64
"""Longest tenant name."""

TENANT_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$"
"""A tenant name: letters, digits, ``.``, ``_``, ``-``, starting with a letter or digit."""

_TENANT_RE = re.compile(TENANT_PATTERN)


def check_tenant(value: str, field: str = "tenant") -> str:
    """``value`` if it is a valid tenant name, else ``ValueError`` naming ``field``."""
    if not isinstance(value, str) or not _TENANT_RE.match(value):
        raise ValueError(f"{field} must be 1 to {TENANT_LENGTH} letters, digits, '.', '_' or "
                         f"'-', starting with a letter or digit (got {str(value)[:80]!r})")
    return value


class EncounterOwner(Base):
    """A tenant that asked for the stored encounter ``encounter_id`` (and when it first did)."""

    __tablename__ = "encounter_owners"
    __table_args__ = (Index("ix_encounter_owners_tenant_created_at", "tenant", "created_at"),)

    encounter_id: Mapped[str] = mapped_column(
        String(ID_LENGTH), ForeignKey("encounters.id", ondelete="CASCADE"), primary_key=True)
    tenant: Mapped[str] = mapped_column(String(TENANT_LENGTH), primary_key=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now)


class UkcCheckOwner(Base):
    """A tenant that asked for the stored check or transit ``ukc_check_id``."""

    __tablename__ = "ukc_check_owners"
    __table_args__ = (Index("ix_ukc_check_owners_tenant_created_at", "tenant", "created_at"),)

    ukc_check_id: Mapped[str] = mapped_column(
        String(ID_LENGTH), ForeignKey("ukc_checks.id", ondelete="CASCADE"), primary_key=True)
    tenant: Mapped[str] = mapped_column(String(TENANT_LENGTH), primary_key=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime, default=utc_now)
