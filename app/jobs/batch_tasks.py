"""The ``batch`` job: many encounter cases solved one after the other, through the cache.

Payload: ``app.services.batches.ParsedBatch.payload()`` -- the validated cases (each an
``EncounterRequest`` as JSON with its row number) and the rows already refused at submission.
Every case goes through ``encounter_through_cache``: a case stored before (by any caller) is
served from the cache, a new one is solved and stored with this job's id; either way the
encounter is recorded as asked for by the job's tenant (and only that tenant's stored ships may
be named by ``ship_id``).  Encounters are keyed
by their canonical request hash, so a re-run after a worker died stores nothing twice (its
cases are then marked ``cached``).  A case the solver refuses is ``invalid`` (field, reason),
one that raises anything else ``failed`` (the error text); the batch goes on.  Losing the
database (``OperationalError``, ``InterfaceError``) ends the attempt instead, so that the job
is retried rather than finished with every remaining case failed.
"""

from __future__ import annotations

from sqlalchemy.exc import InterfaceError, OperationalError

from app.jobs.tasks import JobContext, register
from app.services.batches import run_batch_cases
from app.services.encounter_store import encounter_through_cache

DATABASE_LOST = (OperationalError, InterfaceError)


@register("batch")
def run_batch(ctx: JobContext) -> dict:
    """Solve the batch's cases; the result document (``cases`` rows and ``summary``).

    Progress is reported after each case as ``"<done> of <total> cases"`` (which also stops
    the job once a cancel was requested).
    """

    def solve(request):
        answer, created = encounter_through_cache(ctx.session, request,
                                                  api_key_id=ctx.api_key_id,
                                                  job_id=ctx.job_id, tenant=ctx.tenant,
                                                  ships_of=ctx.tenant)
        return answer, not created

    return run_batch_cases(ctx.payload, solve, progress=ctx.progress, reraise=DATABASE_LOST)
