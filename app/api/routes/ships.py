"""``/v1/ships``: named ship descriptions stored once and used by ``ship_id``."""

from typing import Annotated

from fastapi import APIRouter, Depends, HTTPException, Query, Response
from sqlalchemy.orm import Session

from app.api.deps import Principal, get_session, require_scope
from app.db import repository
from app.schemas.base import ERROR_RESPONSES
from app.schemas.ship import StoredShipIn
from app.services.ships import NotFound, create_ship, get_ship, ship_out

router = APIRouter(prefix="/v1", tags=["ships"], responses=ERROR_RESPONSES)


@router.post("/ships", status_code=201, summary="Store a named ship description")
def post_ship(body: StoredShipIn, session: Annotated[Session, Depends(get_session)],
              principal: Annotated[Principal, Depends(require_scope("compute"))],
              response: Response) -> dict:
    ship = create_ship(session, body, principal.key_id, tenant=principal.tenant)
    response.headers["Location"] = f"/v1/ships/{ship['id']}"
    return ship


@router.get("/ships", summary="Stored ships of the key's tenant (admin: every tenant's), "
            "newest first")
def list_ships(session: Annotated[Session, Depends(get_session)],
               principal: Annotated[Principal, Depends(require_scope("read"))],
               limit: Annotated[int, Query(ge=1, le=500)] = 50,
               offset: Annotated[int, Query(ge=0, le=1_000_000_000)] = 0,
               name: Annotated[str | None, Query(max_length=200)] = None) -> dict:
    rows, total = repository.list_ships(session, limit=limit, offset=offset, name=name,
                                        tenant=principal.visible_tenant)
    return {"items": [ship_out(r) for r in rows], "total": total, "limit": limit,
            "offset": offset}


@router.get("/ships/{ship_id}", summary="One stored ship (404 for another tenant's)")
def read_ship(ship_id: str, session: Annotated[Session, Depends(get_session)],
              principal: Annotated[Principal, Depends(require_scope("read"))]) -> dict:
    try:
        return get_ship(session, ship_id, tenant=principal.visible_tenant)
    except NotFound as exc:
        raise HTTPException(404, detail=[{"field": "ship_id", "reason": str(exc),
                                          "type": "not_found"}]) from exc
