"""``/v1/jobs``: background jobs (panel runs, batches) with their progress."""

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request
from sqlalchemy.orm import Session

from app.api.deps import Principal, get_session, require_scope
from app.db import repository
from app.jobs.service import cancel_job, job_out
from app.schemas.base import ERROR_RESPONSES

router = APIRouter(prefix="/v1", tags=["jobs"], responses=ERROR_RESPONSES)

Status = Literal["queued", "running", "done", "failed", "cancelled"]


def _not_found(job_id: str) -> HTTPException:
    return HTTPException(404, detail=[{"field": "job_id", "reason": f"no job {job_id!r}",
                                       "type": "not_found"}])


@router.get("/jobs", summary="Jobs of the key's tenant (admin: every tenant's), newest first")
def list_jobs(session: Annotated[Session, Depends(get_session)],
              principal: Annotated[Principal, Depends(require_scope("read"))],
              limit: Annotated[int, Query(ge=1, le=500)] = 50,
              offset: Annotated[int, Query(ge=0, le=1_000_000_000)] = 0,
              status: Status | None = None,
              kind: Annotated[str | None, Query(max_length=32)] = None) -> dict:
    rows, total = repository.list_jobs(session, limit=limit, offset=offset, status=status,
                                       kind=kind, tenant=principal.visible_tenant)
    return {"items": [job_out(r) for r in rows], "total": total, "limit": limit,
            "offset": offset}


@router.get("/jobs/{job_id}", summary="One job: status, progress, result reference (404 for "
            "another tenant's)")
def read_job(job_id: str, session: Annotated[Session, Depends(get_session)],
             principal: Annotated[Principal, Depends(require_scope("read"))]) -> dict:
    job = repository.get_job(session, job_id, tenant=principal.visible_tenant)
    if job is None:
        raise _not_found(job_id)
    return job_out(job)


@router.delete("/jobs/{job_id}", summary="Cancel a job (a running one stops at its next "
               "progress point; 404 for another tenant's)")
def delete_job(job_id: str, request: Request,
               principal: Annotated[Principal, Depends(require_scope("compute"))]) -> dict:
    job = cancel_job(request.app.state.engine, job_id, tenant=principal.visible_tenant)
    if job is None:
        raise _not_found(job_id)
    return job
