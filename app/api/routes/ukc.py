"""``/v1/ukc-checks``: the UKC check at one place, stored and served from the cache."""

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request
from sqlalchemy.orm import Session

from app.api.deps import Principal, get_session, require_scope
from app.api.responses import json_response
from app.api.routes.metrics import count_cache
from app.db.engine import session_scope
from app.schemas.base import ERROR_RESPONSES
from app.schemas.ukc import UkcCheckRequest, UkcCheckResponse
from app.services.ships import NotFound
from app.services.ukc import check_through_cache, list_checks, stored_check

router = APIRouter(prefix="/v1", tags=["ukc"], responses=ERROR_RESPONSES)


@router.post("/ukc-checks", response_model=UkcCheckResponse, status_code=201,
             summary="The UKC check: every allowance at every keel point against the policy; "
                     "go / no-go, the safe speed and the sailing draft",
             responses={200: {"description": "Served from the cache (`cached: true`).",
                              "model": UkcCheckResponse}})
def post_ukc_check(body: UkcCheckRequest, request: Request,
                   principal: Annotated[Principal, Depends(require_scope("compute"))]):
    engine = request.app.state.engine
    answer, created = check_through_cache(lambda: session_scope(engine), body,
                                          api_key_id=principal.key_id)
    count_cache(hit=not created)
    return json_response(answer, status_code=201 if created else 200)


@router.get("/ukc-checks", summary="Stored UKC checks, newest first",
            dependencies=[Depends(require_scope("read"))])
def get_ukc_checks(session: Annotated[Session, Depends(get_session)],
                   limit: Annotated[int, Query(ge=1, le=500)] = 50,
                   offset: Annotated[int, Query(ge=0, le=1_000_000_000)] = 0,
                   ship: Annotated[str | None, Query(max_length=200)] = None,
                   verdict: Literal["go", "no_go"] | None = None) -> dict:
    return list_checks(session, limit, offset, ship, verdict)


@router.get("/ukc-checks/{check_id}", response_model=UkcCheckResponse,
            summary="A stored UKC check", dependencies=[Depends(require_scope("read"))])
def get_ukc_check(check_id: str, session: Annotated[Session, Depends(get_session)]):
    try:
        return json_response(stored_check(session, check_id))
    except NotFound as exc:
        raise HTTPException(404, detail=[{"field": "check_id", "reason": str(exc),
                                          "type": "not_found"}]) from exc
