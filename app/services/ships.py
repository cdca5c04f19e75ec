"""Stored ship descriptions: create, read, and resolve ``ship_id`` references in requests."""

from __future__ import annotations

from app.db import repository
from app.models import DEFAULT_TENANT
from app.schemas.ship import HullSpec, StoredShipIn
from app.services.hulls import build_hull
from solver.errors import InputError


class NotFound(LookupError):
    """A stored object that does not exist (the API answers 404)."""


def ship_out(row) -> dict:
    hull = build_hull(HullSpec.model_validate(row.spec["hull"]), "hull")
    return {"id": row.id, "name": row.name, "description": row.spec.get("description"),
            "hull": row.spec["hull"], "created_at": row.created_at.isoformat(),
            "hydrostatics": hull.hydrostatics.as_dict()}


def create_ship(session, body: StoredShipIn, api_key_id: str | None = None,
                tenant: str = DEFAULT_TENANT) -> dict:
    """Validate (build the hull once: bad geometry is a 422) and store a ship description of
    ``tenant``."""
    if body.hull.kind == "ship_id":
        raise InputError("hull.ship_id", "a stored ship cannot refer to another stored ship")
    build_hull(body.hull, "hull")
    spec = {"hull": body.hull.model_dump(exclude_none=True), "description": body.description}
    row = repository.create_ship(session, body.name, spec, api_key_id=api_key_id,
                                 tenant=tenant)
    return ship_out(row)


def get_ship(session, ship_id: str, tenant: str | None = None) -> dict:
    """The stored ship ``ship_id`` (of ``tenant`` when given); :class:`NotFound` if none."""
    row = repository.get_ship(session, ship_id, tenant=tenant)
    if row is None:
        raise NotFound(f"no stored ship {ship_id!r}")
    return ship_out(row)


def resolve_stored_ships(request, session, fields=("ship", "other"),
                         tenant: str | None = None):
    """``request`` with every ``hull.ship_id`` replaced by the stored hull description (a ship
    of ``tenant`` when given: another tenant's ship is unknown to it).

    Raises
    ------
    InputError
        An unknown ``ship_id`` (field ``<ship>.hull.ship_id``).
    """
    updates = {}
    for name in fields:
        spec = getattr(request, name)
        if spec.hull.kind != "ship_id":
            continue
        row = repository.get_ship(session, spec.hull.ship_id, tenant=tenant)
        if row is None:
            raise InputError(f"{name}.hull.ship_id", f"no stored ship {spec.hull.ship_id!r}")
        hull = HullSpec.model_validate(row.spec["hull"])
        updates[name] = spec.model_copy(update={"hull": hull,
                                                "name": spec.name or row.name})
    return request.model_copy(update=updates) if updates else request
