"""``/v1/ukc-checks`` and ``/v1/transits``: the UKC check at one place and along a route over
the tide, stored and served from the cache."""

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request, Response
from sqlalchemy.orm import Session

from app.api.deps import Principal, get_session, require_scope
from app.api.responses import json_response
from app.api.routes.metrics import count_cache
from app.db.engine import session_scope
from app.schemas.base import ERROR_RESPONSES
from app.schemas.transit import TransitRequest, TransitResponse
from app.schemas.ukc import UkcCheckRequest, UkcCheckResponse
from app.services.plots import FORMATS, render, transit_figure
from app.services.ships import NotFound
from app.services.transit import list_transits, stored_transit, transit_csv, transit_through_cache
from app.services.ukc import check_through_cache, list_checks, policy_presets, stored_check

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
                                          api_key_id=principal.key_id,
                                          tenant=principal.tenant,
                                          ships_of=principal.visible_tenant)
    count_cache(hit=not created)
    return json_response(answer, status_code=201 if created else 200)


@router.get("/policy-presets", summary="The named UKC policies a check may use as "
            "{\"preset\": NAME}", dependencies=[Depends(require_scope("read"))])
def get_policy_presets() -> dict:
    return {"items": policy_presets()}


@router.get("/ukc-checks", summary="Stored UKC checks the key's tenant asked for (admin: every "
            "one), newest first")
def get_ukc_checks(session: Annotated[Session, Depends(get_session)],
                   principal: Annotated[Principal, Depends(require_scope("read"))],
                   limit: Annotated[int, Query(ge=1, le=500)] = 50,
                   offset: Annotated[int, Query(ge=0, le=1_000_000_000)] = 0,
                   ship: Annotated[str | None, Query(max_length=200)] = None,
                   verdict: Literal["go", "no_go"] | None = None) -> dict:
    return list_checks(session, limit, offset, ship, verdict, principal.visible_tenant)


@router.get("/ukc-checks/{check_id}", response_model=UkcCheckResponse,
            summary="A stored UKC check (404 for one the key's tenant did not ask for)")
def get_ukc_check(check_id: str, session: Annotated[Session, Depends(get_session)],
                  principal: Annotated[Principal, Depends(require_scope("read"))]):
    try:
        return json_response(stored_check(session, check_id, principal.visible_tenant))
    except NotFound as exc:
        raise HTTPException(404, detail=[{"field": "check_id", "reason": str(exc),
                                          "type": "not_found"}]) from exc


@router.post("/transits", response_model=TransitResponse, status_code=201,
             summary="A transit over the tide: the UKC at every route point for one departure, "
                     "or the tidal window over many",
             responses={200: {"description": "Served from the cache (`cached: true`).",
                              "model": TransitResponse}})
def post_transit(body: TransitRequest, request: Request,
                 principal: Annotated[Principal, Depends(require_scope("compute"))]):
    engine = request.app.state.engine
    answer, created = transit_through_cache(lambda: session_scope(engine), body,
                                            api_key_id=principal.key_id,
                                            tenant=principal.tenant,
                                            ships_of=principal.visible_tenant)
    count_cache(hit=not created)
    return json_response(answer, status_code=201 if created else 200)


@router.get("/transits", summary="Stored transits the key's tenant asked for (admin: every "
            "one), newest first")
def get_transits(session: Annotated[Session, Depends(get_session)],
                 principal: Annotated[Principal, Depends(require_scope("read"))],
                 limit: Annotated[int, Query(ge=1, le=500)] = 50,
                 offset: Annotated[int, Query(ge=0, le=1_000_000_000)] = 0,
                 ship: Annotated[str | None, Query(max_length=200)] = None) -> dict:
    return list_transits(session, limit, offset, ship, principal.visible_tenant)


def _stored_transit(session, transit_id: str, principal: Principal) -> dict:
    try:
        return stored_transit(session, transit_id, principal.visible_tenant)
    except NotFound as exc:
        raise HTTPException(404, detail=[{"field": "transit_id", "reason": str(exc),
                                          "type": "not_found"}]) from exc


@router.get("/transits/{transit_id}", response_model=TransitResponse,
            summary="A stored transit (JSON, or the route and departures as CSV)",
            responses={200: {"content": {"text/csv": {}}}})
def get_transit(transit_id: str, request: Request,
                session: Annotated[Session, Depends(get_session)],
                principal: Annotated[Principal, Depends(require_scope("read"))],
                format: Annotated[Literal["json", "csv"] | None, Query()] = None):
    answer = _stored_transit(session, transit_id, principal)
    if format == "csv" or (format is None and "text/csv" in request.headers.get("accept", "")):
        return Response(transit_csv(answer), media_type="text/csv", headers={
            "Content-Disposition": f'attachment; filename="transit-{transit_id}.csv"'})
    return json_response(answer)


@router.get("/transits/{transit_id}/plot.{fmt}",
            summary="UKC along the route (allowances stacked) and the window over time",
            responses={200: {"content": {"image/png": {}, "image/svg+xml": {}}}})
def plot_transit(transit_id: str, fmt: Literal["png", "svg"],
                 session: Annotated[Session, Depends(get_session)],
                 principal: Annotated[Principal, Depends(require_scope("read"))]):
    answer = _stored_transit(session, transit_id, principal)
    return Response(render(transit_figure(answer), fmt), media_type=FORMATS[fmt])
