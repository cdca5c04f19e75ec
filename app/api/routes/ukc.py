"""``/v1/ukc-checks`` and ``/v1/transits``: the UKC check at one place and along a route over
the tide, stored and served from the cache."""

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request, Response
from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

from app.api.deps import Principal, get_session, require_scope
from app.api.responses import json_response
from app.api.routes.metrics import count_cache
from app.db.engine import session_scope
from app.jobs import transit_tasks  # noqa: F401 - registers the transit task
from app.jobs.queue import get_queue
from app.jobs.service import Quota
from app.schemas.base import ERROR_RESPONSES, ErrorResponse
from app.schemas.transit import TransitJobOut, TransitRequest, TransitResponse
from app.schemas.ukc import UkcCheckRequest, UkcCheckResponse
from app.services.panel_runs import readable_wave_run, wave_run_raos
from app.services.plots import FORMATS, render, transit_figure
from app.services.ships import NotFound
from app.services.transit import (
    TransitPending,
    list_transits,
    post_transit,
    stored_transit,
    transit_csv,
)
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
    if body.methods.wave_run_id is not None:
        readable_wave_run(engine, body.methods.wave_run_id, principal.visible_tenant)
    answer, created = check_through_cache(
        lambda: session_scope(engine), body, api_key_id=principal.key_id,
        tenant=principal.tenant, ships_of=principal.visible_tenant,
        wave_runs=lambda run_id, hull, depth: wave_run_raos(
            engine, run_id, principal.visible_tenant, hull, depth))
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


POST_TRANSIT_DESCRIPTION = """A route over the tide: the UKC at every route point for one
`departure`, or the tidal `window` over many departures.

Small transits are answered at once: 201 (new, stored) or 200 (served from the cache,
`cached: true`). A large one -- estimated work above the service's `UKC_TRANSIT_INLINE_MAX_WORK`
(route points x their checks, waves counting 4 times, plus points x departures / 1000, in
calm point checks of about 2 ms) -- or any with `?mode=job` is queued as a job of kind
`transit`: 202 with the job and `Location: /v1/transits/{id}`; follow it with `GET
/v1/jobs/{id}` (`progress` counts route points) and read the answer at `GET
/v1/transits/{id}` once `status` is `done`. The answer is stored as an inline one is: an
identical POST afterwards is served from the cache. An identical transit already queued or
running is answered with its job (`cached: true`). `?mode=inline` computes it within the
request whatever its size."""


@router.post("/transits", response_model=TransitResponse, status_code=201,
             summary="A transit over the tide: the UKC at every route point for one departure, "
                     "or the tidal window over many (a job when large)",
             description=POST_TRANSIT_DESCRIPTION,
             responses={200: {"description": "Served from the cache (`cached: true`).",
                              "model": TransitResponse},
                        202: {"description": "Queued as a job of kind `transit`.",
                              "model": TransitJobOut}})
async def post_transit_route(
        body: TransitRequest, request: Request,
        principal: Annotated[Principal, Depends(require_scope("compute"))],
        mode: Annotated[Literal["auto", "inline", "job"], Query(
            description="auto: a job when the estimated work is large; inline: answer "
                        "within the request; job: always a job.")] = "auto"):
    state, settings = request.app.state, request.app.state.settings
    queue = getattr(state, "queue", None) or get_queue(settings)
    answer, status = await run_in_threadpool(
        post_transit, state.engine, queue, body, mode=mode,
        inline_max_work=settings.transit_inline_max_work, api_key_id=principal.key_id,
        max_attempts=settings.job_max_attempts, tenant=principal.tenant,
        ships_of=principal.visible_tenant, quota=Quota.of(settings))
    if status == 202:
        response = json_response(answer, status_code=202)
        response.headers["Location"] = f"/v1/transits/{answer['id']}"
        return response
    count_cache(hit=status == 200)
    return json_response(answer, status_code=status)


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


def _not_ready(pending: TransitPending) -> HTTPException:
    job = pending.job
    reason = (f"the transit's job is {job['status']}"
              + (f": {job['error']}" if job.get("error") else "")
              + ("; its answer is here once the job is done (GET /v1/jobs/"
                 f"{job['id']})" if job["status"] in ("queued", "running") else ""))
    return HTTPException(409, detail=[{"field": "transit_id", "reason": reason,
                                       "type": "not_ready" if job["status"] in
                                       ("queued", "running") else f"job_{job['status']}"}])


@router.get("/transits/{transit_id}", response_model=TransitResponse,
            summary="A stored transit (JSON, or the route and departures as CSV); a transit "
                    "job's state until it is done",
            description="The id of a transit, or of the job computing one (`POST "
                        "/v1/transits` answered 202): while that job is queued or running "
                        "the answer is 202 with the job (`status`, `progress`) and a "
                        "`Retry-After`; the CSV and plots of a transit not done are 409 "
                        "`not_ready`; a job that failed or was cancelled is 409 "
                        "`job_failed` / `job_cancelled` with its error.",
            responses={200: {"content": {"text/csv": {}}},
                       202: {"description": "The transit's job, not done yet.",
                             "model": TransitJobOut},
                       409: {"model": ErrorResponse,
                             "description": "The transit's job is not done, failed or was "
                                            "cancelled."}})
def get_transit(transit_id: str, request: Request,
                session: Annotated[Session, Depends(get_session)],
                principal: Annotated[Principal, Depends(require_scope("read"))],
                format: Annotated[Literal["json", "csv"] | None, Query()] = None):
    wants_csv = format == "csv" or (format is None
                                    and "text/csv" in request.headers.get("accept", ""))
    try:
        answer = _stored_transit(session, transit_id, principal)
    except TransitPending as pending:
        if wants_csv or pending.job["status"] not in ("queued", "running"):
            raise _not_ready(pending) from None
        response = json_response({**pending.job, "cached": False}, status_code=202)
        response.headers["Retry-After"] = "1"
        return response
    if wants_csv:
        return Response(transit_csv(answer), media_type="text/csv", headers={
            "Content-Disposition": f'attachment; filename="transit-{transit_id}.csv"'})
    return json_response(answer)


@router.get("/transits/{transit_id}/plot.{fmt}",
            summary="UKC along the route (allowances stacked) and the window over time",
            responses={200: {"content": {"image/png": {}, "image/svg+xml": {}}}})
def plot_transit(transit_id: str, fmt: Literal["png", "svg"],
                 session: Annotated[Session, Depends(get_session)],
                 principal: Annotated[Principal, Depends(require_scope("read"))]):
    try:
        answer = _stored_transit(session, transit_id, principal)
    except TransitPending as pending:
        raise _not_ready(pending) from None
    return Response(render(transit_figure(answer), fmt), media_type=FORMATS[fmt])
