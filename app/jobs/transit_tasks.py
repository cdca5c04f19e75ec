"""The ``transit`` job: a transit too large to answer within a request (``POST /v1/transits``
with ``?mode=job``, or ``auto`` and a large estimated work, ``app.services.transit``).

Payload: ``{"request": TransitRequest as JSON (stored ships resolved), "request_hash": the
hash of its canonical form}``.  The answer is stored where an inline transit's is (the
``ukc_checks`` table, keyed by the request hash) under the job's id, so ``GET
/v1/transits/{job id}`` serves it and an identical ``POST`` is answered from the cache.  A
re-run after a worker died finds the answer stored and stores nothing twice.  Progress is
reported as the route points are checked (``"route point i of n"``), which also stops the job
once a cancel was requested.
"""

from __future__ import annotations

from app.jobs.tasks import JobContext, register
from app.services.transit import JOB_KIND, run_transit_job


@register(JOB_KIND)
def transit_task(ctx: JobContext) -> dict:
    """Compute and store the queued transit; the job's result (``transit_id``, ``verdict``,
    ``cached``)."""
    ctx.progress(0.0, "building the route and the water level")
    return run_transit_job(ctx.payload, ctx.session, ctx.job_id, ctx.api_key_id,
                           progress=ctx.progress, tenant=ctx.tenant)
